#include "doe/pilot_bootstrap.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Dense>
#include <boost/math/distributions/chi_squared.hpp>

#include "doe/allocation_power.h"
#include "sim/random_stream.h"

namespace vodoe::doe {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// The stream of the truth draws (sim::StreamId::kUser + 40: ids below are the simulator's and the
// permutation draws').
constexpr auto kTruthStream = static_cast<sim::StreamId>(static_cast<std::uint32_t>(sim::StreamId::kUser) + 40);

// A cell keeps its own variance from this many flights on (ν_c ≥ 4): below, s²_c ν/χ²_ν has an
// infinite variance (ν ≤ 4) or mean (ν ≤ 2), and sixteen such draws of a 2^4 flown three times
// (ν_c = 2) made every assurance near 0.2 whatever was added — the pooled value (ν = N − p) says
// more. Heteroscedasticity then shows only in cells flown five times or more.
constexpr int kOwnVarianceFlights = 5;

// χ²(ν) by inversion of a uniform on (0, 1): one stream word per variate, whatever ν.
double ChiSquared(sim::RandomStream& rng, int nu) {
  return boost::math::quantile(boost::math::chi_squared_distribution<double>(nu), rng.UniformOpen());
}

}  // namespace

std::vector<std::vector<int>> FullDesignLevels(std::size_t factors) {
  const std::size_t cells = std::size_t{1} << factors;
  std::vector<std::vector<int>> levels(cells, std::vector<int>(factors, 0));
  for (std::size_t c = 0; c < cells; ++c) {
    for (std::size_t f = 0; f < factors; ++f) levels[c][f] = static_cast<int>((c >> f) & 1U);
  }
  return levels;
}

Eigen::VectorXd CellLeastSquares(const Eigen::MatrixXd& coded, const std::vector<int>& counts, const std::vector<double>& sums,
                                 Eigen::MatrixXd* gram_inverse) {
  const Eigen::Index p = coded.cols();
  Eigen::MatrixXd xtx = Eigen::MatrixXd::Zero(p, p);
  Eigen::VectorXd xty = Eigen::VectorXd::Zero(p);
  for (std::size_t c = 0; c < counts.size(); ++c) {
    if (counts[c] == 0) continue;
    const auto row = coded.row(static_cast<Eigen::Index>(c));
    xtx += counts[c] * row.transpose() * row;
    xty += sums[c] * row.transpose();
  }
  const Eigen::MatrixXd g = xtx.ldlt().solve(Eigen::MatrixXd::Identity(p, p));
  if (gram_inverse != nullptr) *gram_inverse = g;
  return g * xty;
}

