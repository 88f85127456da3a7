// The noise model of PO-MOESP from the RQ factor (PoMoespResidualFactor) against the same
// covariances computed the long way: the state sequence evaluated on the data, the residuals
// w = x(t+1) - A x(t) - B u(t), v = y(t) - C x(t) - D u(t) sample by sample, their covariances,
// and the Riccati equation. The two must agree to rounding, on noisy data (the Cholesky route
// and the triangular solve) and on noise-free data (the QR route and the pseudo-inverse).
#include <gtest/gtest.h>

#include "estimation/subspace/innovation_model.h"
#include "estimation/subspace/po_moesp.h"
#include "estimation/subspace/subspace_identification.h"
#include "estimation/subspace/system_matrices.h"
#include "subspace_test_systems.h"

namespace vodoe::estimation {
namespace {

using testing::RandomStableSystem;
using testing::WhiteNoise;

constexpr Eigen::Index kBlockRows = 6;
constexpr double kAgreement = 1e-9;  // relative, Frobenius

struct Identified {
  ColumnSpaceEstimate cs;
  StateSpaceModel model;
  Eigen::MatrixXd state_map;
};

Identified IdentifyAt(const Eigen::MatrixXd& u, const Eigen::MatrixXd& y, Eigen::Index n) {
  Identified id;
  id.cs = PoMoespColumnSpace(u, y, kBlockRows, PoMoespWeighting::kR32, {});
  const AcEstimate ac = EstimateAc(id.cs.Observability(n), y.cols(), ShiftSolver::kLeastSquares);
  const BdEstimate bd = EstimateBdx0(ac.A, ac.C, u, y, {.feedthrough = true, .initial_state = true});
  id.model = {.A = ac.A, .B = bd.B, .C = ac.C, .D = bd.D};
  id.state_map = PoMoespStateMap(id.cs, u.cols(), ExtendedObservability(ac.A, ac.C, kBlockRows));
  return id;
}

// x(s), ..., x(s + count - 1) of the state map, sample by sample from the data: x(s + c) = T z(c).
Eigen::MatrixXd StatesFromData(const Eigen::MatrixXd& u, const Eigen::MatrixXd& y, const Identified& id,
                               Eigen::Index count) {
  const Eigen::Index s = kBlockRows, m = u.cols(), l = y.cols();
  Eigen::MatrixXd states = Eigen::MatrixXd::Zero(id.model.Order(), count);
  for (Eigen::Index c = 0; c < count; ++c) {
    for (Eigen::Index k = 0; k < s; ++k) {
      states.col(c) += id.state_map.middleCols(k * m, m) * u.row(c + k).transpose();
      states.col(c) += id.state_map.middleCols(s * m + k * l, l) * y.row(c + k).transpose();
    }
  }
  return states;
}

// Q, S, R of the residuals over t = s .. s+j-1 (j + 1 states), sample by sample.
Eigen::MatrixXd ExplicitResidualCovariance(const Eigen::MatrixXd& u, const Eigen::MatrixXd& y, const Identified& id) {
  const Eigen::Index s = kBlockRows, l = y.cols(), n = id.model.Order(), j = id.cs.columns;
  const Eigen::MatrixXd x = StatesFromData(u, y, id, j + 1);
  Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(n + l, n + l);
  for (Eigen::Index c = 0; c < j; ++c) {
    const Eigen::VectorXd ut = u.row(s + c).transpose();
    Eigen::VectorXd r(n + l);
    r.head(n) = x.col(c + 1) - id.model.A * x.col(c) - id.model.B * ut;
    r.tail(l) = y.row(s + c).transpose() - id.model.C * x.col(c) - id.model.D * ut;
    cov += r * r.transpose();
  }
  return cov / static_cast<double>(j);
}

void ExpectFactorMatchesExplicit(const Eigen::MatrixXd& u, const Eigen::MatrixXd& y, Eigen::Index n) {
  const Identified id = IdentifyAt(u, y, n);
  const Eigen::MatrixXd g = PoMoespResidualFactor(id.model, id.cs, id.state_map);
  const Eigen::MatrixXd from_factor = g * g.transpose() / static_cast<double>(id.cs.columns);
  const Eigen::MatrixXd explicit_cov = ExplicitResidualCovariance(u, y, id);
  // Absolute floor: on noise-free data the covariances are rounding noise themselves.
  const double scale = std::max(explicit_cov.norm(), 1e-12 * y.squaredNorm() / static_cast<double>(y.rows()));
  EXPECT_LT((from_factor - explicit_cov).norm() / scale, kAgreement);
  const double energy = y.middleRows(kBlockRows, id.cs.columns).squaredNorm();
  EXPECT_NEAR(PoMoespOutputEnergy(id.cs, u.cols(), y.cols()) / energy, 1.0, 1e-10);
}

TEST(PoMoespResidualFactor, EqualsTheResidualsOfTheStateSequenceOnNoisyData) {
  const StateSpaceModel sys = RandomStableSystem(4, 2, 3, 41);
  const Eigen::MatrixXd u = WhiteNoise(3000, 2, 42);
  const Eigen::MatrixXd e = WhiteNoise(3000, 3, 43, 0.2);
  const Eigen::MatrixXd y = SimulateStateSpace(sys, u, Eigen::VectorXd::Zero(4)) + e;
  ExpectFactorMatchesExplicit(u, y, 4);
  ExpectFactorMatchesExplicit(u, y, 2);  // an under-fitted order: large residuals, same identity
}

TEST(PoMoespResidualFactor, EqualsTheResidualsOfTheStateSequenceOnNoiseFreeData) {
  // Noise-free outputs make Y_p dependent on U_p: the QR route and the pseudo-inverse of R22.
  const StateSpaceModel sys = RandomStableSystem(3, 2, 2, 51);
  const Eigen::MatrixXd u = WhiteNoise(1500, 2, 52);
  const Eigen::MatrixXd y = SimulateStateSpace(sys, u, Eigen::VectorXd::Zero(3));
  const Identified id = IdentifyAt(u, y, 3);
  EXPECT_EQ(id.cs.rq.route_used, RqRoute::kQr);
  ExpectFactorMatchesExplicit(u, y, 3);
}

TEST(PoMoespResidualFactor, GivesTheInnovationModelOfTheExplicitCovariances) {
  const StateSpaceModel sys = RandomStableSystem(3, 2, 2, 61);
  const Eigen::MatrixXd u = WhiteNoise(4000, 2, 62);
  const Eigen::MatrixXd y = SimulateStateSpace(sys, u, Eigen::VectorXd::Zero(3)) + WhiteNoise(4000, 2, 63, 0.3);
  const Identified id = IdentifyAt(u, y, 3);
  const Eigen::Index j = id.cs.columns;
  const InnovationModel fast = InnovationModelFromResidualFactor(
      id.model, PoMoespResidualFactor(id.model, id.cs, id.state_map), j,
      PoMoespOutputEnergy(id.cs, 2, 2) / static_cast<double>(j * 2));
  // The state-based route over the same j residuals needs x(s) .. x(s+j): j + 1 states.
  const InnovationModel slow = EstimateInnovationModel(id.model, StatesFromData(u, y, id, j + 1),
                                                       u.middleRows(kBlockRows, j + 1), y.middleRows(kBlockRows, j + 1));
  EXPECT_FALSE(fast.deterministic);
  EXPECT_LT((fast.K - slow.K).norm() / slow.K.norm(), 1e-8);
  EXPECT_LT((fast.innovation_cov - slow.innovation_cov).norm() / slow.innovation_cov.norm(), 1e-8);
}

TEST(PoMoespResidualFactor, RejectsAModelOfOtherSizes) {
  const StateSpaceModel sys = RandomStableSystem(2, 1, 1, 71);
  const Eigen::MatrixXd u = WhiteNoise(800, 1, 72);
  const Eigen::MatrixXd y = SimulateStateSpace(sys, u, Eigen::VectorXd::Zero(2)) + WhiteNoise(800, 1, 73, 0.1);
  const Identified id = IdentifyAt(u, y, 2);
  StateSpaceModel wrong = id.model;
  wrong.B = Eigen::MatrixXd::Zero(2, 2);  // two inputs against data with one
  EXPECT_THROW(PoMoespResidualFactor(wrong, id.cs, id.state_map), std::invalid_argument);
}

}  // namespace
}  // namespace vodoe::estimation
