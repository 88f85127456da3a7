// Noisy data with known truth (issue 5, "Checked by"): a Monte Carlo over replicates of an
// innovation-form system, whose output noise C (qI - A)^{-1} K e + e is coloured.
//  - PO-MOESP is consistent: the bias of the eigenvalue estimates is statistically zero at
//    large N and the spread shrinks like 1/sqrt(N).
//  - MOESP is not: its bias stays, and does not shrink with N (the known failure under
//    coloured noise that the instruments of PO-MOESP remove).
#include <cmath>
#include <complex>
#include <cstdlib>

#include <gtest/gtest.h>

#include "estimation/subspace/model_invariants.h"
#include "estimation/subspace/subspace_identification.h"
#include "subspace_test_systems.h"

namespace vodoe::estimation {
namespace {

using testing::WhiteNoise;

bool Quick() { return std::getenv("VODOE_TEST_QUICK") != nullptr; }

// Stated tolerances.
constexpr double kBiasStandardErrors = 4.0;  // PO-MOESP bias at large N: within 4 standard errors of 0
constexpr double kSpreadShrinkFactor = 0.6;  // sd(large N) / sd(small N) below this (theory 1/sqrt(8) = 0.35)
constexpr double kMoespMinimumBias = 0.2;    // MOESP's bias on the second pole stays above this
constexpr double kMoespBiasPersists = 0.8;   // bias(large N) / bias(small N) above this

struct Truth {
  StateSpaceModel model;
  Eigen::MatrixXd K;
  Eigen::Vector2cd poles;  // sorted by modulus: 0.9, 0.5
};

Truth MakeTruth() {
  Truth t;
  t.model = {.A = Eigen::MatrixXd(2, 2), .B = Eigen::MatrixXd(2, 2), .C = Eigen::MatrixXd(2, 2),
             .D = Eigen::MatrixXd::Zero(2, 2)};
  t.model.A << 0.9, 0.2, 0.0, 0.5;
  t.model.B << 1.0, 0.5, -0.3, 1.0;
  t.model.C << 1.0, 0.0, 0.4, 1.0;
  t.K = Eigen::MatrixXd(2, 2);
  t.K << 0.8, 0.2, -0.3, 0.9;
  t.poles << 0.9, 0.5;
  return t;
}

struct Summary {
  Eigen::Vector2d bias;            // |mean estimate - truth| per pole
  Eigen::Vector2d sd;              // sqrt(mean |estimate - mean|^2) per pole
  Eigen::Vector2d standard_error;  // sd / sqrt(replicates)
};

Summary MonteCarlo(const Truth& truth, SubspaceMethod method, Eigen::Index samples, int replicates) {
  std::vector<Eigen::Vector2cd> est;
  for (int r = 0; r < replicates; ++r) {
    const Eigen::MatrixXd u = WhiteNoise(samples, 2, 1000 + static_cast<std::uint64_t>(r));
    const Eigen::MatrixXd e = WhiteNoise(samples, 2, 50000 + static_cast<std::uint64_t>(r), 0.7);
    Eigen::MatrixXd y(samples, 2);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(2);
    for (Eigen::Index t = 0; t < samples; ++t) {
      y.row(t) = (truth.model.C * x).transpose() + e.row(t);
      x = truth.model.A * x + truth.model.B * u.row(t).transpose() + truth.K * e.row(t).transpose();
    }
    SubspaceOptions opt;
    opt.method = method;
    opt.order = 2;
    opt.block_rows = 8;
    opt.feedthrough = false;
    opt.noise_model = false;
    const SubspaceResult res = IdentifySubspace(u, y, opt);
    est.push_back(SortedEigenvalues(res.model.A));
  }
  Eigen::Vector2cd mean = Eigen::Vector2cd::Zero();
  for (const auto& e : est) mean += e;
  mean /= static_cast<double>(replicates);
  Summary s;
  for (int i = 0; i < 2; ++i) {
    double var = 0.0;
    for (const auto& e : est) var += std::norm(e[i] - mean[i]);
    s.sd[i] = std::sqrt(var / (replicates - 1));
    s.bias[i] = std::abs(mean[i] - truth.poles[i]);
    s.standard_error[i] = s.sd[i] / std::sqrt(static_cast<double>(replicates));
  }
  return s;
}

const Eigen::Index kSmallN = 1000;
Eigen::Index LargeN() { return Quick() ? 4000 : 8000; }
int Replicates() { return Quick() ? 12 : 30; }

TEST(SubspaceNoisy, PoMoespIsConsistentUnderColouredNoise) {
  const Truth truth = MakeTruth();
  const Summary small = MonteCarlo(truth, SubspaceMethod::kPoMoesp, kSmallN, Replicates());
  const Summary large = MonteCarlo(truth, SubspaceMethod::kPoMoesp, LargeN(), Replicates());
  for (int i = 0; i < 2; ++i) {
    EXPECT_LT(large.bias[i], kBiasStandardErrors * large.standard_error[i]) << "pole " << i;
    EXPECT_LT(large.sd[i], kSpreadShrinkFactor * small.sd[i]) << "pole " << i;
    EXPECT_LT(std::hypot(large.bias[i], large.sd[i]), std::hypot(small.bias[i], small.sd[i])) << "pole " << i;
  }
}

TEST(SubspaceNoisy, MoespIsBiasedUnderColouredNoiseAndTheBiasDoesNotShrink) {
  const Truth truth = MakeTruth();
  const Summary small = MonteCarlo(truth, SubspaceMethod::kMoesp, kSmallN, Replicates());
  const Summary large = MonteCarlo(truth, SubspaceMethod::kMoesp, LargeN(), Replicates());
  EXPECT_GT(large.bias[1], kMoespMinimumBias);
  EXPECT_GT(large.bias[1], 10.0 * large.standard_error[1]);  // significant, not chance
  EXPECT_GT(large.bias[1], kMoespBiasPersists * small.bias[1]);
  // PO-MOESP on the very same data sets does far better.
  const Summary po = MonteCarlo(truth, SubspaceMethod::kPoMoesp, LargeN(), Replicates());
  EXPECT_LT(po.bias[1], 0.1 * large.bias[1]);
}

}  // namespace
}  // namespace vodoe::estimation
