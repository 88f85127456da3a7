#include "sim/sensors/vo_clock.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace vodoe::sim {

void VoSensorOptions::Validate() const {
  if (!(rate > 0.0) || !std::isfinite(rate)) {
    std::ostringstream msg;
    msg << "The VO rate " << rate << " Hz must be positive.";
    throw std::invalid_argument(msg.str());
  }
  if (!(jitter >= 0.0) || jitter > 0.2 / rate) {
    std::ostringstream msg;
    msg << "The VO timestamp jitter " << jitter << " s must lie in [0, 0.2/rate = " << 0.2 / rate << "] s.";
    throw std::invalid_argument(msg.str());
  }
}

VoClock::VoClock(const VoSensorOptions& options, const StreamKey& key) : options_(options), rng_(key) {
  options_.Validate();
}

std::vector<double> VoClock::Times(double duration) {
  const double period = 1.0 / options_.rate;
  const auto n = static_cast<std::size_t>(std::floor(duration * options_.rate + 1e-9)) + 1;
  std::vector<double> t(n);
  for (std::size_t j = 0; j < n; ++j) {
    double jitter = 0.0;
    if (options_.jitter > 0.0) jitter = std::clamp(options_.jitter * rng_.Normal(), -0.4 * period, 0.4 * period);
    t[j] = std::clamp(j * period + jitter, 0.0, duration);
  }
  return t;
}

}  // namespace vodoe::sim
