// Checks the covariance of the Allan estimates (estimation/allan/allan_covariance.h): its
// diagonal against the Greenhall–Riley EDF of pure power-law noises (an independent
// computation of the same variance), and the whole matrix against the sample covariance of the
// estimates over Monte Carlo series of every term at once, within Monte Carlo error.
#include "estimation/allan/allan_covariance.h"

#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "estimation/allan/allan_confidence.h"
#include "estimation/allan_simulated_noise.h"

namespace vodoe::estimation {
namespace {

constexpr double kRate = 10.0;
// The brute-force quadratic forms and the lag sums agree to rounding.
constexpr double kExactRelative = 1e-9;

std::vector<std::int64_t> Octaves(std::int64_t length, AllanEstimator e) {
  std::vector<std::int64_t> m;
  for (std::int64_t v = 1; v <= MaxAveragingFactor(e, length); v *= 2) m.push_back(v);
  return m;
}

// σ̂²(m) = yᵀ A_m y with A_m = Σ_k ξ-weights ξ-weightsᵀ / (2n), written out as a matrix.
Eigen::MatrixXd EstimatorMatrix(AllanEstimator e, std::int64_t length, std::int64_t m) {
  const std::int64_t n = TermCount(e, length, m), step = e == AllanEstimator::kOverlapping ? 1 : m;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(length, length);
  for (std::int64_t k = 0; k < n; ++k) {
    Eigen::VectorXd w = Eigen::VectorXd::Zero(length);
    for (std::int64_t i = 0; i < m; ++i) {
      w[k * step + i] = -1.0 / static_cast<double>(m);
      w[k * step + m + i] = 1.0 / static_cast<double>(m);
    }
    a += w * w.transpose() / (2.0 * static_cast<double>(n));
  }
  return a;
}

// Exact covariance of the Gaussian quadratic forms: 2 tr(A_i Σ A_j Σ) + 4 μᵀ A_i Σ A_j μ, with
// the covariance Σ and mean μ of the samples the test generator draws (walk from 0 at i = 0,
// Gauss–Markov started stationary, ramp R·i/fs).
TEST(AllanCovarianceTest, EqualsTheBruteForceCovarianceOfTheQuadraticForms) {
  const std::int64_t length = 48;
  const NoiseTerms t{.n = 0.02, .k = 5e-3, .t_b = 0.8, .q_b = 2e-3, .r = 4e-3};
  Eigen::MatrixXd sigma(length, length);
  Eigen::VectorXd mu(length);
  const double phi = std::exp(-1.0 / (kRate * t.t_b)), gm_var = t.q_b * t.t_b / 2.0;
  for (std::int64_t i = 0; i < length; ++i) {
    mu[i] = t.r * static_cast<double>(i) / kRate;
    for (std::int64_t j = 0; j < length; ++j) {
      sigma(i, j) = (i == j ? t.n * t.n * kRate : 0.0) + t.k * t.k / kRate * static_cast<double>(std::min(i, j)) +
                    gm_var * std::pow(phi, static_cast<double>(std::abs(i - j)));
    }
  }
  for (AllanEstimator e : {AllanEstimator::kOverlapping, AllanEstimator::kNonOverlapping}) {
    const std::vector<std::int64_t> m = Octaves(length, e);
    const Eigen::MatrixXd c = AllanCovariance(t, kRate, length, m, e);
    for (std::size_t i = 0; i < m.size(); ++i) {
      const Eigen::MatrixXd ai = EstimatorMatrix(e, length, m[i]);
      for (std::size_t j = 0; j < m.size(); ++j) {
        const Eigen::MatrixXd aj = EstimatorMatrix(e, length, m[j]);
        const double exact = 2.0 * (ai * sigma * aj * sigma).trace() + 4.0 * mu.dot(ai * sigma * aj * mu);
        const Eigen::Index ii = static_cast<Eigen::Index>(i), jj = static_cast<Eigen::Index>(j);
        EXPECT_NEAR(c(ii, jj) / exact, 1.0, kExactRelative) << AllanEstimatorName(e) << " m = " << m[i] << ", " << m[j];
      }
    }
  }
}

// For white noise at m = 1 the variance is elementary: ξ_k = y_{k+1} − y_k, n = N − 1,
// Var σ̂² = (3n − 1) s⁴ / n² (the neighbours share one sample).
TEST(AllanCovarianceTest, WhiteNoiseAtTheShortestTauHasTheElementaryVariance) {
  const std::int64_t length = 1000;
  const double n = 0.02, s2 = n * n * kRate, terms = static_cast<double>(length - 1);
  const Eigen::MatrixXd c = AllanCovariance(NoiseTerms{.n = n}, kRate, length, {1}, AllanEstimator::kOverlapping);
  EXPECT_NEAR(c(0, 0) / ((3.0 * terms - 1.0) * s2 * s2 / (terms * terms)), 1.0, kExactRelative);
}

TEST(AllanCovarianceTest, MatchesTheSampleCovarianceOfSimulatedEstimates) {
  const int series = testing::QuickMode() ? 600 : 3000;
  const Eigen::Index length = 1024;
  testing::SimulatedTerms sim;
  sim.n = 0.01;
  sim.k = 4e-4;
  sim.t_b = 3.0;
  sim.q_b = 4e-5;
  sim.r = 2e-5;
  const NoiseTerms terms{.n = sim.n, .k = sim.k, .t_b = sim.t_b, .q_b = sim.q_b, .r = sim.r};
  for (AllanEstimator e : {AllanEstimator::kOverlapping, AllanEstimator::kNonOverlapping}) {
    const std::vector<std::int64_t> m = Octaves(length, e);
    const Eigen::Index p = static_cast<Eigen::Index>(m.size());
    Eigen::MatrixXd x(series, p);
    for (int s = 0; s < series; ++s) {
      const Eigen::VectorXd y = testing::SimulateRateSeries(sim, kRate, length, 1000 + static_cast<std::uint64_t>(s));
      const AllanResult r = ComputeAllanVarianceAt(y, kRate, e, m);
      for (Eigen::Index i = 0; i < p; ++i) x(s, i) = r.avar[static_cast<std::size_t>(i)];
    }
    const Eigen::RowVectorXd mean = x.colwise().mean();
    const Eigen::MatrixXd centred = x.rowwise() - mean;
    const Eigen::MatrixXd sample = centred.transpose() * centred / (series - 1);
    const Eigen::MatrixXd c = AllanCovariance(terms, kRate, length, m, e);
    for (Eigen::Index i = 0; i < p; ++i) {
      // The mean is the exact expectation of the discrete generator (a separate check of the model).
      const double expected = testing::ExpectedAvar(sim, kRate, e, m[static_cast<std::size_t>(i)]);
      EXPECT_NEAR(mean[i] / expected, 1.0, 4.0 * std::sqrt(c(i, i) / series) / expected) << "m = " << m[i];
      // Variance of a sample variance ≈ (κ − 1)σ⁴/B; the estimates at long τ have few degrees of
      // freedom (κ up to ~15), so allow 4 standard errors at κ = 15.
      const double tolerance = 4.0 * std::sqrt(14.0 / series);
      EXPECT_NEAR(sample(i, i) / c(i, i), 1.0, tolerance) << AllanEstimatorName(e) << " m = " << m[i];
      for (Eigen::Index j = i + 1; j < p; ++j) {
        const double rho = c(i, j) / std::sqrt(c(i, i) * c(j, j));
        const double rho_hat = sample(i, j) / std::sqrt(sample(i, i) * sample(j, j));
        // Standard error of a correlation ≈ (1 − ρ²)/√B, inflated for the heavy tails as above.
        EXPECT_NEAR(rho_hat, rho, 4.0 * std::sqrt(14.0 / series) * (1.0 - rho * rho) + 0.02)
            << AllanEstimatorName(e) << " m = " << m[i] << ", " << m[j];
      }
      if (i + 1 < p) {
        std::printf("%s m=%lld: var ratio %.3f, rho(next) analytic %.3f sample %.3f\n", AllanEstimatorName(e).c_str(),
                    static_cast<long long>(m[i]), sample(i, i) / c(i, i),
                    c(i, i + 1) / std::sqrt(c(i, i) * c(i + 1, i + 1)),
                    sample(i, i + 1) / std::sqrt(sample(i, i) * sample(i + 1, i + 1)));
      }
    }
  }
}

TEST(AllanCovarianceTest, EffectiveCountIsNForIndependentAndOneForIdenticalEstimates) {
  EXPECT_DOUBLE_EQ(EffectiveCount(Eigen::MatrixXd::Identity(5, 5) * 3.0), 5.0);
  EXPECT_NEAR(EffectiveCount(Eigen::MatrixXd::Constant(4, 4, 2.0)), 1.0, 1e-12);
}

TEST(AllanCovarianceTest, RejectsTheModifiedEstimatorAndAveragingFactorsOutOfRange) {
  EXPECT_THROW(AllanCovariance(NoiseTerms{.n = 1.0}, 1.0, 100, {1, 2}, AllanEstimator::kModified), std::invalid_argument);
  EXPECT_THROW(AllanCovariance(NoiseTerms{.n = 1.0}, 1.0, 100, {1, 51}, AllanEstimator::kOverlapping),
               std::invalid_argument);
  EXPECT_THROW(AllanCovariance(NoiseTerms{.q_b = 1.0}, 1.0, 100, {1}, AllanEstimator::kOverlapping), std::invalid_argument);
}

}  // namespace
}  // namespace vodoe::estimation
