// Main-effect and two-factor interaction means of a response over a factorial table, with the
// thesis' "mean variation" between the levels of a factor (figures 3.11, 3.15, 3.20, 3.23, 3.28:
// how much the response's mean moves when the factor goes from one level to the next).
//
//   std::vector<LevelMeans> m = MainEffectMeans(data, y);
//   m[1].means;       // mean of y at each level of factor 1
//   m[1].variation;   // mean at the last level - mean at the first (high - low for 2 levels)
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "estimation/linear_model/factorial_data.h"

namespace vodoe::estimation {

struct LevelMeans {
  std::string factor;
  std::vector<std::string> levels;
  Eigen::VectorXd means;         // per level, in coding order
  Eigen::VectorXi counts;        // runs per level
  Eigen::VectorXd steps;         // means[l+1] - means[l]: the variation between consecutive levels
  double variation = 0.0;        // means[last] - means[first]
  double range = 0.0;            // max - min of the level means
};

struct InteractionMeans {
  std::string name;              // "A*B"
  std::vector<std::string> levels_a, levels_b;
  Eigen::MatrixXd means;         // (level of A, level of B); NaN for an empty cell
  Eigen::MatrixXi counts;
};

// Marginal (unweighted by cell) means of y at each level of every categorical factor; covariates
// are skipped. Throws std::invalid_argument when y has the wrong length or a non-finite value.
std::vector<LevelMeans> MainEffectMeans(const FactorialData& data, const Eigen::Ref<const Eigen::VectorXd>& y);

// Cell means of y over the levels of factors a and b (both categorical).
InteractionMeans TwoFactorMeans(const FactorialData& data, const Eigen::Ref<const Eigen::VectorXd>& y, std::size_t a,
                                std::size_t b);

}  // namespace vodoe::estimation
