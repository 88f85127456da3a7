// The composed flight: the same key gives bit-identical records on 1 and 2 threads, different
// replicates differ, the VO table satisfies vo = truth + error, and bad input (unreachable
// TAV, trajectory leaving the arena, invalid vehicle) is refused before flying with a clear
// message; a flight into a wall ends with a collision status, never a NaN; motion-capture
// samples are the truth at their own time plus the configured noise.
#include <string>

#include <boost/math/distributions/chi_squared.hpp>
#include <gtest/gtest.h>

#include "sim/flight_simulator.h"
#include "sim/sensors/mocap.h"
#include "sim/vehicle/bullet_quadrotor.h"

namespace vodoe::sim {
namespace {

FlightOptions ShortFlight() {
  FlightOptions o;
  o.trajectory.laps = 1;
  o.trajectory.hover_time = 1.0;
  return o;
}

FlightSpec Spec() {
  FlightSpec s;
  s.height = 1.0;
  s.tav = 0.6;
  s.yaw_following = true;
  s.cell = "run 7";
  s.key = {.seed = 42, .design_point = 6};
  s.error.use_state_space = false;
  s.error.noise[0] = {.N = 2e-4, .K = 1e-3, .T_B = 20, .Q_B = 1e-5};
  s.error.noise[1] = {.N = 3e-4, .K = 2e-3};
  s.error.noise[2] = {.N = 1e-4, .R = 1e-5};
  return s;
}

TEST(FlightSimulator, SameSeedGivesBitIdenticalFlightsOnOneAndTwoThreads) {
  const auto one = SimulateReplicates(Spec(), ShortFlight(), 3, 1);
  const auto two = SimulateReplicates(Spec(), ShortFlight(), 3, 2);
  ASSERT_EQ(one.size(), two.size());
  for (std::size_t r = 0; r < one.size(); ++r) {
    EXPECT_EQ(one[r].spec.key.replicate, r);
    EXPECT_TRUE(one[r].vo_position == two[r].vo_position) << "replicate " << r;
    EXPECT_TRUE(one[r].vo_truth == two[r].vo_truth);
    EXPECT_TRUE(one[r].mocap_position == two[r].mocap_position);
    EXPECT_EQ(one[r].tracking_rms, two[r].tracking_rms);
  }
  EXPECT_FALSE(one[0].vo_truth == one[1].vo_truth);  // gusts and actuator noise differ
  EXPECT_FALSE(one[0].vo_error == one[1].vo_error);
}

TEST(FlightSimulator, VoPositionIsTruthPlusErrorAtTheVoTimes) {
  const FlightRecord r = SimulateFlight(Spec(), ShortFlight());
  ASSERT_EQ(r.status, FlightStatus::kCompleted) << r.status_message;
  EXPECT_LT((r.vo_position - r.vo_truth - r.vo_error).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(r.vo_t.size(), r.duration * 15.0, 1.5);
  EXPECT_NEAR(r.mocap_t.size(), r.duration * 240.0, 1.5);
  for (Eigen::Index j = 1; j < r.vo_t.size(); ++j) EXPECT_NEAR(r.vo_t[j] - r.vo_t[j - 1], 1.0 / 15.0, 1e-12);
}

TEST(FlightSimulator, MocapSamplesAreTheTruthPlusSubMillimetreNoiseAtTheirOwnTimes) {
  // Every 16th MOCAP sample (240 Hz) falls on a VO time (15 Hz): their difference from the VO
  // truth there is the MOCAP noise alone, N(0, 0.2 mm²) per axis.
  const FlightOptions o = ShortFlight();
  const FlightRecord r = SimulateFlight(Spec(), o);
  double sum_sq = 0.0;
  int n = 0;
  for (Eigen::Index j = 0; j < r.vo_t.size() && 16 * j < r.mocap_t.size(); ++j) {
    ASSERT_NEAR(r.mocap_t[16 * j], r.vo_t[j], 1e-12);
    sum_sq += (r.mocap_position.row(16 * j) - r.vo_truth.row(j)).squaredNorm();
    n += 3;
  }
  const boost::math::chi_squared chi(n);
  const double var = o.mocap.position_noise * o.mocap.position_noise;
  EXPECT_GT(sum_sq / n, boost::math::quantile(chi, 0.0005) / n * var);
  EXPECT_LT(sum_sq / n, boost::math::quantile(chi, 0.9995) / n * var);
}

TEST(FlightSimulator, UnreachableTavIsRefusedNamingTavRadiusAndLimits) {
  FlightSpec s = Spec();
  s.tav = 3.0;  // 9 m/s² centripetal on a 1 m circle, a 42° tilt
  FlightOptions o = ShortFlight();
  o.trajectory.laps = 3;  // long enough for the angular-speed ramps
  try {
    SimulateFlight(s, o);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("unreachable: a TAV of 3 rad/s on a circle of radius 1 m"), std::string::npos) << what;
    EXPECT_NE(what.find("run 7"), std::string::npos) << what;
  }
}

TEST(FlightSimulator, TrajectoryLeavingTheArenaIsRefused) {
  FlightOptions o = ShortFlight();
  o.trajectory.circle_radius = 2.0;
  o.trajectory.circle_center_bearing = 1.5707963267948966;  // centre 2 m North: the circle reaches y = 5
  try {
    SimulateFlight(Spec(), o);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("leaves the arena"), std::string::npos) << e.what();
  }
}

TEST(FlightSimulator, FlyingIntoAWallEndsWithACollisionStatusNotANaN) {
  FlightOptions o = ShortFlight();
  o.use_waypoints = true;
  o.arena_margin = 0.0;
  o.waypoints.waypoints = {{0, 0, 0}, {0, 0, 1}, {5.9, 0, 1}};  // the CG 10 cm from the wall: the box hits it
  const FlightRecord r = SimulateFlight(Spec(), o);
  EXPECT_EQ(r.status, FlightStatus::kWallCollision) << r.status_message;
  EXPECT_NE(r.status_message.find("hit a wall"), std::string::npos) << r.status_message;
  EXPECT_LT(r.duration, r.planned_duration);
  EXPECT_TRUE(r.vo_position.allFinite());
}

// The near-surface shortcut of BulletQuadrotor (collision pipeline only within kFreeFlightGap of
// a slab) gives the same flight, to the bit, as stepping the whole Bullet world every step —
// on a whole flight with take-off and landing, and on one that ends against a wall.
void ExpectSameFlight(const FlightRecord& a, const FlightRecord& b) {
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.status_message, b.status_message);
  EXPECT_EQ(a.duration, b.duration);
  EXPECT_TRUE(a.vo_truth == b.vo_truth);
  EXPECT_TRUE(a.vo_yaw == b.vo_yaw);
  EXPECT_TRUE(a.mocap_position == b.mocap_position);
  EXPECT_TRUE(a.mocap_attitude == b.mocap_attitude);
  EXPECT_EQ(a.tracking_rms, b.tracking_rms);
  EXPECT_EQ(a.tracking_peak, b.tracking_peak);
  EXPECT_TRUE(a.final_position == b.final_position);
}

