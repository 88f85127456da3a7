#include "estimation/linear_model/normal_log_cdf.h"

#include <cmath>

#include <boost/math/constants/constants.hpp>
#include <boost/math/special_functions/erf.hpp>

namespace vodoe::estimation {

NormalLogCdfMills NormalLogCdf(double u) {
  const double log_pdf = -0.5 * u * u - 0.5 * std::log(2.0 * boost::math::constants::pi<double>());
  if (u > -30.0) {
    const double cdf = 0.5 * boost::math::erfc(-u / boost::math::constants::root_two<double>());
    const double log_cdf = std::log(cdf);
    return {log_cdf, std::exp(log_pdf - log_cdf)};
  }
  const double u2 = u * u, series = 1.0 - 1.0 / u2 + 3.0 / (u2 * u2);
  const double log_cdf = log_pdf - std::log(-u) + std::log(series);
  return {log_cdf, -u / series};
}

}  // namespace vodoe::estimation
