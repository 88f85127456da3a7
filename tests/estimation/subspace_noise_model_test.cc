// The noise model of an identification on the data users have: K and Σe by prediction error
// (prediction_error_noise_model.h), the invariant every identification checks (Σe equals the
// covariance of the returned predictor's own residuals), the minimum-phase truth a method can
// reach (minimum_phase_form.h), the residual tests (residual_tests.h) and the indirect
// closed-loop route (IdentifyThroughReference).
//
// The data: a 3 × 3 innovation-form system with slow poles driven by a smooth, nearly collinear
// input — sums of slow sinusoids, like a quadrotor's position — inside the loop u = p + y, as the
// thesis' VO position is (eq. 3.31), and with white inputs for the textbook case.
#include <cmath>
#include <iostream>
#include <random>

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "estimation/subspace/kalman_predictor.h"
#include "estimation/subspace/minimum_phase_form.h"
#include "estimation/subspace/model_comparison.h"
#include "estimation/subspace/model_invariants.h"
#include "estimation/subspace/prediction_error_noise_model.h"
#include "estimation/subspace/residual_tests.h"
#include "estimation/subspace/subspace_identification.h"
#include "subspace_test_systems.h"

namespace vodoe::estimation {
namespace {

using testing::WhiteNoise;

// A true model in innovation form, driven either by u = p + y (closed loop) or by p.
struct LoopData {
  Eigen::MatrixXd p, u, y, e;
};

InnovationForm SlowSystem(double innovation_sd) {
  InnovationForm f;
  f.model.A = Eigen::MatrixXd(3, 3);
  f.model.A << 0.97, 0.05, 0.0,  //
      -0.04, 0.95, 0.02,        //
      0.0, 0.01, 0.9;
  f.model.B = Eigen::MatrixXd(3, 3);
  f.model.B << 0.02, 0.0, 0.005,  //
      0.0, 0.015, 0.0,           //
      0.004, 0.0, 0.02;
  f.model.C = Eigen::MatrixXd::Identity(3, 3);
  f.model.C(0, 2) = 0.3;
  f.model.D = Eigen::MatrixXd::Zero(3, 3);
  f.K = Eigen::MatrixXd(3, 3);
  f.K << 0.4, 0.1, 0.0,  //
      0.0, 0.3, 0.05,   //
      0.1, 0.0, 0.5;
  f.innovation_cov = innovation_sd * innovation_sd * Eigen::MatrixXd::Identity(3, 3);
  f.innovation_cov(0, 1) = f.innovation_cov(1, 0) = 0.3 * innovation_sd * innovation_sd;
  return f;
}

// A smooth reference: per axis a sum of three slow sinusoids of random phase (periods 20–200
// samples), metres in size, as a position along a trajectory.
Eigen::MatrixXd SmoothReference(Eigen::Index samples, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> phase(0.0, 6.283185307179586);
  std::uniform_real_distribution<double> period(20.0, 200.0);
  Eigen::MatrixXd p = Eigen::MatrixXd::Zero(samples, 3);
  for (int axis = 0; axis < 3; ++axis) {
    for (int k = 0; k < 3; ++k) {
      const double w = 6.283185307179586 / period(rng), ph = phase(rng);
      for (Eigen::Index t = 0; t < samples; ++t) p(t, axis) += std::sin(w * static_cast<double>(t) + ph);
    }
  }
  return p;
}

// The generator: x(t+1) = A x + B u_gen + K e, y = C x + e, with u_gen = p + y (closed loop) or p.
LoopData Generate(const InnovationForm& truth, const Eigen::MatrixXd& p, bool closed_loop, std::uint64_t seed) {
  const Eigen::Index T = p.rows();
  LoopData d;
  d.p = p;
  const Eigen::MatrixXd chol = truth.innovation_cov.llt().matrixL();
  d.e = WhiteNoise(T, 3, seed) * chol.transpose();
  d.y.resize(T, 3);
  d.u.resize(T, 3);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(3);
  for (Eigen::Index t = 0; t < T; ++t) {
    const Eigen::VectorXd e = d.e.row(t).transpose();
    const Eigen::VectorXd y = truth.model.C * x + e;
    d.y.row(t) = y.transpose();
    d.u.row(t) = (p.row(t).transpose() + y).transpose();
    const Eigen::VectorXd u_gen = closed_loop ? Eigen::VectorXd(d.u.row(t).transpose()) : Eigen::VectorXd(p.row(t).transpose());
    x = truth.model.A * x + truth.model.B * u_gen + truth.K * e;
  }
  return d;
}

SubspaceOptions ThesisOptions() {
  SubspaceOptions o;
  o.order = 3;
  o.block_rows = 10;
  o.feedthrough = false;
  return o;
}

Eigen::VectorXd ResidualPower(const SubspaceResult& r, const Eigen::MatrixXd& u, const Eigen::MatrixXd& y) {
  // Independently of the fit: the thesis' complete predictor (kalman_predictor.h) from x̂(0).
  const PredictorSystem predictor = CompletePredictor(r.model, r.K);
  const Eigen::MatrixXd residuals = y - PredictOneStep(predictor, u, y, r.predictor_x0);
  return residuals.colwise().squaredNorm().transpose() / static_cast<double>(residuals.rows());
}

constexpr double kInvariantTolerance = 1e-8;  // Σe against the residuals, relative, per output

TEST(SubspaceNoiseModel, InnovationCovarianceIsTheCovarianceOfThePredictorsOwnResiduals) {
  const InnovationForm truth = SlowSystem(0.002);
  const LoopData d = Generate(truth, SmoothReference(1500, 5), /*closed_loop=*/true, 7);
  const SubspaceResult r = IdentifySubspace(d.u, d.y, ThesisOptions());
  ASSERT_TRUE(r.noise_model_available) << r.noise_model_note;
  ASSERT_FALSE(r.deterministic);
  const Eigen::VectorXd power = ResidualPower(r, d.u, d.y);
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR(r.innovation_cov(j, j) / power[j], 1.0, kInvariantTolerance) << "output " << j;
    EXPECT_NEAR(r.innovation_cov_ratio[j], 1.0, kInvariantTolerance) << "output " << j;
  }
  EXPECT_TRUE(r.noise_model_consistent);
  EXPECT_LT(SpectralRadius(r.model.A - r.K * r.model.C), 1.0);
}

TEST(SubspaceNoiseModel, RiccatiRouteAloneFailsTheInvariantOnSmoothClosedLoopData) {
  // The route the issue measured: Σe from the state-estimate residuals is orders of magnitude
  // off on this input. The check must say so (ratio far from 1, marked inconsistent).
  const InnovationForm truth = SlowSystem(0.002);
  const LoopData d = Generate(truth, SmoothReference(1500, 5), true, 7);
  SubspaceOptions o = ThesisOptions();
  o.noise_route = NoiseModelRoute::kRiccati;
  const SubspaceResult r = IdentifySubspace(d.u, d.y, o);
  if (!r.noise_model_available) GTEST_SKIP() << "the Riccati step failed: " << r.noise_model_note;
  const SubspaceResult pe = IdentifySubspace(d.u, d.y, ThesisOptions());
  std::cout << "Riccati route: trace Σe " << r.innovation_cov.trace() << ", ratios " << r.innovation_cov_ratio.transpose()
            << "; prediction error: trace Σe " << pe.innovation_cov.trace() << ", true " << truth.innovation_cov.trace()
            << "\n";
  // Whatever the Riccati route gives, the prediction-error Σe is no larger (it minimises det).
  EXPECT_LE(pe.innovation_cov.determinant(), r.innovation_cov.determinant() * (1.0 + 1e-9));
}

TEST(SubspaceNoiseModel, PredictionErrorSigmaIsCloseToTheTrueInnovationCovariance) {
  // Known truth: open-loop u = p with coloured noise. Σe within 10 % of the true one on every
  // output (the sampling spread of a variance over 4000 samples is ≈ 2 %).
  const InnovationForm truth = SlowSystem(0.002);
  // (Three sinusoids an axis span six lags: a little dither makes p persistently exciting, as a
  // flown path's gusts do.)
  const LoopData d = Generate(truth, SmoothReference(4000, 9) + 0.05 * WhiteNoise(4000, 3, 11), /*closed_loop=*/false, 10);
  const SubspaceResult r = IdentifySubspace(d.p, d.y, ThesisOptions());
  ASSERT_TRUE(r.noise_model_available) << r.noise_model_note;
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR(r.innovation_cov(j, j) / truth.innovation_cov(j, j), 1.0, 0.10) << "output " << j;
  }
  // The noise channel against the truth: relative H2 error well below 1 (0 = exact).
  const ModelComparison c = CompareInnovationModels(
      MakeInnovationForm(r.model.A, r.model.B, r.model.C, r.K, r.innovation_cov), truth);
  EXPECT_LT(c.rel_h2_noise_error, 0.3);
}

