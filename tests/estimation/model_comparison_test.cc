// Tests of the state-basis-free comparison of innovation models: a model in another state basis
// compares equal to itself, known perturbations give the relative errors they must (B doubled:
// the input channel's relative H2 and frequency-response errors are exactly 1; Σe four times:
// the noise channel's is 1), an unstable model or a zero noise channel gives NaN, and the
// symmetric square root squares back.
#include "estimation/subspace/model_comparison.h"

#include <cmath>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "subspace_test_systems.h"

namespace vodoe::estimation {
namespace {

constexpr double kTol = 1e-10;
// ‖G1 − G2‖₂ is the square root of trace(C W Cᵀ) of the parallel connection, a sum that cancels
// to 0 for equal models: its relative precision is about √ε · (condition of the basis change).
constexpr double kH2Tol = 1e-7;

InnovationForm RandomInnovationModel(std::uint64_t seed) {
  InnovationForm f;
  f.model = testing::RandomStableSystem(3, 3, 3, seed, 0.9, /*feedthrough=*/false);
  f.model.D = Eigen::MatrixXd::Zero(3, 3);
  f.K = 0.1 * f.model.B.transpose() * f.model.C.transpose() * 0.1;
  Eigen::MatrixXd l = Eigen::MatrixXd::Random(3, 3);
  f.innovation_cov = 1e-6 * (l * l.transpose() + Eigen::MatrixXd::Identity(3, 3));
  return f;
}

TEST(CompareInnovationModels, AnotherStateBasisComparesEqual) {
  const InnovationForm truth = RandomInnovationModel(3);
  Eigen::MatrixXd t(3, 3);
  t << 2.0, 0.3, -0.1, 0.5, 1.5, 0.2, -0.4, 0.1, 1.0;
  InnovationForm other = truth;
  other.model.A = t * truth.model.A * t.inverse();
  other.model.B = t * truth.model.B;
  other.model.C = truth.model.C * t.inverse();
  other.K = t * truth.K;
  const ModelComparison c = CompareInnovationModels(other, truth);
  ASSERT_EQ(c.eig_abs.size(), 3);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(c.eig_abs[i], c.eig_abs_true[i], kTol);
  for (int i = 0; i + 1 < 3; ++i) EXPECT_GE(c.eig_abs[i], c.eig_abs[i + 1]);
  EXPECT_LT(c.rel_h2_error, kH2Tol);
  EXPECT_LT(c.rel_h2_noise_error, kH2Tol);
  EXPECT_LT(c.rel_freq_error, 1e-9);
}

TEST(CompareInnovationModels, KnownPerturbationsGiveTheirRelativeErrors) {
  const InnovationForm truth = RandomInnovationModel(5);
  InnovationForm doubled = truth;
  doubled.model.B *= 2.0;  // G = 2 G_true: ‖G − G_true‖ = ‖G_true‖ at every ω
  ModelComparison c = CompareInnovationModels(doubled, truth);
  EXPECT_NEAR(c.rel_h2_error, 1.0, kTol);
  EXPECT_NEAR(c.rel_freq_error, 1.0, kTol);
  EXPECT_NEAR(c.rel_h2_noise_error, 0.0, kH2Tol);  // the noise channel does not see B
  InnovationForm louder = truth;
  louder.innovation_cov *= 4.0;  // Σe^½ doubles: H = 2 H_true
  c = CompareInnovationModels(louder, truth);
  EXPECT_NEAR(c.rel_h2_noise_error, 1.0, kTol);
  EXPECT_NEAR(c.rel_h2_error, 0.0, kH2Tol);
  InnovationForm gain = truth;
  gain.K *= 1.5;  // only the noise channel moves
  c = CompareInnovationModels(gain, truth);
  EXPECT_GT(c.rel_h2_noise_error, 1e-3);
  EXPECT_NEAR(c.rel_freq_error, 0.0, kTol);
}

TEST(CompareInnovationModels, UnstableOrNoiselessModelsGiveNaN) {
  const InnovationForm truth = RandomInnovationModel(7);
  InnovationForm unstable = truth;
  unstable.model.A *= 1.0 / SpectralRadius(truth.model.A) * 1.05;
  const ModelComparison c = CompareInnovationModels(unstable, truth);
  EXPECT_TRUE(std::isnan(c.rel_h2_error));
  EXPECT_TRUE(std::isnan(c.rel_h2_noise_error));
  EXPECT_TRUE(std::isfinite(c.rel_freq_error));  // defined off the unit-circle poles
  InnovationForm silent = truth;
  silent.innovation_cov.setZero();
  const ModelComparison d = CompareInnovationModels(truth, silent);
  EXPECT_TRUE(std::isnan(d.rel_h2_noise_error));
  EXPECT_NEAR(d.rel_h2_error, 0.0, kH2Tol);
}

TEST(CompareInnovationModels, MismatchedShapesAreNamed) {
  InnovationForm truth = RandomInnovationModel(9);
  InnovationForm bad = truth;
  bad.K = Eigen::MatrixXd::Zero(2, 3);
  try {
    CompareInnovationModels(bad, truth);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("identified model has a K of 2 x 3"), std::string::npos) << e.what();
  }
}

TEST(SymmetricSquareRoot, SquaresBackAndClipsRoundingNegatives) {
  Eigen::MatrixXd l = Eigen::MatrixXd::Random(3, 3);
  const Eigen::MatrixXd s = l * l.transpose();
  const Eigen::MatrixXd r = SymmetricSquareRoot(s);
  EXPECT_LT((r * r - s).norm(), 1e-12);
  EXPECT_LT((r - r.transpose()).norm(), 1e-14);
  Eigen::MatrixXd almost = Eigen::MatrixXd::Zero(2, 2);
  almost(0, 0) = -1e-20;
  EXPECT_TRUE(SymmetricSquareRoot(almost).allFinite());
}

}  // namespace
}  // namespace vodoe::estimation
