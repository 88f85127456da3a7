#include "sim/trajectory/min_jerk.h"

#include <algorithm>

namespace vodoe::sim {

MinJerk MinJerkBlend(double u) {
  u = std::clamp(u, 0.0, 1.0);
  const double u2 = u * u, u3 = u2 * u;
  MinJerk s;
  s.value = u3 * (10.0 - 15.0 * u + 6.0 * u2);
  s.d1 = u2 * (30.0 - 60.0 * u + 30.0 * u2);
  s.d2 = u * (60.0 - 180.0 * u + 120.0 * u2);
  s.d3 = 60.0 - 360.0 * u + 360.0 * u2;
  if (u <= 0.0 || u >= 1.0) s.d3 = 0.0;  // at rest outside the blend
  return s;
}

double MinJerkIntegral(double u) {
  u = std::clamp(u, 0.0, 1.0);
  const double u4 = u * u * u * u;
  return u4 * (2.5 - 3.0 * u + u * u);
}

}  // namespace vodoe::sim