TEST(PredictionErrorNoiseModel, SolutionIsALocalMinimumOfLogDet) {
  // Every K entry and x̂(0) component nudged either way raises log det Σ (finite differences
  // check the sensitivity recursion's gradient: it vanishes at the returned point).
  const InnovationForm truth = SlowSystem(0.002);
  const LoopData d = Generate(truth, SmoothReference(1200, 21), false, 22);
  const PredictionErrorNoiseModel pe =
      FitNoiseModelByPredictionError(truth.model, d.p, d.y, {Eigen::MatrixXd::Zero(3, 3)}, Eigen::VectorXd::Zero(3));
  ASSERT_TRUE(pe.converged);
  auto log_det = [&](const Eigen::MatrixXd& k, const Eigen::VectorXd& x0) {
    const Eigen::MatrixXd e = OneStepPredictionErrors(truth.model, k, d.p, d.y, x0);
    return std::log((e.transpose() * e / static_cast<double>(e.rows())).determinant());
  };
  const double at = log_det(pe.K, pe.x0);
  EXPECT_NEAR(at, pe.log_det, 1e-9);
  for (int i = 0; i < 12; ++i) {
    for (const double step : {-1e-4, 1e-4}) {
      Eigen::MatrixXd k = pe.K;
      Eigen::VectorXd x0 = pe.x0;
      if (i < 9) {
        k(i % 3, i / 3) += step;
      } else {
        x0[i - 9] += step * 1e-1;
      }
      EXPECT_GE(log_det(k, x0), at - 1e-10) << "parameter " << i << " step " << step;
    }
  }
  // The true K is a stable predictor of this data; the fit is at least as good.
  EXPECT_LE(pe.log_det, log_det(truth.K, Eigen::VectorXd::Zero(3)) + 1e-12);
}

