// The flying arena: an axis-aligned box with a floor at z = min.z, walls and a ceiling, in the
// world frame whose origin is the take-off point (x East, y North, z Up; section 1.3.5).
//
// The thesis arena is 12 × 6 × 4 m (section 1.3.2); where the take-off point sits in it is not
// stated, so the default puts it at the centre of the floor.
#pragma once

#include <string>

#include <Eigen/Core>

namespace vodoe::sim {

struct ArenaOptions {
  // Corner of the box with the smallest coordinates, m. Default: 12 × 6 m floor centred on the
  // take-off point.
  Eigen::Vector3d min_corner{-6.0, -3.0, 0.0};
  // Opposite corner, m. Default height 4 m.
  Eigen::Vector3d max_corner{6.0, 3.0, 4.0};

  // Throws std::invalid_argument unless min < max on every axis and the origin is inside.
  void Validate() const;
  bool Contains(const Eigen::Vector3d& p, double margin) const;
};

}  // namespace vodoe::sim
