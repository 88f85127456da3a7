// Kalman predictors (thesis section 3.2): the steady-state predictor's one-step errors are white
// with the innovation covariance (Ljung-Box, Boost.Math chi-squared), the time-varying predictor
// of eq. 3.57 converges to it, the Riccati solution matches its closed form, and an unstable
// predictor matrix (the thesis model at TAV = 0.2) is detected instead of diverging.
#include <cmath>
#include <cstdlib>
#include <random>

#include <Eigen/Cholesky>
#include <boost/math/distributions/chi_squared.hpp>
#include <gtest/gtest.h>

#include "estimation/subspace/kalman_predictor.h"
#include "estimation/subspace/model_invariants.h"
#include "estimation/subspace/riccati.h"
#include "estimation/subspace/subspace_identification.h"
#include "subspace_test_systems.h"

namespace vodoe::estimation {
namespace {

using testing::WhiteNoise;

constexpr double kWhitenessLevel = 1e-3;  // reject whiteness below this Ljung-Box p-value
constexpr int kLjungBoxLags = 20;
constexpr double kRiccatiTolerance = 1e-11;

bool Quick() { return std::getenv("VODOE_TEST_QUICK") != nullptr; }

// Ljung-Box p-value of the series e (T values) over lags 1..h: Q = T (T+2) sum rho_k^2 / (T-k).
double LjungBoxPValue(const Eigen::VectorXd& e, int lags) {
  const Eigen::Index T = e.size();
  const Eigen::VectorXd c = e.array() - e.mean();
  const double c0 = c.squaredNorm();
  double q = 0.0;
  for (int k = 1; k <= lags; ++k) {
    const double rho = c.head(T - k).dot(c.tail(T - k)) / c0;
    q += rho * rho / static_cast<double>(T - k);
  }
  q *= static_cast<double>(T) * (T + 2);
  return boost::math::cdf(boost::math::complement(boost::math::chi_squared(lags), q));
}

// x(t+1) = A x + B u + w, y = C x + v with independent w ~ N(0, W), v ~ N(0, V) (eq. 3.56).
struct NoisyPlant {
  StateSpaceModel model;
  Eigen::MatrixXd W, V;
};

NoisyPlant MakePlant() {
  NoisyPlant p;
  p.model = testing::RandomStableSystem(3, 2, 3, 77, 0.95, /*feedthrough=*/false);
  p.W = 0.05 * Eigen::MatrixXd::Identity(3, 3);
  p.W(0, 1) = p.W(1, 0) = 0.02;
  p.V = 0.02 * Eigen::MatrixXd::Identity(3, 3);
  return p;
}

void Simulate(const NoisyPlant& p, const Eigen::MatrixXd& u, std::uint64_t seed, Eigen::MatrixXd& y) {
  const Eigen::MatrixXd lw = p.W.llt().matrixL();
  const Eigen::MatrixXd lv = p.V.llt().matrixL();
  const Eigen::MatrixXd w = WhiteNoise(u.rows(), 3, seed) * lw.transpose();
  const Eigen::MatrixXd v = WhiteNoise(u.rows(), 3, seed + 1) * lv.transpose();
  y.resize(u.rows(), 3);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(3);
  for (Eigen::Index t = 0; t < u.rows(); ++t) {
    y.row(t) = (p.model.C * x).transpose() + v.row(t);
    x = p.model.A * x + p.model.B * u.row(t).transpose() + w.row(t).transpose();
  }
}

TEST(KalmanPredictor, SteadyStateOneStepErrorsAreWhiteWithTheInnovationCovariance) {
  const NoisyPlant p = MakePlant();
  const Eigen::Index samples = Quick() ? 4000 : 20000;
  const Eigen::MatrixXd u = WhiteNoise(samples, 2, 5);
  Eigen::MatrixXd y;
  Simulate(p, u, 6, y);
  const KalmanSteadyState ss = SolveKalmanDare(p.model.A, p.model.C, p.W, p.V, Eigen::MatrixXd::Zero(3, 3));
  const PredictorSystem pred = CompletePredictor(p.model, ss.K);
  ASSERT_TRUE(pred.stable);
  const Eigen::MatrixXd err = y - PredictOneStep(pred, u, y, Eigen::VectorXd::Zero(3));
  const Eigen::Index burn = 100;  // the zero initial state is not the stationary one
  const Eigen::MatrixXd e = err.bottomRows(samples - burn);
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_GT(LjungBoxPValue(e.col(axis), kLjungBoxLags), kWhitenessLevel) << "axis " << axis;
  }
  // Cross-correlations between axes at lag 1 vanish too: test the whitened sum of axes.
  EXPECT_GT(LjungBoxPValue(e.rowwise().sum(), kLjungBoxLags), kWhitenessLevel);
  // Sample covariance vs the innovation covariance C P C^T + V: each entry within 5 standard
  // errors (sd of a sample covariance ~ sqrt((s_ii s_jj + s_ij^2) / N)).
  const Eigen::MatrixXd cov = e.transpose() * e / static_cast<double>(e.rows());
  const Eigen::MatrixXd& s = ss.innovation_cov;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const double se = std::sqrt((s(i, i) * s(j, j) + s(i, j) * s(i, j)) / static_cast<double>(e.rows()));
      EXPECT_NEAR(cov(i, j), s(i, j), 5.0 * se) << i << "," << j;
    }
}