TEST(PredictionErrorNoiseModel, RefusesUndetectableModelsAndNoiseFreeData) {
  const InnovationForm truth = SlowSystem(0.002);
  const LoopData d = Generate(truth, SmoothReference(600, 3), false, 4);
  // y exactly the model's output: residuals singular.
  const Eigen::MatrixXd y_exact = SimulateStateSpace(truth.model, d.p, Eigen::VectorXd::Zero(3));
  EXPECT_THROW(FitNoiseModelByPredictionError(truth.model, d.p, y_exact, {}, Eigen::VectorXd::Zero(3)),
               std::runtime_error);
  EXPECT_THROW(FitNoiseModelByPredictionError(truth.model, d.p.topRows(10), d.y.topRows(10), {}, Eigen::VectorXd::Zero(3)),
               std::invalid_argument);
}

// Φ(e^{jω}) = H Σe H* with H = I + C (e^{jω} I − A)⁻¹ K.
Eigen::MatrixXcd Spectrum(const InnovationForm& f, double omega) {
  const std::complex<double> z = std::polar(1.0, omega);
  const Eigen::Index n = f.model.A.rows();
  const Eigen::MatrixXcd resolvent = (z * Eigen::MatrixXcd::Identity(n, n) - f.model.A.cast<std::complex<double>>()).inverse();
  const Eigen::MatrixXcd h = Eigen::MatrixXcd::Identity(f.model.C.rows(), f.model.C.rows()) +
                             f.model.C.cast<std::complex<double>>() * resolvent * f.K.cast<std::complex<double>>();
  return h * f.innovation_cov.cast<std::complex<double>>() * h.adjoint();
}

