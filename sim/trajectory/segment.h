// One piece of a reference trajectory: a hover (with an optional minimum-jerk yaw turn), a
// minimum-jerk straight line between two points at rest, or an arc/circle at constant height
// whose angular speed ramps up and down with minimum-jerk blends.
//
//   Segment line = Segment::Line({0, 0, 1}, {0, 1, 1}, /*duration=*/4.0, /*yaw=*/M_PI / 2);
//   ReferenceState r = line.Evaluate(1.5);   // local time in [0, duration]
//
// Every segment starts and ends at rest (zero velocity and acceleration), so that any sequence
// of segments whose end points meet is C2; the jerk jumps at the joints.
#pragma once

#include <string>

#include <Eigen/Core>

#include "sim/trajectory/reference_state.h"

namespace vodoe::sim {

struct Segment {
  enum class Kind { kHold, kLine, kArc };

  Kind kind = Kind::kHold;
  std::string label;        // "climb", "circles", … for logs
  double duration = 0.0;    // s, > 0
  Eigen::Vector3d start = Eigen::Vector3d::Zero();  // hold position / line start
  Eigen::Vector3d end = Eigen::Vector3d::Zero();    // line end (= start for holds)
  double yaw_start = 0.0;   // rad: hold turns from yaw_start to yaw_end; lines hold yaw_start
  double yaw_end = 0.0;
  // Arc only: centre, radius, start angle θ0 (position = centre + r (cos θ, sin θ, 0)), the
  // signed total angle, the cruise angular speed |dθ/dt| and the ramp time at each end.
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0.0;
  double angle_start = 0.0;
  double angle_total = 0.0;
  double angular_speed = 0.0;
  double ramp_time = 0.0;
  bool yaw_follows = false;  // arc: yaw = yaw_start + (θ − θ0), the body x-axis along the velocity

  static Segment Hold(const Eigen::Vector3d& p, double duration, double yaw_from, double yaw_to,
                      std::string label = "hover");
  static Segment Line(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double duration,
                      double yaw, std::string label = "line");
  // An arc that covers `angle_total` (signed, rad) at cruise speed `angular_speed` (rad/s),
  // ramping from rest over `ramp_time` s at each end: duration = |angle_total|/ω + ramp_time.
  static Segment Arc(const Eigen::Vector3d& center, double radius, double angle_start,
                     double angle_total, double angular_speed, double ramp_time, double yaw,
                     bool yaw_follows, std::string label = "circles");

  ReferenceState Evaluate(double local_time) const;
  Eigen::Vector3d EndPosition() const;
  double EndYaw() const;
};

}  // namespace vodoe::sim
