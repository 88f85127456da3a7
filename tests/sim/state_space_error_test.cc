// The innovation-form error dynamics (eq. 4.71–4.74): generated series have the lag
// cross-covariances implied by (A, B, C, K, Σe) in closed form, the thesis matrices are stable
// over the TAV range, and an unstable evaluation is refused with the TAV named.
#include <cmath>
#include <cstdlib>

#include <gtest/gtest.h>

#include "sim/vo_error/state_space_error.h"
#include "sim/vo_error/thesis_models.h"
#include "sim/vo_error/vo_error_model.h"

namespace vodoe::sim {
namespace {

constexpr int kMaxLag = 3;
// |R̂_ij(k) − R_ij(k)| ≤ kTolerance·√(R_ii(0) R_jj(0)): the slowest closed-loop mode has a
// ~400-sample time constant, so 2·10⁶ samples give a relative standard error of about 0.02.
constexpr double kTolerance = 0.1;

TEST(StateSpaceError, SampleCrossCovariancesMatchThoseImpliedByTheMatrices) {
  const Eigen::Index n = std::getenv("VODOE_TEST_QUICK") ? 1000000 : 2000000;
  for (double tav : {0.2, 0.6}) {
    SCOPED_TRACE("tav = " + std::to_string(tav));
    VoErrorParameters p;
    p.use_noise = false;
    p.use_state_space = true;
    p.state_space = ThesisStateSpaceModel().At(tav);
    // Stationary case of the closed loop: the true position is 0, so u = y.
    const Eigen::MatrixX3d truth = Eigen::MatrixX3d::Zero(n, 3);
    const VoErrorSeries s = GenerateVoError(p, truth, Eigen::VectorXd::Zero(n), {.seed = 11});
    const Eigen::Index burn = 20000;  // let the zero initial state forget itself
    const Eigen::MatrixX3d y = s.state_space.bottomRows(n - burn);
    const Eigen::RowVector3d mean = y.colwise().mean();
    const Eigen::MatrixX3d yc = y.rowwise() - mean;
    const auto implied = ImpliedOutputCovariance(p.state_space, kMaxLag);
    const Eigen::Index m = yc.rows();
    for (int k = 0; k <= kMaxLag; ++k) {
      const Eigen::Matrix3d sample = yc.bottomRows(m - k).transpose() * yc.topRows(m - k) / double(m - k);
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
          const double scale = std::sqrt(implied[0](i, i) * implied[0](j, j));
          EXPECT_NEAR(sample(i, j), implied[k](i, j), kTolerance * scale) << "lag " << k << " entry " << i << j;
        }
      }
    }
  }
}

TEST(StateSpaceError, ThesisMatricesAreStableOverTheTavRangeButPredictorIsNotAtLowTav) {
  const StateSpaceErrorModel model = ThesisStateSpaceModel();
  for (double tav = 0.2; tav <= 0.6 + 1e-9; tav += 0.1) {
    EXPECT_LT(SpectralRadius(model.At(tav).A), 1.0);
  }
  // thesis_models.yaml: max |eig(A)| 0.9976; A − KC has modulus 1.009 at TAV 0.2, 0.974 at 0.6.
  const StateSpaceMatrices low = model.At(0.2), high = model.At(0.6);
  EXPECT_NEAR(SpectralRadius(low.A), 0.9976, 5e-4);
  EXPECT_NEAR(SpectralRadius(low.A - low.K * low.C), 1.009, 2e-3);
  EXPECT_NEAR(SpectralRadius(high.A - high.K * high.C), 0.974, 2e-3);
}

TEST(StateSpaceError, UnstableEvaluationNamesTheVariable) {
  StateSpaceErrorModel model = ThesisStateSpaceModel();
  model.a1 = Eigen::Matrix3d::Identity();  // A(v) = A₀ + v I leaves the unit circle for v > 0.01
  try {
    model.At(0.5);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("tav = 0.5"), std::string::npos) << e.what();
  }
}

TEST(StateSpaceError, ZeroInnovationAndZeroInputGiveZeroError) {
  StateSpaceMatrices m = ThesisStateSpaceModel().At(0.4);
  m.innovation_covariance.setZero();
  StateSpaceErrorGenerator gen(m, {.seed = 1});
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(gen.Output().norm(), 0.0);
    gen.Advance(Eigen::Vector3d::Zero());
  }
}

}  // namespace
}  // namespace vodoe::sim