TEST(KalmanPredictor, WhitenessTestRejectsTheOpenLoopSimulationErrors) {
  // Negative control: without the output feedback (K = 0) the errors are the coloured state noise.
  const NoisyPlant p = MakePlant();
  const Eigen::MatrixXd u = WhiteNoise(4000, 2, 5);
  Eigen::MatrixXd y;
  Simulate(p, u, 6, y);
  const PredictorSystem open_loop = CompletePredictor(p.model, Eigen::MatrixXd::Zero(3, 3));
  const Eigen::MatrixXd err = y - PredictOneStep(open_loop, u, y, Eigen::VectorXd::Zero(3));
  EXPECT_LT(LjungBoxPValue(err.col(0), kLjungBoxLags), 1e-6);
}

TEST(KalmanPredictor, IdentifiedInnovationModelPredictsWithWhiteErrorsOnFreshData) {
  const NoisyPlant p = MakePlant();
  const Eigen::Index samples = Quick() ? 4000 : 10000;
  const Eigen::MatrixXd u = WhiteNoise(samples, 2, 15);
  Eigen::MatrixXd y;
  Simulate(p, u, 16, y);
  SubspaceOptions opt;
  opt.order = 3;
  opt.feedthrough = false;
  const SubspaceResult r = IdentifySubspace(u, y, opt);
  const PredictorSystem pred = CompletePredictor(r.model, r.K);
  const Eigen::MatrixXd u2 = WhiteNoise(4000, 2, 25);
  Eigen::MatrixXd y2;
  Simulate(p, u2, 26, y2);
  const Eigen::MatrixXd e = (y2 - PredictOneStep(pred, u2, y2, Eigen::VectorXd::Zero(3))).bottomRows(3900);
  for (int axis = 0; axis < 3; ++axis) EXPECT_GT(LjungBoxPValue(e.col(axis), kLjungBoxLags), kWhitenessLevel);
  // The identified innovation covariance is the truth's within 10 % (trace).
  const KalmanSteadyState truth = SolveKalmanDare(p.model.A, p.model.C, p.W, p.V, Eigen::MatrixXd::Zero(3, 3));
  EXPECT_NEAR(r.innovation_cov.trace() / truth.innovation_cov.trace(), 1.0, 0.1);
}

