#include "sim/vehicle/arena.h"

#include <sstream>
#include <stdexcept>

namespace vodoe::sim {

void ArenaOptions::Validate() const {
  for (int i = 0; i < 3; ++i) {
    if (!(min_corner[i] < max_corner[i])) {
      std::ostringstream msg;
      msg << "The arena corner min_corner[" << i << "] = " << min_corner[i]
          << " must be below max_corner[" << i << "] = " << max_corner[i] << ".";
      throw std::invalid_argument(msg.str());
    }
  }
  if (!Contains(Eigen::Vector3d::Zero(), 0.0)) {
    throw std::invalid_argument("The arena must contain the take-off point (0, 0, 0).");
  }
}

bool ArenaOptions::Contains(const Eigen::Vector3d& p, double margin) const {
  for (int i = 0; i < 3; ++i) {
    const double lo = min_corner[i] + (i == 2 ? 0.0 : margin);
    if (p[i] < lo - 1e-12 || p[i] > max_corner[i] - margin + 1e-12) return false;
  }
  return true;
}

}  // namespace vodoe::sim
