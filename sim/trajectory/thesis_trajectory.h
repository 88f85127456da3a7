// The thesis trajectory (section 1.3.6): take off from (0, 0, 0), climb to (0, 0, h), fly a
// straight line to (0, L, h), fly circles at constant height at the trajectory angular velocity
// (TAV) starting and ending at (0, L, h), fly back to (0, 0, h), descend and land at the origin,
// with a hover pause between segments. With yaw following (YF) the body x-axis points along the
// horizontal velocity (the yaw turns to the next heading during each hover pause); without it
// the yaw stays fixed.
//
//   ThesisTrajectoryOptions o;                      // documented defaults below
//   Trajectory t = BuildThesisTrajectory(1.0, 0.6, /*yaw_following=*/true, o);
//
// The text gives neither the circle's radius nor its centre nor the number of laps ("centered
// in (0,1,z)" yet starting and ending there): the defaults below are this project's choice —
// a 1 m circle through (0, 1, h) centred 1 m East of it, two laps counter-clockwise.
#pragma once

#include "sim/trajectory/trajectory.h"

namespace vodoe::sim {

struct ThesisTrajectoryOptions {
  // Length of the straight line from above the take-off point to the circle, m (thesis: 1).
  double line_length = 1.0;
  // Bearing of the line from the take-off point, rad from the x (East) axis (thesis: North).
  double line_bearing = 1.5707963267948966;
  // Circle radius, m. Larger radii raise the speed (r·TAV) and centripetal acceleration (r·TAV²).
  double circle_radius = 1.0;
  // Bearing of the circle's centre seen from the line's end, rad from East (0: centre East).
  double circle_center_bearing = 0.0;
  // Number of laps; a whole number keeps start and end at the same point.
  double laps = 2.0;
  // Time on the circles, s; 0 = off (the circles last laps·2π/TAV). When set, the laps at each
  // TAV are the whole number nearest circle_time·TAV/2π (at least 1, see ThesisLaps) and `laps`
  // is not used: flights at every TAV then last about as long, so that an estimate that depends
  // on the flight's length (the fitted white-noise term N) does not vary with TAV through it.
  // The thesis' levels 0.2 and 0.6 rad/s with circle_time = 20π s (2 laps at 0.2) fly 2 and 6.
  double circle_time = 0.0;
  // +1 counter-clockwise, −1 clockwise (seen from above).
  int direction = 1;
  // Peak vertical speed of the climb and the descent, m/s.
  double climb_speed = 0.5;
  // Peak speed of the straight lines, m/s.
  double cruise_speed = 0.5;
  // Time over which the angular speed ramps up to TAV (and down at the end), s.
  double ramp_time = 4.0;
  // Hover pause between segments, s; lengthened when a yaw turn needs longer.
  double hover_time = 3.0;
  // Time on the ground before take-off and after landing, s.
  double ground_time = 1.0;
  // Peak yaw rate of the yaw turns in the hover pauses, rad/s.
  double yaw_rate = 0.5;
  // Yaw without yaw following (and at take-off), rad.
  double fixed_yaw = 0.0;

  // Throws std::invalid_argument naming the field, its value and the rule.
  void Validate() const;
};

// The laps flown at `tav`: options.laps, or with circle_time > 0 the whole number of laps
// nearest circle_time·tav/2π, at least 1.
double ThesisLaps(const ThesisTrajectoryOptions& options, double tav);

Trajectory BuildThesisTrajectory(double height, double tav, bool yaw_following,
                                 const ThesisTrajectoryOptions& options = {});

// A hover at `p` that turns the yaw from `yaw_from` to the nearest equivalent of `heading`
// (mod 2π), lasting at least `hover_time` and long enough at peak rate `yaw_rate`.
Segment HoverTurn(const Eigen::Vector3d& p, double yaw_from, double heading, double hover_time,
                  double yaw_rate, const char* label = "hover");

// The duration of a minimum-jerk move of `distance` at peak speed `peak_speed`.
double MinJerkDuration(double distance, double peak_speed);

}  // namespace vodoe::sim