PilotFit FitPilot(const PilotData& pilot, std::size_t response, const std::string& model_choice) {
  const std::size_t k = pilot.factors.size(), cells = std::size_t{1} << k;
  if (response >= pilot.responses.size() || pilot.values.size() != pilot.responses.size() ||
      pilot.values[response].size() != pilot.cells.size()) {
    throw std::invalid_argument("FitPilot: response " + std::to_string(response) + " has no values for every pilot flight.");
  }
  const std::vector<std::vector<int>> levels = FullDesignLevels(k);
  PilotFit fit;
  fit.response = pilot.responses[response];
  fit.counts.assign(cells, 0);
  std::vector<double> sum(cells, 0.0);
  const std::vector<double>& y = pilot.values[response];
  for (std::size_t i = 0; i < pilot.cells.size(); ++i) {
    const auto c = static_cast<std::size_t>(pilot.cells[i]);
    if (c >= cells) throw std::invalid_argument("FitPilot: flight " + std::to_string(i) + " names cell " + std::to_string(c) + ".");
    ++fit.counts[c];
    sum[c] += y[i];
  }
  std::string model = model_choice;
  if (model == "auto") model = AllocationEstimable(levels, fit.counts, estimation::ModelTerms::TwoWay(k)) ? "2way" : "main";
  fit.model = model;
  fit.terms = estimation::ModelTerms::Parse(model, pilot.factors);
  if (!AllocationEstimable(levels, fit.counts, fit.terms)) {
    int flown = 0;
    for (int n : fit.counts) flown += n > 0 ? 1 : 0;
    throw std::invalid_argument(pilot.source + ": the pilot's " + std::to_string(pilot.cells.size()) + " flights in " +
                                std::to_string(flown) + " of the " + std::to_string(cells) + " cells are too few to fit the " +
                                model + " ANOVA model of " + fit.response +
                                " with an error degree of freedom; fly at least one replicate of the design first.");
  }
  fit.coded = CodedCellRows(levels, fit.terms);
  const Eigen::Index p = fit.coded.cols();
  fit.cell_means.assign(cells, kNaN);
  for (std::size_t c = 0; c < cells; ++c) {
    if (fit.counts[c] > 0) fit.cell_means[c] = sum[c] / fit.counts[c];
  }
  fit.beta = CellLeastSquares(fit.coded, fit.counts, sum, &fit.gram_inverse);
  std::vector<double> within(cells, 0.0);
  double rss = 0.0;
  for (std::size_t i = 0; i < pilot.cells.size(); ++i) {
    const auto c = static_cast<std::size_t>(pilot.cells[i]);
    const double r = y[i] - fit.coded.row(static_cast<Eigen::Index>(c)).dot(fit.beta);
    rss += r * r;
    within[c] += (y[i] - fit.cell_means[c]) * (y[i] - fit.cell_means[c]);
  }
  fit.pooled_df = static_cast<int>(pilot.cells.size()) - static_cast<int>(p);
  fit.pooled_variance = rss / fit.pooled_df;
  if (!(fit.pooled_variance > 0.0)) {
    throw std::invalid_argument(pilot.source + ": the pilot's values of " + fit.response +
                                " fit the ANOVA model exactly (no residual variation); its power cannot be predicted.");
  }
  fit.variances.assign(cells, fit.pooled_variance);
  fit.variance_df.assign(cells, fit.pooled_df);
  fit.own_variance.assign(cells, false);
  for (std::size_t c = 0; c < cells; ++c) {
    if (fit.counts[c] < kOwnVarianceFlights) continue;
    const double s2 = within[c] / (fit.counts[c] - 1);
    if (!(s2 > 0.0)) {
      // A cell whose flights agree exactly keeps the pooled value: a zero variance would make
      // every draw of it zero, a certainty no pilot gives.
      continue;
    }
    fit.variances[c] = s2;
    fit.variance_df[c] = fit.counts[c] - 1;
    fit.own_variance[c] = true;
  }
  return fit;
}

TruthDraw DrawPilotTruth(const PilotFit& fit, std::uint64_t seed, std::uint32_t response, std::uint32_t draw) {
  sim::RandomStream rng({.seed = seed, .design_point = response, .replicate = draw, .stream = kTruthStream, .substream = 0});
  const std::size_t cells = fit.counts.size();
  TruthDraw t;
  t.variances.assign(cells, 0.0);
  const double pooled = fit.pooled_variance * fit.pooled_df / ChiSquared(rng, fit.pooled_df);
  for (std::size_t c = 0; c < cells; ++c) {
    t.variances[c] = fit.own_variance[c] ? fit.variances[c] * fit.variance_df[c] / ChiSquared(rng, fit.variance_df[c]) : pooled;
  }
  // Cov(β̂) under the drawn variances: G (Σ_c n_c σ²_c C_cᵀC_c) G.
  const Eigen::Index p = fit.coded.cols();
  Eigen::MatrixXd meat = Eigen::MatrixXd::Zero(p, p);
  for (std::size_t c = 0; c < cells; ++c) {
    if (fit.counts[c] == 0) continue;
    const auto row = fit.coded.row(static_cast<Eigen::Index>(c));
    meat += fit.counts[c] * t.variances[c] * row.transpose() * row;
  }
  const Eigen::MatrixXd cov = fit.gram_inverse * meat * fit.gram_inverse;
  const Eigen::LLT<Eigen::MatrixXd> llt(0.5 * (cov + cov.transpose()));
  if (llt.info() != Eigen::Success) throw std::logic_error("DrawPilotTruth: the covariance of the coefficients is not positive definite");
  Eigen::VectorXd z(p);
  for (Eigen::Index j = 0; j < p; ++j) z(j) = rng.Normal();
  const Eigen::VectorXd beta = fit.beta + llt.matrixL() * z;
  const Eigen::VectorXd mu = fit.coded * beta;
  t.means.assign(mu.data(), mu.data() + mu.size());
  return t;
}

}  // namespace vodoe::doe
