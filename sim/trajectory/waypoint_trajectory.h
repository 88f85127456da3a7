// A general trajectory through waypoints for campaigns other than the thesis: minimum-jerk
// straight lines between consecutive waypoints, each stopping at rest, with a hover pause (and,
// with yaw following, a yaw turn to the next heading) at every waypoint.
//
//   WaypointTrajectoryOptions o;
//   o.waypoints = {{0, 0, 0}, {0, 0, 1.5}, {2, 0, 1.5}, {2, 2, 1.5}, {0, 0, 1.5}, {0, 0, 0}};
//   Trajectory t = BuildWaypointTrajectory(o);
#pragma once

#include <vector>

#include <Eigen/Core>

#include "sim/trajectory/trajectory.h"

namespace vodoe::sim {

struct WaypointTrajectoryOptions {
  // The points to visit in order, m; the first is the start (normally the take-off point).
  std::vector<Eigen::Vector3d> waypoints;
  // Peak speed on each line, m/s.
  double speed = 0.5;
  // Pause at each waypoint, s.
  double hover_time = 2.0;
  // Body x-axis along the horizontal velocity (yaw turns at the waypoints); vertical lines keep
  // the current yaw.
  bool yaw_following = false;
  double fixed_yaw = 0.0;   // rad, the yaw without yaw following
  double yaw_rate = 0.5;    // rad/s, peak rate of the yaw turns
};

// Throws std::invalid_argument when fewer than two waypoints are given or a setting is not positive.
Trajectory BuildWaypointTrajectory(const WaypointTrajectoryOptions& options);

}  // namespace vodoe::sim