TEST(FlightSimulator, CollisionTestsOnlyNearSurfacesGiveTheSameFlightAsEveryStep) {
  FlightOptions every = ShortFlight();
  every.collision = CollisionMode::kEveryStep;
  const FlightRecord reference = SimulateFlight(Spec(), every);
  const FlightRecord fast = SimulateFlight(Spec(), ShortFlight());
  ASSERT_EQ(reference.status, FlightStatus::kCompleted) << reference.status_message;
  ExpectSameFlight(fast, reference);
  // It landed where it took off: the floor contact at both ends went through the pipeline.
  EXPECT_LT(fast.final_position.norm(), 0.05);

  FlightOptions wall = ShortFlight();
  wall.use_waypoints = true;
  wall.arena_margin = 0.0;
  wall.waypoints.waypoints = {{0, 0, 0}, {0, 0, 1}, {5.9, 0, 1}};
  FlightOptions wall_every = wall;
  wall_every.collision = CollisionMode::kEveryStep;
  const FlightRecord hit = SimulateFlight(Spec(), wall);
  ASSERT_EQ(hit.status, FlightStatus::kWallCollision) << hit.status_message;
  ExpectSameFlight(hit, SimulateFlight(Spec(), wall_every));
}

TEST(FlightSimulator, FreeFlightSkipsTheCollisionPipelineAwayFromSurfaces) {
  const QuadrotorParams params;
  const ArenaOptions arena;
  BulletQuadrotor body(params, arena);
  BodyWrench hover;
  hover.thrust = params.mass * params.gravity * 1.5;  // climbs
  int steps = 0;
  while (body.State().position.z() < 1.5 && steps < 5000) {
    body.Step(hover, Eigen::Vector3d::Zero(), 0.002);
    ++steps;
  }
  ASSERT_LT(steps, 5000);
  const long long near_floor = body.CollisionSteps();
  EXPECT_GT(near_floor, 0);
  EXPECT_LT(near_floor, steps);
  hover.thrust = params.mass * params.gravity;  // no more climbing: far from every slab
  for (int i = 0; i < 100; ++i) body.Step(hover, Eigen::Vector3d::Zero(), 0.002);
  EXPECT_EQ(body.CollisionSteps(), near_floor);
  EXPECT_FALSE(body.LastContact().touching);
}

TEST(FlightSimulator, RotationVectorQuaternionEqualsAngleAxisOnBothSidesOfItsSeries) {
  for (double angle : {1e-9, 1e-5, 8.7e-4, 5e-3, 0.0199, 0.0201, 0.3, 2.0}) {
    const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
    const Eigen::Quaterniond expected(Eigen::AngleAxisd(angle, axis));
    const Eigen::Quaterniond q = RotationVectorQuaternion(angle * axis);
    EXPECT_NEAR(q.w(), expected.w(), 1e-16) << angle;
    EXPECT_LT((q.vec() - expected.vec()).norm(), 2e-17 + 2e-16 * expected.vec().norm()) << angle;
  }
  EXPECT_EQ(RotationVectorQuaternion(Eigen::Vector3d::Zero()).w(), 1.0);
}

TEST(FlightSimulator, DefaultOptionsAreValid) {
  EXPECT_NO_THROW(FlightOptions{}.Validate());
  EXPECT_NO_THROW(QuadrotorParams{}.Validate());
  EXPECT_NO_THROW(ThesisTrajectoryOptions{}.Validate());
  // The default inertia is the uniform box of the default mass and size (ROG-1).
  const QuadrotorParams p;
  EXPECT_NEAR(p.inertia.x(), p.mass / 12.0 * (p.size.y() * p.size.y() + p.size.z() * p.size.z()), 1e-4);
  EXPECT_NEAR(p.inertia.z(), p.mass / 12.0 * (p.size.x() * p.size.x() + p.size.y() * p.size.y()), 1e-4);
}

TEST(FlightSimulator, InvalidVehicleIsRefused) {
  FlightOptions o = ShortFlight();
  o.vehicle.omega_max = 300.0;  // 4 × 2.3 N cannot lift 3.75 kg
  EXPECT_THROW(SimulateFlight(Spec(), o), std::invalid_argument);
  o = ShortFlight();
  o.physics_rate = 100.0;
  EXPECT_THROW(SimulateFlight(Spec(), o), std::invalid_argument);
}

}  // namespace
}  // namespace vodoe::sim
