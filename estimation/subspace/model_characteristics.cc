#include "estimation/subspace/model_characteristics.h"

#include <algorithm>
#include <numbers>
#include <stdexcept>

#include <Eigen/SVD>
#include <boost/math/tools/minima.hpp>

#include "estimation/subspace/model_invariants.h"

namespace vodoe::estimation {

Eigen::VectorXd FrequencyResponseSingularValues(const StateSpaceModel& model, double omega) {
  return Eigen::JacobiSVD<Eigen::MatrixXcd>(FrequencyResponse(model, omega)).singularValues();
}

ModelCharacteristics ComputeModelCharacteristics(const StateSpaceModel& model, const Eigen::MatrixXd& outputs,
                                                 const CharacteristicsOptions& options) {
  ValidateStateSpaceModel(model, "model characteristics");
  if (options.grid_points < 2) {
    throw std::invalid_argument("model characteristics: grid_points must be at least 2");
  }
  ModelCharacteristics mc;
  const Eigen::VectorXd sv_b = Eigen::JacobiSVD<Eigen::MatrixXd>(model.B).singularValues();
  mc.dsigma_B = sv_b.size() > 0 ? sv_b.maxCoeff() - sv_b.minCoeff() : 0.0;

  const int points = options.grid_points;
  const double step = std::numbers::pi / (points - 1);
  const Eigen::Index count = std::min(model.Inputs(), model.Outputs());
  Eigen::MatrixXd grid(count, points);
  for (int k = 0; k < points; ++k) grid.col(k) = FrequencyResponseSingularValues(model, k * step).head(count);
  mc.sigma_G_max.resize(count);
  mc.omega_at_max.resize(count);
  for (Eigen::Index i = 0; i < count; ++i) {
    Eigen::Index best = 0;
    double best_value = grid.row(i).maxCoeff(&best);
    double best_omega = best * step;
    // Refine in the bracket of the neighbouring grid points (clamped to [0, pi]).
    const double lo = std::max(0.0, (best - 1) * step);
    const double hi = std::min(std::numbers::pi, (best + 1) * step);
    const auto negative = [&](double omega) { return -FrequencyResponseSingularValues(model, omega)[i]; };
    const std::pair<double, double> refined = boost::math::tools::brent_find_minima(negative, lo, hi, options.refine_bits);
    if (-refined.second > best_value) {
      best_value = -refined.second;
      best_omega = refined.first;
    }
    mc.sigma_G_max[i] = best_value;
    mc.omega_at_max[i] = best_omega;
  }
  if (outputs.size() > 0) mc.e_max = outputs.rowwise().norm().maxCoeff();
  return mc;
}

}  // namespace vodoe::estimation