TEST(KalmanPredictor, TimeVaryingPredictorConvergesToTheSteadyStateOne) {
  const NoisyPlant p = MakePlant();
  const Eigen::MatrixXd u = WhiteNoise(600, 2, 35);
  Eigen::MatrixXd y;
  Simulate(p, u, 36, y);
  KalmanNoiseModel noise{.W = p.W, .V = p.V, .S = Eigen::MatrixXd(), .x1 = Eigen::VectorXd::Zero(3),
                         .P1 = 10.0 * Eigen::MatrixXd::Identity(3, 3)};
  const TimeVaryingPrediction tv = PredictTimeVarying(p.model, noise, u, y);
  const KalmanSteadyState ss = SolveKalmanDare(p.model.A, p.model.C, p.W, p.V, Eigen::MatrixXd::Zero(3, 3));
  EXPECT_GT((tv.K.front() - ss.K).norm(), 1e-3);  // it starts elsewhere ...
  EXPECT_LT((tv.K.back() - ss.K).norm(), 1e-10 * ss.K.norm());  // ... and converges (eq. 3.50, 3.52)
  EXPECT_LT((tv.P_final - ss.P).norm(), 1e-10 * ss.P.norm());
  // Same predictions as the steady-state predictor once the gains agree.
  const Eigen::MatrixXd steady = PredictOneStep(CompletePredictor(p.model, ss.K), u, y, Eigen::VectorXd::Zero(3));
  EXPECT_LT((tv.y_hat.bottomRows(50) - steady.bottomRows(50)).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(Riccati, ScalarSolutionMatchesTheClosedForm) {
  // P = a^2 P + q - a^2 c^2 P^2 / (c^2 P + r)  <=>  c^2 P^2 + (r (1 - a^2) - q c^2) P - q r = 0.
  for (const double a : {0.5, 0.99, 1.5}) {  // unstable a too: the Kalman predictor still exists
    const double c = 2.0, q = 0.3, r = 0.7;
    const double b = r * (1 - a * a) - q * c * c;
    const double closed = (-b + std::sqrt(b * b + 4 * c * c * q * r)) / (2 * c * c);
    const KalmanSteadyState ss = SolveKalmanDare(Eigen::MatrixXd::Constant(1, 1, a), Eigen::MatrixXd::Constant(1, 1, c),
                                                 Eigen::MatrixXd::Constant(1, 1, q), Eigen::MatrixXd::Constant(1, 1, r),
                                                 Eigen::MatrixXd::Zero(1, 1));
    EXPECT_NEAR(ss.P(0, 0), closed, kRiccatiTolerance * closed) << "a = " << a;
    EXPECT_NEAR(ss.K(0, 0), a * closed * c / (c * c * closed + r), kRiccatiTolerance) << "a = " << a;
    EXPECT_LT(std::abs(a - ss.K(0, 0) * c), 1.0);
  }
}

TEST(Riccati, MatrixSolutionSatisfiesTheEquationWithCrossCovariance) {
  const NoisyPlant p = MakePlant();
  Eigen::MatrixXd S(3, 3);
  S << 0.01, 0.0, 0.005, 0.0, 0.01, 0.0, 0.002, 0.0, 0.0;
  const KalmanSteadyState ss = SolveKalmanDare(p.model.A, p.model.C, p.W, p.V, S);
  const Eigen::MatrixXd& P = ss.P;
  const Eigen::MatrixXd g = p.model.A * P * p.model.C.transpose() + S;
  const Eigen::MatrixXd rhs = p.model.A * P * p.model.A.transpose() + p.W -
                              g * (p.model.C * P * p.model.C.transpose() + p.V).inverse() * g.transpose();
  EXPECT_LT((P - rhs).norm(), kRiccatiTolerance * P.norm());
  EXPECT_LT(SpectralRadius(p.model.A - ss.K * p.model.C), 1.0);
}

// The thesis' interpolated model (thesis_models.yaml, statespace_model: entries are
// [constant, slope per rad/s of TAV]).
StateSpaceModel ThesisModel(double tav, Eigen::MatrixXd& K) {
  const double a[3][3][2] = {{{0.997934, 0}, {-0.0118058, 0}, {0.0037696, 0}},
                             {{5.079863e-4, 0}, {0.980773, 0}, {0.021803, -0.0169617}},
                             {{-3.651178e-5, 0}, {-0.0070356, 0}, {0.9616464, -0.0196969}}};
  const double b[3][3][2] = {{{-5.827294e-4, 0}, {3.945836e-4, 0}, {-4.058273e-4, 0}},
                             {{0.0022336, 0}, {1.579183e-4, 0}, {-0.0013049, 0}},
                             {{8.404396e-4, 0}, {-0.003858, 0}, {3.5994212e-4, 0}}};
  const double c[3][3][2] = {{{0.068151, -0.1236792}, {-0.1303572, 0.1157025}, {0.006166, 0}},
                             {{-0.1140281, 0.287701}, {-0.08805, 0.330028}, {0.0343085, 0.0504399}},
                             {{-0.0410961, 0}, {-0.2104276, 0.4704582}, {0.1479916, -0.0654206}}};
  const double k[3][3][2] = {{{0.4085824, -0.6858456}, {0.421089, 0.8898056}, {-0.350039, 0.6850546}},
                             {{-0.2424603, -0.0212521}, {-0.2026322, 1.0614513}, {-0.8039088, 1.664683}},
                             {{0.5752862, -1.50499}, {-0.0229125, -0.1215274}, {0.2118715, 0}}};
  StateSpaceModel m{.A = Eigen::MatrixXd(3, 3), .B = Eigen::MatrixXd(3, 3), .C = Eigen::MatrixXd(3, 3),
                    .D = Eigen::MatrixXd::Zero(3, 3)};
  K.resize(3, 3);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      m.A(i, j) = a[i][j][0] + a[i][j][1] * tav;
      m.B(i, j) = b[i][j][0] + b[i][j][1] * tav;
      m.C(i, j) = c[i][j][0] + c[i][j][1] * tav;
      K(i, j) = k[i][j][0] + k[i][j][1] * tav;
    }
  return m;
}

TEST(KalmanPredictor, ThesisModelAtLowTavHasAnUnstablePredictorAndIsRejected) {
  Eigen::MatrixXd K;
  const StateSpaceModel low = ThesisModel(0.2, K);
  EXPECT_LT(SpectralRadius(low.A), 1.0);  // the model itself is stable
  try {
    CompletePredictor(low, K);
    FAIL() << "an unstable predictor matrix must be reported";
  } catch (const std::domain_error& e) {
    EXPECT_NE(std::string(e.what()).find("spectral radius 1.00"), std::string::npos) << e.what();
  }
  const PredictorSystem flagged = CompletePredictor(low, K, {.allow_unstable = true});
  EXPECT_FALSE(flagged.stable);
  EXPECT_NEAR(flagged.spectral_radius, 1.009, 0.001);  // thesis_models.yaml, checked numerically
  Eigen::MatrixXd K_high;
  const StateSpaceModel high = ThesisModel(0.6, K_high);
  const PredictorSystem ok = CompletePredictor(high, K_high);
  EXPECT_TRUE(ok.stable);
  EXPECT_NEAR(ok.spectral_radius, 0.974, 0.001);
}

TEST(KalmanPredictor, PartialPredictorFeedsBackOnlyTheZOutput) {
  Eigen::MatrixXd K;
  const StateSpaceModel m = ThesisModel(0.6, K);
  const PredictorSystem p = PartialPredictor(m, K, 2, {.allow_unstable = true});
  // eq. 3.65-3.67 with the z row of C: A - K(:,3) C(3,:), B_p2 = [B K(:,3)], C_p2 = C.
  EXPECT_LT((p.A - (m.A - K.col(2) * m.C.row(2))).norm(), 1e-15);
  EXPECT_EQ(p.B.cols(), 4);
  EXPECT_LT((p.B.rightCols(1) - K.col(2)).norm(), 1e-15);
  EXPECT_LT((p.C - m.C).norm(), 1e-15);
  // Changing x or y outputs does not change the partial predictions; changing z does.
  const Eigen::MatrixXd u = WhiteNoise(50, 3, 1);
  Eigen::MatrixXd y = WhiteNoise(50, 3, 2);
  const Eigen::MatrixXd base = PredictOneStep(p, u, y, Eigen::VectorXd::Zero(3));
  y.col(0).array() += 1.0;
  EXPECT_EQ((PredictOneStep(p, u, y, Eigen::VectorXd::Zero(3)) - base).norm(), 0.0);
  y.col(2).array() += 1.0;
  EXPECT_GT((PredictOneStep(p, u, y, Eigen::VectorXd::Zero(3)) - base).norm(), 0.0);
}

TEST(KalmanPredictor, AbsoluteErrorStatisticsAreTheMeanAndSdOfTheEuclideanError) {
  Eigen::MatrixXd y(3, 3), yy = Eigen::MatrixXd::Zero(3, 3);
  y << 3, 4, 0, 0, 0, 1, 2, 2, 1;  // |e| = 5, 1, 3 (eq. 3.70)
  const AbsoluteErrorStats st = AbsoluteErrorStatistics(y, yy);
  EXPECT_DOUBLE_EQ(st.mean, 3.0);
  EXPECT_DOUBLE_EQ(st.sd, 2.0);  // sqrt(((5-3)^2 + (1-3)^2 + 0) / 2)
}

}  // namespace
}  // namespace vodoe::estimation
