#include "estimation/time_series.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace vodoe::estimation {

std::string TimeSeries::AxisName(Eigen::Index axis) const {
  if (axis >= 0 && static_cast<std::size_t>(axis) < names.size()) return names[static_cast<std::size_t>(axis)];
  return "column " + std::to_string(axis + 1);
}

Eigen::Index FirstNonFinite(const Eigen::Ref<const Eigen::VectorXd>& values) {
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) return i;
  }
  return -1;
}

void ValidateTimeSeries(const TimeSeries& series, const std::string& what) {
  if (!(series.rate_hz > 0.0) || !std::isfinite(series.rate_hz)) {
    std::ostringstream msg;
    msg << what << ": the sample rate is " << series.rate_hz << " Hz; it must be a positive number";
    throw std::invalid_argument(msg.str());
  }
  if (series.samples.rows() == 0 || series.samples.cols() == 0) {
    throw std::invalid_argument(what + ": the series has no samples");
  }
  for (Eigen::Index c = 0; c < series.samples.cols(); ++c) {
    const Eigen::Index bad = FirstNonFinite(series.samples.col(c));
    if (bad >= 0) {
      std::ostringstream msg;
      msg << what << ": sample " << bad << " (t = " << static_cast<double>(bad) / series.rate_hz
          << " s) of " << series.AxisName(c) << " is " << series.samples(bad, c)
          << "; every sample must be finite";
      throw std::invalid_argument(msg.str());
    }
  }
}

}  // namespace vodoe::estimation