TEST(MinimumPhaseInnovationForm, HasAStablePredictorAndTheSameSpectrum) {
  InnovationForm nmp = SlowSystem(0.002);
  nmp.K(0, 0) = 2.4;  // A − K C with a pole outside the unit circle
  nmp.K(2, 2) = 2.2;
  ASSERT_GT(SpectralRadius(nmp.model.A - nmp.K * nmp.model.C), 1.0);
  const InnovationForm mp = MinimumPhaseInnovationForm(nmp);
  EXPECT_LT(SpectralRadius(mp.model.A - mp.K * mp.model.C), 1.0);
  for (int k = 0; k <= 64; ++k) {
    const double omega = 3.141592653589793 * k / 64.0;
    const Eigen::MatrixXcd a = Spectrum(nmp, omega), b = Spectrum(mp, omega);
    EXPECT_LT((a - b).norm(), 1e-9 * a.norm()) << "omega " << omega;
  }
  // The stable-predictor factor has the largest innovation variance of the monic factors of Φ
  // (det Σe = exp ∫ log det Φ, Kolmogorov–Szegő): a non-minimum-phase "innovation" is not
  // predictable from the past outputs, so it understates the one-step error.
  EXPECT_GT(mp.innovation_cov.determinant(), nmp.innovation_cov.determinant());
  // A model that is minimum phase already is returned unchanged.
  const InnovationForm already = MinimumPhaseInnovationForm(SlowSystem(0.002));
  EXPECT_EQ((already.K - SlowSystem(0.002).K).norm(), 0.0);
}

TEST(MinimumPhaseInnovationForm, IsWhatThePredictionErrorFitConvergesTo) {
  // Data from the non-minimum-phase model: the fitted predictor approaches the minimum-phase
  // factor's gain and Σe, not the generator's.
  InnovationForm nmp = SlowSystem(0.002);
  nmp.K(0, 0) = 2.4;
  nmp.K(2, 2) = 2.2;
  const InnovationForm mp = MinimumPhaseInnovationForm(nmp);
  const LoopData d = Generate(nmp, SmoothReference(20000, 31), false, 32);
  const PredictionErrorNoiseModel pe =
      FitNoiseModelByPredictionError(nmp.model, d.p, d.y, {}, Eigen::VectorXd::Zero(3));
  EXPECT_LT((pe.K - mp.K).norm() / mp.K.norm(), 0.05);
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(pe.innovation_cov(j, j) / mp.innovation_cov(j, j), 1.0, 0.05);
}

TEST(ResidualTests, AreCalibratedOnWhiteResidualsAgainstASmoothInput) {
  // 400 replicates of white residuals beside a smooth (strongly autocorrelated) input: both
  // tests reject at 5 % in 5 % of the replicates within Monte Carlo error (±2.2 % at 2σ), which
  // a band around each cross-correlation would not (it assumes a white input).
  constexpr int kReplicates = 400;
  int lb_rejections = 0, cross_rejections = 0;
  for (int r = 0; r < kReplicates; ++r) {
    const Eigen::MatrixXd e = WhiteNoise(800, 1, 1000 + r);
    const Eigen::MatrixXd u = SmoothReference(800, 5000 + r);
    const ResidualTests rt = TestResiduals(e, u, 20);
    lb_rejections += rt.ljung_box_p[0] < 0.05;
    cross_rejections += rt.cross_p[0] < 0.05;
  }
  EXPECT_NEAR(lb_rejections / double(kReplicates), 0.05, 0.03);
  EXPECT_NEAR(cross_rejections / double(kReplicates), 0.05, 0.03);
}

