#include "sim/vo_error/coefficient_model.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace vodoe::sim {

double LinearCoefficientModel::Evaluate(const std::map<std::string, double>& factors) const {
  if (!present) return 0.0;
  if (coef.size() != terms.size() + 1) {
    throw std::invalid_argument("A coefficient model needs one more coefficient than terms (the intercept); found " +
                                std::to_string(coef.size()) + " coefficients for " + std::to_string(terms.size()) +
                                " terms.");
  }
  double v = coef[0];
  for (std::size_t i = 0; i < terms.size(); ++i) {
    const auto it = factors.find(terms[i]);
    if (it == factors.end()) {
      std::ostringstream msg;
      msg << "The coefficient model uses the factor '" << terms[i] << "', which this run does not set; known:";
      for (const auto& [name, value] : factors) msg << " " << name;
      msg << ".";
      throw std::invalid_argument(msg.str());
    }
    v += coef[i + 1] * it->second;
  }
  return v;
}

EvaluatedNoise ApplyNonPositivePolicy(const AxisNoiseCoefficients& raw, NonPositivePolicy policy,
                                      const std::string& cell) {
  EvaluatedNoise out;
  out.coefficients = raw;
  auto fail = [&](const char* name, int axis, double value, const char* rule) {
    std::ostringstream msg;
    msg << "At " << cell << " the VO error coefficient " << name << " on axis " << kAxisNames[axis]
        << " evaluates to " << value << ", but " << rule
        << "; state a policy (error_model.noise.non_positive_policy: thesis) or change the model.";
    throw std::invalid_argument(msg.str());
  };
  for (int a = 0; a < 3; ++a) {
    NoiseCoefficients& c = out.coefficients[a];
    const std::array<std::pair<const char*, double*>, 3> signed_terms = {
        {{"N", &c.N}, {"K", &c.K}, {"R", &c.R}}};
    for (const auto& [name, value] : signed_terms) {
      if (*value >= 0.0 || !std::isfinite(*value)) continue;
      if (policy == NonPositivePolicy::kError) fail(name, a, *value, "it must not be negative");
      out.adjustments.push_back({cell, name, a, *value, "absolute value taken"});
      *value = std::abs(*value);
    }
    if (!c.HasGaussMarkov()) continue;
    for (const auto& [name, value] : {std::pair{"T_B", c.T_B}, std::pair{"Q_B", c.Q_B}}) {
      if (value > 0.0) continue;
      if (policy == NonPositivePolicy::kError) fail(name, a, value, "it must be positive");
      out.adjustments.push_back({cell, name, a, value, "Gauss-Markov term dropped"});
    }
    if (!(c.T_B > 0.0) || !(c.Q_B > 0.0)) c.T_B = c.Q_B = 0.0;
  }
  return out;
}

EvaluatedNoise EvaluateNoiseModels(const NoiseModelSet& models, const std::map<std::string, double>& factors,
                                   bool yaw_following, NonPositivePolicy policy, const std::string& cell) {
  const CoefficientModels& m = yaw_following ? models.with_yf : models.without_yf;
  AxisNoiseCoefficients raw{};
  for (int a = 0; a < 3; ++a) {
    raw[a].N = m[0][a].Evaluate(factors);
    raw[a].K = m[1][a].Evaluate(factors);
    raw[a].T_B = m[2][a].Evaluate(factors);
    raw[a].Q_B = m[3][a].Evaluate(factors);
    raw[a].R = m[4][a].Evaluate(factors);
  }
  return ApplyNonPositivePolicy(raw, policy, cell);
}

}  // namespace vodoe::sim
