#include "sim/trajectory/thesis_trajectory.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "sim/trajectory/min_jerk.h"

namespace vodoe::sim {

namespace {

void RequirePositive(const char* field, double value) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    std::ostringstream msg;
    msg << "The trajectory setting " << field << " = " << value << " must be a positive number.";
    throw std::invalid_argument(msg.str());
  }
}

double WrapToPi(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

}  // namespace

void ThesisTrajectoryOptions::Validate() const {
  RequirePositive("line_length", line_length);
  RequirePositive("circle_radius", circle_radius);
  RequirePositive("laps", laps);
  RequirePositive("climb_speed", climb_speed);
  RequirePositive("cruise_speed", cruise_speed);
  RequirePositive("ramp_time", ramp_time);
  RequirePositive("hover_time", hover_time);
  RequirePositive("ground_time", ground_time);
  RequirePositive("yaw_rate", yaw_rate);
  if (!(circle_time >= 0.0) || !std::isfinite(circle_time)) {
    std::ostringstream msg;
    msg << "The trajectory setting circle_time = " << circle_time << " s must be 0 (off) or a positive time.";
    throw std::invalid_argument(msg.str());
  }
  if (direction != 1 && direction != -1) {
    throw std::invalid_argument("The trajectory setting direction = " + std::to_string(direction) +
                                " must be 1 (counter-clockwise) or -1 (clockwise).");
  }
}

double ThesisLaps(const ThesisTrajectoryOptions& o, double tav) {
  if (!(o.circle_time > 0.0)) return o.laps;
  return std::max(1.0, std::round(o.circle_time * tav / (2.0 * std::numbers::pi)));
}

double MinJerkDuration(double distance, double peak_speed) {
  return kMinJerkPeakSlope * distance / peak_speed;
}

Segment HoverTurn(const Eigen::Vector3d& p, double yaw_from, double heading, double hover_time,
                  double yaw_rate, const char* label) {
  const double yaw_to = yaw_from + WrapToPi(heading - yaw_from);
  const double turn = MinJerkDuration(std::abs(yaw_to - yaw_from), yaw_rate);
  return Segment::Hold(p, std::max(hover_time, turn), yaw_from, yaw_to, label);
}

Trajectory BuildThesisTrajectory(double height, double tav, bool yaw_following,
                                 const ThesisTrajectoryOptions& o) {
  o.Validate();
  if (!(height > 0.0) || !std::isfinite(height)) {
    std::ostringstream msg;
    msg << "The flight height " << height << " m must be positive.";
    throw std::invalid_argument(msg.str());
  }
  if (!(tav > 0.0) || !std::isfinite(tav)) {
    std::ostringstream msg;
    msg << "The trajectory angular velocity (TAV) " << tav << " rad/s must be positive.";
    throw std::invalid_argument(msg.str());
  }
  const double laps = ThesisLaps(o, tav);
  const double angle_total = o.direction * laps * 2.0 * std::numbers::pi;
  if (std::abs(angle_total) / tav < o.ramp_time) {
    std::ostringstream msg;
    msg << "The circles (" << laps << " laps at TAV " << tav << " rad/s) are shorter than the "
        << "angular-speed ramp of " << o.ramp_time << " s; lower ramp_time or add laps.";
    throw std::invalid_argument(msg.str());
  }
  const Eigen::Vector3d ground(0, 0, 0), top(0, 0, height);
  const Eigen::Vector3d line_dir(std::cos(o.line_bearing), std::sin(o.line_bearing), 0.0);
  const Eigen::Vector3d circle_entry = top + o.line_length * line_dir;
  const Eigen::Vector3d center =
      circle_entry + o.circle_radius * Eigen::Vector3d(std::cos(o.circle_center_bearing),
                                                       std::sin(o.circle_center_bearing), 0.0);
  const double angle_start = o.circle_center_bearing + std::numbers::pi;  // entry seen from centre
  const double fixed = o.fixed_yaw;
  const double line_heading = o.line_bearing;
  const double arc_heading = angle_start + o.direction * std::numbers::pi / 2.0;
  const double back_heading = o.line_bearing + std::numbers::pi;

  Trajectory t;
  t.Append(Segment::Hold(ground, o.ground_time, fixed, fixed, "ground"));
  t.Append(Segment::Line(ground, top, MinJerkDuration(height, o.climb_speed), fixed, "climb"));
  double yaw = fixed;
  auto hover = [&](const Eigen::Vector3d& p, double heading) {
    Segment s = yaw_following ? HoverTurn(p, yaw, heading, o.hover_time, o.yaw_rate)
                              : Segment::Hold(p, o.hover_time, yaw, yaw);
    yaw = s.EndYaw();
    t.Append(std::move(s));
  };
  hover(top, line_heading);
  t.Append(Segment::Line(top, circle_entry, MinJerkDuration(o.line_length, o.cruise_speed), yaw, "line"));
  hover(circle_entry, arc_heading);
  Segment arc = Segment::Arc(center, o.circle_radius, angle_start, angle_total, tav, o.ramp_time, yaw,
                             yaw_following, "circles");
  // The arc ends at its entry point up to rounding; pin it there so the next segment meets.
  arc.end = circle_entry;
  yaw = arc.EndYaw();
  t.Append(std::move(arc));
  hover(circle_entry, back_heading);
  t.Append(Segment::Line(circle_entry, top, MinJerkDuration(o.line_length, o.cruise_speed), yaw, "line back"));
  t.Append(Segment::Hold(top, o.hover_time, yaw, yaw, "hover"));
  t.Append(Segment::Line(top, ground, MinJerkDuration(height, o.climb_speed), yaw, "descent"));
  t.Append(Segment::Hold(ground, o.ground_time, yaw, yaw, "ground"));
  return t;
}

}  // namespace vodoe::sim
