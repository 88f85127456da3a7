// Noise-free identification: MOESP and PO-MOESP recover eigenvalues and Markov parameters of
// random stable MIMO systems to 1e-8 relative (issue 5, "Checked by").
#include <gtest/gtest.h>

#include "estimation/subspace/model_invariants.h"
#include "estimation/subspace/subspace_identification.h"
#include "subspace_test_systems.h"

namespace vodoe::estimation {
namespace {

using testing::RandomStableSystem;
using testing::RelativeEigenvalueError;
using testing::RelativeMarkovError;
using testing::WhiteNoise;

constexpr double kExactTolerance = 1e-8;  // the bound, relative
constexpr int kMarkovCount = 25;

struct Case {
  int n, m, l;
  Eigen::Index block_rows;
  Eigen::Index samples;
  std::uint64_t seed;
};

class NoiseFree : public ::testing::TestWithParam<std::tuple<Case, SubspaceMethod>> {};

TEST_P(NoiseFree, RecoversEigenvaluesAndMarkovParametersToOneEMinus8) {
  const auto [c, method] = GetParam();
  const StateSpaceModel truth = RandomStableSystem(c.n, c.m, c.l, c.seed);
  const Eigen::MatrixXd u = WhiteNoise(c.samples, c.m, c.seed + 1);
  Eigen::VectorXd x0 = WhiteNoise(c.n, 1, c.seed + 2).col(0);
  const Eigen::MatrixXd y = SimulateStateSpace(truth, u, x0);
  SubspaceOptions opt;
  opt.method = method;
  opt.block_rows = c.block_rows;
  opt.order = c.n;
  const SubspaceResult r = IdentifySubspace(u, y, opt);
  EXPECT_EQ(r.rq_route, RqRoute::kQr) << "noise-free data are rank-deficient: the QR fallback must be taken";
  EXPECT_LT(RelativeEigenvalueError(r.model.A, truth.A), kExactTolerance);
  EXPECT_LT(RelativeMarkovError(r.model, truth, kMarkovCount), kExactTolerance);
  EXPECT_TRUE(r.deterministic);
  // With the estimated x(0) the model reproduces the data (the initial-state part of eq. 3.22).
  const Eigen::MatrixXd y_model = SimulateStateSpace(r.model, u, r.x0);
  EXPECT_LT((y_model - y).norm() / y.norm(), kExactTolerance);
}

TEST_P(NoiseFree, AutomaticOrderFindsTheTrueOrder) {
  const auto [c, method] = GetParam();
  const StateSpaceModel truth = RandomStableSystem(c.n, c.m, c.l, c.seed);
  const Eigen::MatrixXd u = WhiteNoise(c.samples, c.m, c.seed + 1);
  const Eigen::MatrixXd y = SimulateStateSpace(truth, u, Eigen::VectorXd::Zero(c.n));
  SubspaceOptions opt;
  opt.method = method;
  opt.block_rows = c.block_rows;
  const SubspaceResult r = IdentifySubspace(u, y, opt);
  EXPECT_TRUE(r.order_automatic);
  EXPECT_EQ(r.order, c.n);
  EXPECT_LT(r.singular_values[c.n] / r.singular_values[c.n - 1], 1e-8);
}

INSTANTIATE_TEST_SUITE_P(RandomSystems, NoiseFree,
                         ::testing::Combine(::testing::Values(Case{3, 3, 3, 10, 800, 11}, Case{4, 2, 2, 8, 600, 23},
                                                              Case{5, 1, 2, 8, 600, 37}, Case{2, 2, 1, 6, 400, 41}),
                                            ::testing::Values(SubspaceMethod::kMoesp, SubspaceMethod::kPoMoesp)));

TEST(NoiseFreeOptions, TotalLeastSquaresAndR32WeightingAreExactToo) {
  const StateSpaceModel truth = RandomStableSystem(4, 2, 3, 99);
  const Eigen::MatrixXd u = WhiteNoise(700, 2, 100);
  const Eigen::MatrixXd y = SimulateStateSpace(truth, u, Eigen::VectorXd::Zero(4));
  for (const ShiftSolver solver : {ShiftSolver::kLeastSquares, ShiftSolver::kTotalLeastSquares}) {
    for (const PoMoespWeighting w : {PoMoespWeighting::kInstrumentProduct, PoMoespWeighting::kR32}) {
      SubspaceOptions opt;
      opt.order = 4;
      opt.block_rows = 8;
      opt.shift_solver = solver;
      opt.weighting = w;
      const SubspaceResult r = IdentifySubspace(u, y, opt);
      EXPECT_LT(RelativeEigenvalueError(r.model.A, truth.A), kExactTolerance);
      EXPECT_LT(RelativeMarkovError(r.model, truth, kMarkovCount), kExactTolerance);
    }
  }
}

TEST(NoiseFreeOptions, NoFeedthroughGivesZeroDAndStillExactOnAStrictlyProperSystem) {
  const StateSpaceModel truth = RandomStableSystem(3, 3, 3, 5, 0.9, /*feedthrough=*/false);
  const Eigen::MatrixXd u = WhiteNoise(800, 3, 6);
  const Eigen::MatrixXd y = SimulateStateSpace(truth, u, Eigen::VectorXd::Zero(3));
  SubspaceOptions opt;
  opt.order = 3;
  opt.feedthrough = false;
  const SubspaceResult r = IdentifySubspace(u, y, opt);
  EXPECT_EQ(r.model.D.norm(), 0.0);
  EXPECT_LT(RelativeMarkovError(r.model, truth, kMarkovCount), kExactTolerance);
}

}  // namespace
}  // namespace vodoe::estimation
