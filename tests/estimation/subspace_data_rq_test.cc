// The block-Hankel matrices (eq. 3.4) and the RQ factorisation of the stacked data (eq. 3.8,
// 3.28): structure, the shift-recursion Gram matrix against the explicit product, agreement of
// the Cholesky and QR routes, and the QR fallback on rank-deficient data.
#include <gtest/gtest.h>

#include "estimation/subspace/block_hankel.h"
#include "estimation/subspace/data_rq.h"
#include "subspace_test_systems.h"

namespace vodoe::estimation {
namespace {

using testing::WhiteNoise;

constexpr double kRoundingTolerance = 1e-12;

const std::vector<RowBlock> kPoLayout(Eigen::Index s) {
  return {{RowBlock::kInput, s, s}, {RowBlock::kInput, 0, s}, {RowBlock::kOutput, 0, s}, {RowBlock::kOutput, s, s}};
}

TEST(BlockHankel, EntriesFollowEquation3Point4) {
  Eigen::MatrixXd w(6, 2);
  for (int t = 0; t < 6; ++t) w.row(t) << t, 10 * t;
  const Eigen::MatrixXd ht = TransposedBlockHankel(w, 1, 3, 3);  // W_{1,3,3}^T
  for (int col = 0; col < 3; ++col)
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(ht(col, 2 * k), 1 + k + col);
      EXPECT_EQ(ht(col, 2 * k + 1), 10 * (1 + k + col));
    }
  EXPECT_THROW(TransposedBlockHankel(w, 1, 3, 4), std::invalid_argument);
}

TEST(BlockHankel, ShiftRecursionGramEqualsTheExplicitProduct) {
  const Eigen::MatrixXd w = WhiteNoise(500, 4, 1);
  const Eigen::MatrixXd h = TransposedBlockHankel(w, 0, 9, 492);
  const Eigen::MatrixXd explicit_gram = h.transpose() * h;
  EXPECT_LT((BlockHankelGram(w, 9, 492) - explicit_gram).norm(), kRoundingTolerance * explicit_gram.norm());
}

TEST(DataRq, CholeskyAndQrRoutesGiveTheSameFactorOnNoisyData) {
  const Eigen::MatrixXd u = WhiteNoise(800, 2, 2);
  const Eigen::MatrixXd y = u * Eigen::MatrixXd::Random(2, 3) + 0.3 * WhiteNoise(800, 3, 3);
  const Eigen::Index s = 6;
  const DataRq chol = StackedDataRq(u, y, kPoLayout(s), 2 * s, 800 - 2 * s + 1, {.route = RqRoute::kCholesky});
  const DataRq qr = StackedDataRq(u, y, kPoLayout(s), 2 * s, 800 - 2 * s + 1, {.route = RqRoute::kQr});
  const DataRq automatic = StackedDataRq(u, y, kPoLayout(s), 2 * s, 800 - 2 * s + 1, {});
  EXPECT_EQ(chol.route_used, RqRoute::kCholesky);
  EXPECT_EQ(qr.route_used, RqRoute::kQr);
  EXPECT_EQ(automatic.route_used, RqRoute::kCholesky);
  // Lower triangular with a positive diagonal: the factor is unique, so the routes agree.
  EXPECT_EQ(chol.L.triangularView<Eigen::StrictlyUpper>().toDenseMatrix().norm(), 0.0);
  EXPECT_LT((chol.L - qr.L).norm(), 1e-9 * qr.L.norm());
  // And L L^T is the Gram matrix of the stacked data.
  Eigen::MatrixXd h(800 - 2 * s + 1, 2 * s * 5);
  h << TransposedBlockHankel(u, s, s, 800 - 2 * s + 1), TransposedBlockHankel(u, 0, s, 800 - 2 * s + 1),
      TransposedBlockHankel(y, 0, s, 800 - 2 * s + 1), TransposedBlockHankel(y, s, s, 800 - 2 * s + 1);
  const Eigen::MatrixXd gram = h.transpose() * h;
  EXPECT_LT((qr.L * qr.L.transpose() - gram).norm(), kRoundingTolerance * gram.norm());
}

TEST(DataRq, RankDeficientDataFallBackToQr) {
  // Noise-free outputs of an order-2 system: the output rows beyond rank are exactly dependent.
  const StateSpaceModel sys = testing::RandomStableSystem(2, 1, 2, 4);
  const Eigen::MatrixXd u = WhiteNoise(400, 1, 5);
  const Eigen::MatrixXd y = SimulateStateSpace(sys, u, Eigen::VectorXd::Zero(2));
  const DataRq rq = StackedDataRq(u, y, kPoLayout(5), 10, 391, {});
  EXPECT_EQ(rq.route_used, RqRoute::kQr);
  EXPECT_LT(rq.relative_pivot.minCoeff(), 1e-8);
  EXPECT_THROW(StackedDataRq(u, y, kPoLayout(5), 10, 391, {.route = RqRoute::kCholesky, .cholesky_tolerance = 1e-5}),
               std::runtime_error);
}

}  // namespace
}  // namespace vodoe::estimation