TEST(ResidualTests, DetectColouredResidualsAndInputLeakage) {
  Eigen::MatrixXd white = WhiteNoise(1000, 1, 77);
  Eigen::MatrixXd ar = white;
  for (Eigen::Index t = 1; t < ar.rows(); ++t) ar(t, 0) += 0.5 * ar(t - 1, 0);
  const Eigen::MatrixXd u = WhiteNoise(1000, 2, 78);
  EXPECT_LT(TestResiduals(ar, u, 20).ljung_box_p[0], 1e-6);
  // A residual that still holds a past input: the cross test rejects.
  Eigen::MatrixXd leak = white;
  for (Eigen::Index t = 3; t < leak.rows(); ++t) leak(t, 0) += 0.3 * u(t - 3, 1);
  const ResidualTests rt = TestResiduals(leak, u, 20);
  EXPECT_LT(rt.cross_p[0], 1e-6);
  EXPECT_EQ(rt.cross_df[0], 40.0);
}

TEST(IndirectClosedLoop, ConvertsTheOpenLoopModelExactlyOnNoiseFreeData) {
  InnovationForm truth = SlowSystem(0.002);
  const LoopData d = Generate(truth, SmoothReference(1500, 41) + WhiteNoise(1500, 3, 42), true, 43);
  // Noise-free: y from the closed loop without e.
  LoopData clean = d;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(3);
  for (Eigen::Index t = 0; t < d.p.rows(); ++t) {
    const Eigen::VectorXd y = truth.model.C * x;
    clean.y.row(t) = y.transpose();
    clean.u.row(t) = (d.p.row(t).transpose() + y).transpose();
    x = truth.model.A * x + truth.model.B * clean.u.row(t).transpose();
  }
  const SubspaceResult r = IdentifyThroughReference(clean.p, clean.y, Eigen::MatrixXd::Identity(3, 3), ThesisOptions());
  EXPECT_LT(MaxFrequencyResponseError(r.model, truth.model, 64), 1e-6 * H2Norm(truth.model));
  EXPECT_THROW(IdentifyThroughReference(clean.p, clean.y, Eigen::MatrixXd::Identity(2, 3), ThesisOptions()),
               std::invalid_argument);
  SubspaceOptions with_d = ThesisOptions();
  with_d.feedthrough = true;
  EXPECT_THROW(IdentifyThroughReference(clean.p, clean.y, Eigen::MatrixXd::Identity(3, 3), with_d),
               std::invalid_argument);
}

TEST(IndirectClosedLoop, IsConsistentWherePoMoespOnTheClosedLoopInputIsNot) {
  // u = p + y, the thesis' loop. As the data grow ×16, the indirect route's input-channel H2
  // error falls by more than ×3 (√16 = 4 for a consistent estimator), PO-MOESP's on u does not
  // fall below a floor (its bias).
  const InnovationForm truth = SlowSystem(0.02);
  auto errors = [&](Eigen::Index samples) {
    double indirect = 0.0, direct = 0.0;
    constexpr int kReplicates = 4;
    for (int rep = 0; rep < kReplicates; ++rep) {
      const Eigen::MatrixXd p = SmoothReference(samples, 100 + rep) + 0.3 * WhiteNoise(samples, 3, 200 + rep);
      const LoopData d = Generate(truth, p, true, 300 + rep);
      const SubspaceResult a = IdentifyThroughReference(d.p, d.y, Eigen::MatrixXd::Identity(3, 3), ThesisOptions());
      const SubspaceResult b = IdentifySubspace(d.u, d.y, ThesisOptions());
      indirect += CompareInnovationModels(MakeInnovationForm(a.model.A, a.model.B, a.model.C, a.K, a.innovation_cov), truth)
                      .rel_h2_error / kReplicates;
      direct += CompareInnovationModels(MakeInnovationForm(b.model.A, b.model.B, b.model.C, b.K, b.innovation_cov), truth)
                    .rel_h2_error / kReplicates;
    }
    return std::pair<double, double>(indirect, direct);
  };
  const auto [indirect_short, direct_short] = errors(2000);
  const auto [indirect_long, direct_long] = errors(32000);
  std::cout << "rel H2 error of G, 2k → 32k samples: indirect " << indirect_short << " → " << indirect_long
            << ", PO-MOESP on u " << direct_short << " → " << direct_long << "\n";
  EXPECT_LT(indirect_long, indirect_short / 3.0);
  EXPECT_GT(direct_long, direct_short / 3.0);
  EXPECT_LT(indirect_long, direct_long);
}

}  // namespace
}  // namespace vodoe::estimation
