// The reference trajectories: the thesis trajectory starts and ends at the take-off point, is
// C2 (position, velocity and acceleration continuous everywhere, including segment joints),
// its derivatives are those of its position (checked by finite differences), it reaches the
// factor height and the TAV, and with yaw following the yaw is the heading of the velocity.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "sim/trajectory/thesis_trajectory.h"
#include "sim/trajectory/waypoint_trajectory.h"

namespace vodoe::sim {
namespace {

constexpr double kStep = 1e-4;            // s, finite-difference step
constexpr double kDerivativeTolerance = 1e-5;
constexpr double kJointTolerance = 1e-6;  // jump allowed across a segment joint

TEST(Trajectory, ThesisTrajectoryIsC2AndItsDerivativesAreConsistent) {
  for (bool yf : {false, true}) {
    const Trajectory t = BuildThesisTrajectory(1.5, 0.6, yf);
    for (double s = 0.0; s + 2 * kStep < t.Duration(); s += 0.013) {
      const ReferenceState a = t.Evaluate(s), b = t.Evaluate(s + kStep), c = t.Evaluate(s + 2 * kStep);
      EXPECT_NEAR(((c.position - a.position) / (2 * kStep) - b.velocity).norm(), 0.0, kDerivativeTolerance) << s;
      EXPECT_NEAR(((c.velocity - a.velocity) / (2 * kStep) - b.acceleration).norm(), 0.0, kDerivativeTolerance) << s;
      EXPECT_NEAR(((c.acceleration - a.acceleration) / (2 * kStep) - b.jerk).norm(), 0.0, 1e-3) << s;
      EXPECT_NEAR((c.yaw - a.yaw) / (2 * kStep), b.yaw_rate, kDerivativeTolerance) << s;
    }
    double joint = 0.0;
    for (const Segment& seg : t.Segments()) {
      joint += seg.duration;
      const ReferenceState before = t.Evaluate(joint - 1e-9), after = t.Evaluate(joint + 1e-9);
      EXPECT_NEAR((before.position - after.position).norm(), 0.0, kJointTolerance) << seg.label;
      EXPECT_NEAR((before.velocity - after.velocity).norm(), 0.0, kJointTolerance) << seg.label;
      EXPECT_NEAR((before.acceleration - after.acceleration).norm(), 0.0, kJointTolerance) << seg.label;
      EXPECT_NEAR(before.yaw - after.yaw, 0.0, kJointTolerance) << seg.label;
    }
    EXPECT_EQ(t.Evaluate(0.0).position.norm(), 0.0);
    EXPECT_NEAR(t.Evaluate(t.Duration()).position.norm(), 0.0, 1e-12);
  }
}

TEST(Trajectory, CirclesFlyAtTheTavAndTheFactorHeight) {
  const ThesisTrajectoryOptions o;
  const double tav = 0.2, height = 2.0;
  const Trajectory t = BuildThesisTrajectory(height, tav, false, o);
  double t0 = 0.0;
  for (const Segment& s : t.Segments()) {
    if (s.label == "circles") {
      const ReferenceState mid = t.Evaluate(t0 + s.duration / 2);
      EXPECT_NEAR(mid.velocity.norm(), tav * o.circle_radius, 1e-9);
      EXPECT_NEAR(mid.position.z(), height, 1e-12);
      EXPECT_NEAR(s.duration, o.laps * 2 * std::numbers::pi / tav + o.ramp_time, 1e-9);
    }
    t0 += s.duration;
  }
}

TEST(Trajectory, ACircleTimeGivesEveryTavTheSameFlightLength) {
  ThesisTrajectoryOptions o;
  o.circle_time = 20.0 * std::numbers::pi;  // 2 laps at 0.2 rad/s
  EXPECT_EQ(ThesisLaps(o, 0.2), 2.0);
  EXPECT_EQ(ThesisLaps(o, 0.6), 6.0);
  EXPECT_EQ(ThesisLaps(o, 0.01), 1.0);  // at least one lap
  // With whole laps at both levels the circles last the same and so do the flights.
  const double slow = BuildThesisTrajectory(1.0, 0.2, false, o).Duration();
  const double fast = BuildThesisTrajectory(1.0, 0.6, false, o).Duration();
  EXPECT_NEAR(slow, fast, 1e-9);
  // Without it the thesis' flights at 0.6 rad/s are shorter by 2 laps' time at 0.2 minus at 0.6.
  const ThesisTrajectoryOptions plain;
  EXPECT_NEAR(BuildThesisTrajectory(1.0, 0.2, false, plain).Duration() - BuildThesisTrajectory(1.0, 0.6, false, plain).Duration(),
              4.0 * std::numbers::pi / 0.2 - 4.0 * std::numbers::pi / 0.6, 1e-9);
  o.circle_time = -1.0;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
}

TEST(Trajectory, YawFollowingPointsTheBodyAlongTheHorizontalVelocity) {
  const Trajectory t = BuildThesisTrajectory(1.0, 0.6, true);
  int checked = 0;
  for (double s = 0.0; s < t.Duration(); s += 0.01) {
    const ReferenceState r = t.Evaluate(s);
    if (r.velocity.head<2>().norm() < 1e-3) continue;
    const double heading = std::atan2(r.velocity.y(), r.velocity.x());
    EXPECT_NEAR(std::remainder(r.yaw - heading, 2 * std::numbers::pi), 0.0, 1e-9) << s;
    ++checked;
  }
  EXPECT_GT(checked, 1000);
}

TEST(Trajectory, LeavingTheArenaIsAnErrorNamingTheSegment) {
  ThesisTrajectoryOptions o;
  o.circle_radius = 3.0;  // the circle reaches y = 4 in a 6 m wide arena centred on the origin
  const Trajectory t = BuildThesisTrajectory(1.0, 0.2, false, o);
  try {
    t.CheckInside(ArenaOptions{}, 0.5);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("leaves the arena: segment 'circles'"), std::string::npos) << e.what();
  }
}

TEST(Trajectory, WaypointTrajectoryVisitsEveryWaypointAtRest) {
  WaypointTrajectoryOptions o;
  o.waypoints = {{0, 0, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1.5}, {0, 0, 1}, {0, 0, 0}};
  o.yaw_following = true;
  const Trajectory t = BuildWaypointTrajectory(o);
  std::size_t next = 1;
  for (double s = 0.0; s <= t.Duration() && next < o.waypoints.size(); s += 0.01) {
    const ReferenceState r = t.Evaluate(s);
    if ((r.position - o.waypoints[next]).norm() < 1e-9 && r.velocity.norm() < 1e-9) ++next;
  }
  EXPECT_EQ(next, o.waypoints.size());
  EXPECT_THROW(BuildWaypointTrajectory({}), std::invalid_argument);
}

}  // namespace
}  // namespace vodoe::sim
