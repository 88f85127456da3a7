#include "sim/trajectory/waypoint_trajectory.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "sim/trajectory/thesis_trajectory.h"

namespace vodoe::sim {

Trajectory BuildWaypointTrajectory(const WaypointTrajectoryOptions& o) {
  if (o.waypoints.size() < 2) {
    throw std::invalid_argument("A waypoint trajectory needs at least two waypoints; " +
                                std::to_string(o.waypoints.size()) + " given.");
  }
  for (const auto& [name, value] : {std::pair{"speed", o.speed}, std::pair{"hover_time", o.hover_time},
                                    std::pair{"yaw_rate", o.yaw_rate}}) {
    if (!(value > 0.0)) {
      std::ostringstream msg;
      msg << "The waypoint trajectory setting " << name << " = " << value << " must be positive.";
      throw std::invalid_argument(msg.str());
    }
  }
  Trajectory t;
  double yaw = o.fixed_yaw;
  t.Append(Segment::Hold(o.waypoints[0], o.hover_time, yaw, yaw, "hover 0"));
  for (std::size_t i = 1; i < o.waypoints.size(); ++i) {
    const Eigen::Vector3d a = o.waypoints[i - 1], b = o.waypoints[i];
    const Eigen::Vector3d d = b - a;
    if (d.norm() < 1e-9) continue;
    if (o.yaw_following && d.head<2>().norm() > 1e-6) {
      Segment turn = HoverTurn(a, yaw, std::atan2(d.y(), d.x()), 0.0 + 1e-3, o.yaw_rate, "yaw turn");
      if (std::abs(turn.yaw_end - turn.yaw_start) > 1e-9) {
        yaw = turn.EndYaw();
        t.Append(std::move(turn));
      }
    }
    t.Append(Segment::Line(a, b, MinJerkDuration(d.norm(), o.speed), yaw, "line " + std::to_string(i)));
    t.Append(Segment::Hold(b, o.hover_time, yaw, yaw, "hover " + std::to_string(i)));
  }
  return t;
}

}  // namespace vodoe::sim
