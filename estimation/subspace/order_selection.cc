#include "estimation/subspace/order_selection.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace vodoe::estimation {

Eigen::Index SelectOrderLargestGap(const Eigen::VectorXd& singular_values, Eigen::Index max_order) {
  if (max_order < 1 || singular_values.size() < max_order + 1) {
    std::ostringstream msg;
    msg << "order selection: " << singular_values.size() << " singular values cannot decide an order up to "
        << max_order << "; max_order + 1 values and max_order >= 1 are needed";
    throw std::invalid_argument(msg.str());
  }
  if (!(singular_values[0] > 0.0)) {
    throw std::invalid_argument("order selection: all singular values are zero; the outputs carry no signal");
  }
  Eigen::Index best = 1;
  double best_gap = -std::numeric_limits<double>::infinity();
  for (Eigen::Index n = 1; n <= max_order; ++n) {
    const double hi = singular_values[n - 1];
    const double lo = singular_values[n];
    if (!(hi > 0.0)) break;
    const double gap = lo > 0.0 ? std::log(hi / lo) : std::numeric_limits<double>::infinity();
    if (gap > best_gap) {
      best_gap = gap;
      best = n;
    }
    if (std::isinf(gap)) break;
  }
  return best;
}

}  // namespace vodoe::estimation
