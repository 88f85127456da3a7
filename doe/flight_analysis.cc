#include "doe/flight_analysis.h"

#include <exception>
#include <string>

#include <Eigen/Core>

#include "estimation/allan/allan_confidence.h"
#include "estimation/subspace/kalman_predictor.h"
#include "estimation/subspace/model_characteristics.h"
#include "estimation/subspace/model_invariants.h"

namespace vodoe::doe {
namespace {

estimation::NoiseTerms TruthOf(const sim::NoiseCoefficients& c) {
  estimation::NoiseTerms t;
  t.n = c.N;
  t.k = c.K;
  t.t_b = c.T_B;
  t.q_b = c.Q_B;
  t.r = c.R;
  return t;
}

}  // namespace

AxisNoiseResult AnalyzeAxisNoise(const Eigen::Ref<const Eigen::VectorXd>& error, double rate_hz,
                                 const AnalysisSpec& spec) {
  estimation::AllanOptions options;
  options.estimator = spec.estimator;
  options.grid = spec.taus;
  const estimation::AllanResult allan = estimation::ComputeAllanVariance(error, rate_hz, options);
  const estimation::AllanIntervals ci = estimation::ComputeConfidenceIntervals(error, allan);
  estimation::NoiseFitOptions fit_options;
  fit_options.model = spec.noise_model;
  const estimation::NoiseFit fit = estimation::FitNoiseModel(allan, ci, fit_options);
  AxisNoiseResult r;
  r.fit = fit.terms;
  r.se = fit.se;
  r.reduced_chi2 = fit.reduced_chi2;
  r.model = fit.model;
  r.at_bound = fit.BoundMask();
  r.chi2 = fit.chi2;
  r.dof = fit.dof;
  r.misfit_threshold = fit.misfit_threshold;
  r.misfit = fit.misfit;
  r.se_correlated = fit.se_method == "correlated";
  for (std::size_t c = 0; c < fit.candidates.size() && c < r.aicc.size(); ++c) r.aicc[c] = fit.candidates[c].aicc;
  r.tau = allan.tau;
  r.adev = allan.adev;
  r.ci_low = ci.adev_low;
  r.ci_high = ci.adev_high;
  return r;
}

IdentResult IdentifyFlightModel(const Eigen::MatrixXd& u, const Eigen::MatrixXd& y, const AnalysisSpec& spec) {
  IdentResult r;
  try {
    estimation::SubspaceOptions options;
    options.method = spec.ident.method;
    options.block_rows = spec.ident.block_rows;
    options.order = spec.ident.order;
    options.feedthrough = spec.ident.feedthrough;
    options.noise_model = true;
    const estimation::SubspaceResult s = estimation::IdentifySubspace(u, y, options);
    r.order = static_cast<int>(s.order);
    r.A = s.model.A;
    r.B = s.model.B;
    r.C = s.model.C;
    r.K = s.K;
    r.innovation_cov = s.innovation_cov;
    r.singular_values = s.singular_values;
    const Eigen::VectorXcd eig = estimation::SortedEigenvalues(s.model.A);
    r.eig_A.assign(eig.data(), eig.data() + eig.size());

    const estimation::ModelCharacteristics mc = estimation::ComputeModelCharacteristics(s.model, y, {});
    r.dsigma_B = mc.dsigma_B;
    for (int k = 0; k < kAxes && k < mc.sigma_G_max.size(); ++k) r.sigma_G_max[k] = mc.sigma_G_max[k];
    r.e_max = mc.e_max;

    // The thesis' complete one-step predictor (eq. 3.59–3.63) from the estimated initial state;
    // CompletePredictor throws std::domain_error when A − K C is not stable.
    const estimation::PredictorSystem predictor = estimation::CompletePredictor(s.model, s.K);
    const Eigen::MatrixXd y_hat = estimation::PredictOneStep(predictor, u, y, s.x0);
    for (int k = 0; k < kAxes && k < y.cols(); ++k) {
      const estimation::AbsoluteErrorStats stats = estimation::AbsoluteErrorStatistics(y.col(k), y_hat.col(k));
      r.predictor_abs_mean[k] = stats.mean;
      r.predictor_abs_std[k] = stats.sd;
    }
    r.ok = true;
  } catch (const std::exception& e) {
    r.ok = false;
    r.error = e.what();
  }
  return r;
}

FlightResult AnalyzeFlight(const sim::FlightRecord& record, const AnalysisSpec& spec) {
  FlightResult f;
  f.design_point = static_cast<int>(record.spec.key.design_point);
  f.replicate = static_cast<int>(record.spec.key.replicate);
  f.status = sim::FlightStatusName(record.status);
  f.duration = record.duration;
  f.tracking_rms = record.tracking_rms;
  f.vo_samples = static_cast<int>(record.vo_error.rows());

  const sim::VoErrorParameters& truth = record.spec.error;
  const bool truth_known = truth.use_noise && !truth.use_state_space && !truth.use_physical;
  std::string not_analysed;
  for (int a = 0; a < kAxes; ++a) {
    try {
      f.noise[a] = AnalyzeAxisNoise(record.vo_error.col(a), truth.rate, spec);
    } catch (const std::exception& e) {
      f.noise[a] = AxisNoiseResult{};
      if (not_analysed.empty()) {
        not_analysed = std::string("the Allan analysis of axis ") + kAxisNames[a] + " on " +
                       std::to_string(f.vo_samples) + " VO samples failed: " + e.what();
      }
    }
    f.noise[a].truth = truth.use_noise ? TruthOf(truth.noise[a]) : estimation::NoiseTerms{};
    f.noise[a].truth_known = truth_known;
  }
  if (!not_analysed.empty()) f.status += ": not analysed: " + not_analysed;
  f.ident = IdentifyFlightModel(record.vo_position, record.vo_error, spec);
  return f;
}

}  // namespace vodoe::doe
