// The automatic choice of the model order from the singular values of the weighted projection
// (moesp.h, po_moesp.h): the largest logarithmic gap, the rule of SLICOT IB01OD with TOL < 0.
//
//   Eigen::Index n = SelectOrderLargestGap(cs.singular_values, /*max_order=*/s - 1);
#pragma once

#include <Eigen/Core>

namespace vodoe::estimation {

// The n in 1..max_order that maximises log(sigma_n / sigma_{n+1}); a zero sigma_{n+1} after a
// non-zero sigma_n is an infinite gap and wins at the first such n. Throws std::invalid_argument
// when max_order < 1, there are not max_order + 1 values, or all of them are zero.
Eigen::Index SelectOrderLargestGap(const Eigen::VectorXd& singular_values, Eigen::Index max_order);

}  // namespace vodoe::estimation
