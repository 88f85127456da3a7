// Model characteristics (thesis section 3.3) and basis-independent invariants, against closed
// forms: Delta sigma_B of a diagonal B, the peak gain of first-order sections, the H2 norm as the
// root sum of squared Markov parameters, invariance under a change of state basis.
#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

#include <gtest/gtest.h>

#include "estimation/subspace/model_characteristics.h"
#include "estimation/subspace/model_invariants.h"
#include "subspace_test_systems.h"

namespace vodoe::estimation {
namespace {

constexpr double kClosedFormTolerance = 1e-9;
constexpr double kInvarianceTolerance = 1e-10;

// Diagonal 3x3 system of first-order sections g_i(z) = b_i c_i / (z - a_i).
StateSpaceModel DiagonalSystem(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  return {.A = a.asDiagonal(), .B = b.asDiagonal(), .C = c.asDiagonal(), .D = Eigen::MatrixXd::Zero(3, 3)};
}

TEST(ModelCharacteristics, DeltaSigmaBOfADiagonalBIsTheSpreadOfItsEntries) {
  const StateSpaceModel m = DiagonalSystem({0.5, 0.5, 0.5}, {0.2, -3.0, 1.0}, {1, 1, 1});
  const ModelCharacteristics mc = ComputeModelCharacteristics(m, Eigen::MatrixXd(), {});
  EXPECT_NEAR(mc.dsigma_B, 3.0 - 0.2, kClosedFormTolerance);
}

TEST(ModelCharacteristics, PeakGainsOfFirstOrderSectionsMatchTheClosedForm) {
  // |g_i(e^{jw})| = |b_i c_i| / |e^{jw} - a_i|, and sigma_k(G) is the k-th largest of them. The
  // largest peak is closed-form: |b c| / (1 - a) at w = 0 for a > 0, |b c| / (1 + |a|) at w = pi
  // for a < 0. The others are max over w of the k-th largest |g_i|, here on a fine grid of the
  // closed-form section gains (no use of the code under test).
  const Eigen::Vector3d a(0.9, -0.7, 0.3), b(0.5, 1.0, 2.0), c(1.0, 1.0, 1.0);
  const ModelCharacteristics mc = ComputeModelCharacteristics(DiagonalSystem(a, b, c), Eigen::MatrixXd(), {});
  EXPECT_NEAR(mc.sigma_G_max[0], std::max({0.5 / 0.1, 1.0 / 1.7, 2.0 / 0.7}), kClosedFormTolerance);
  Eigen::Vector3d fine = Eigen::Vector3d::Zero();
  for (int k = 0; k <= 200000; ++k) {
    const std::complex<double> z = std::polar(1.0, std::numbers::pi * k / 200000.0);
    Eigen::Vector3d g;
    for (int i = 0; i < 3; ++i) g[i] = std::abs(b[i] * c[i]) / std::abs(z - a[i]);
    std::sort(g.data(), g.data() + 3, std::greater<>());
    fine = fine.cwiseMax(g);
  }
  // The lower singular values peak at a crossing (a kink), where the fine grid falls short by up
  // to slope x spacing ~ 1e-5 relative; the refined value may not be below it.
  for (int i = 0; i < 3; ++i) {
    EXPECT_GE(mc.sigma_G_max[i], fine[i] * (1 - 1e-12)) << i;
    EXPECT_NEAR(mc.sigma_G_max[i], fine[i], 1e-5 * fine[i]) << i;
  }
}

TEST(ModelCharacteristics, AResonancePeakBetweenGridPointsIsRefined) {
  // A lightly damped second-order section: poles r e^{+-j w0}, peak near w0, off the grid.
  const double r = 0.995, w0 = 1.0 + 0.5 * std::numbers::pi / 63.0;  // halfway between points of a 64 grid
  StateSpaceModel m{.A = Eigen::MatrixXd(2, 2), .B = Eigen::MatrixXd(2, 1), .C = Eigen::MatrixXd(1, 2),
                    .D = Eigen::MatrixXd::Zero(1, 1)};
  m.A << r * std::cos(w0), r * std::sin(w0), -r * std::sin(w0), r * std::cos(w0);
  m.B << 1, 0;
  m.C << 1, 0;
  // The true peak, by brute force on a very fine grid (spacing 1e-6 rad) around the resonance,
  // with the closed-form gain |g| = |[1 0] (zI - A)^{-1} [1; 0]| = |z - r cos w0| / |(z - p)(z - p*)|.
  double truth = 0.0;
  for (int k = 0; k <= 100000; ++k) {
    const std::complex<double> z = std::polar(1.0, w0 - 0.05 + 1e-6 * k);
    const std::complex<double> p = std::polar(r, w0);
    truth = std::max(truth, std::abs(z - r * std::cos(w0)) / std::abs((z - p) * (z - std::conj(p))));
  }
  const ModelCharacteristics coarse = ComputeModelCharacteristics(m, Eigen::MatrixXd(), {.grid_points = 64});
  EXPECT_NEAR(coarse.sigma_G_max[0], truth, 1e-6 * truth);
  EXPECT_NEAR(coarse.omega_at_max[0], w0, 0.01);
}

TEST(ModelCharacteristics, EMaxIsTheLargestEuclideanNormOfTheOutputs) {
  Eigen::MatrixXd y(3, 3);
  y << 1, 2, 2, 0, 0, -4, 0.1, 0, 0;
  const StateSpaceModel m = DiagonalSystem({0.5, 0.5, 0.5}, {1, 1, 1}, {1, 1, 1});
  EXPECT_DOUBLE_EQ(ComputeModelCharacteristics(m, y, {}).e_max, 4.0);
}

TEST(ModelInvariants, H2NormIsTheRootSumOfSquaredMarkovParameters) {
  const StateSpaceModel m = testing::RandomStableSystem(4, 2, 3, 17, 0.8);
  double sum = 0.0;
  for (const auto& h : MarkovParameters(m, 400)) sum += h.squaredNorm();  // 0.8^400 ~ 1e-39
  EXPECT_NEAR(H2Norm(m), std::sqrt(sum), kClosedFormTolerance * std::sqrt(sum));
}

TEST(ModelInvariants, InvariantsDoNotDependOnTheStateBasis) {
  const StateSpaceModel m = testing::RandomStableSystem(4, 2, 3, 19);
  Eigen::MatrixXd t = testing::WhiteNoise(4, 4, 20) + 3.0 * Eigen::MatrixXd::Identity(4, 4);
  const StateSpaceModel similar{.A = t * m.A * t.inverse(), .B = t * m.B, .C = m.C * t.inverse(), .D = m.D};
  EXPECT_LT(EigenvalueMatchError(m.A, similar.A), kInvarianceTolerance);
  const auto h1 = MarkovParameters(m, 20);
  const auto h2 = MarkovParameters(similar, 20);
  for (int k = 0; k < 20; ++k) EXPECT_LT((h1[k] - h2[k]).norm(), kInvarianceTolerance) << k;
  EXPECT_LT(MaxFrequencyResponseError(m, similar, 256), kInvarianceTolerance);
  EXPECT_LT(H2NormOfDifference(m, similar), 1e-7);  // sqrt of a difference of ~1e-16 terms
  const ModelCharacteristics c1 = ComputeModelCharacteristics(m, Eigen::MatrixXd(), {});
  const ModelCharacteristics c2 = ComputeModelCharacteristics(similar, Eigen::MatrixXd(), {});
  EXPECT_LT((c1.sigma_G_max - c2.sigma_G_max).norm(), 1e-9);
}

TEST(ModelInvariants, H2NormOfTheDifferenceOfTwoSectionsMatchesTheClosedForm) {
  // g1 = 1/(z - a1), g2 = 1/(z - a2): ||g1 - g2||^2 = 1/(1-a1^2) + 1/(1-a2^2) - 2/(1-a1 a2).
  const double a1 = 0.6, a2 = -0.3;
  auto section = [](double a) {
    return StateSpaceModel{.A = Eigen::MatrixXd::Constant(1, 1, a), .B = Eigen::MatrixXd::Ones(1, 1),
                           .C = Eigen::MatrixXd::Ones(1, 1), .D = Eigen::MatrixXd::Zero(1, 1)};
  };
  const double closed = std::sqrt(1 / (1 - a1 * a1) + 1 / (1 - a2 * a2) - 2 / (1 - a1 * a2));
  EXPECT_NEAR(H2NormOfDifference(section(a1), section(a2)), closed, kClosedFormTolerance);
  EXPECT_THROW(H2Norm(section(1.01)), std::domain_error);
}

}  // namespace
}  // namespace vodoe::estimation
