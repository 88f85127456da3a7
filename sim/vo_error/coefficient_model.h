// The noise coefficients of a flight as linear models in the factors, split by yaw following
// (the thesis' chapter 4 models, Table 4.1: coefficient = a + b·x₁ [+ c·x₂ [+ d·x₃]], factors in
// natural units), and the policy for models that evaluate to non-positive values.
//
//   NoiseModelSet models = ThesisNoiseModels();           // sim/vo_error/thesis_models.h
//   EvaluatedNoise e = EvaluateNoiseModels(models, {{"height", 2}, {"tav", 0.6}, {"light", 100}},
//                                          /*yaw_following=*/false, NonPositivePolicy::kThesis,
//                                          "run 4 (height=2, tav=0.6, yf=no, light=100)");
//   e.coefficients[0].N;  e.adjustments;                  // every value the policy changed
//
// Policies. N, K and R enter the PSD squared (eq. 2.19), so their sign is immaterial: kThesis
// takes |N|, |K|, |R|. A non-positive T_B or Q_B has no meaning: kThesis drops the Gauss-Markov
// term of that axis (both set to 0). kError throws, naming the cell, coefficient, axis and value.
#pragma once

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sim/vo_error/noise_coefficients.h"

namespace vodoe::sim {

// c = coef[0] + Σ coef[i+1]·factor(terms[i]).
struct LinearCoefficientModel {
  std::vector<std::string> terms;
  std::vector<double> coef;  // size terms.size() + 1
  bool present = false;      // an absent model means the coefficient is 0

  // Throws std::invalid_argument naming a term missing from `factors`.
  double Evaluate(const std::map<std::string, double>& factors) const;
};

// models[coefficient][axis], coefficient in the order N, K, T_B, Q_B, R.
using CoefficientModels = std::array<std::array<LinearCoefficientModel, 3>, 5>;

struct NoiseModelSet {
  CoefficientModels without_yf;
  CoefficientModels with_yf;
};

enum class NonPositivePolicy {
  kError,   // a non-positive value is an error naming the cell
  kThesis,  // |N|, |K|, |R|; the Gauss-Markov term dropped where T_B ≤ 0 or Q_B ≤ 0
};

// One value the policy changed, for the run log and the results.
struct CoefficientAdjustment {
  std::string cell;         // e.g. "run 4 (height=2, tav=0.6, yf=no, light=100)"
  std::string coefficient;  // "N", "K", "T_B", "Q_B", "R"
  int axis = 0;             // 0 x, 1 y, 2 z
  double value = 0.0;       // as evaluated
  std::string action;       // "absolute value taken", "Gauss-Markov term dropped"
};

struct EvaluatedNoise {
  AxisNoiseCoefficients coefficients{};
  std::vector<CoefficientAdjustment> adjustments;
};

EvaluatedNoise EvaluateNoiseModels(const NoiseModelSet& models, const std::map<std::string, double>& factors,
                                   bool yaw_following, NonPositivePolicy policy, const std::string& cell);

// Applies the policy to coefficients given directly (per cell); same rules and messages.
EvaluatedNoise ApplyNonPositivePolicy(const AxisNoiseCoefficients& raw, NonPositivePolicy policy,
                                      const std::string& cell);

}  // namespace vodoe::sim
