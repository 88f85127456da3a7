#include "doe/flight_analysis.h"

#include <exception>
#include <limits>
#include <string>

#include <Eigen/Core>

#include "estimation/allan/allan_confidence.h"
#include "estimation/subspace/kalman_predictor.h"
#include "estimation/subspace/model_characteristics.h"
#include "estimation/subspace/model_comparison.h"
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

std::vector<double> ToVector(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

}  // namespace

StateSpaceTruth StateSpaceTruthOf(const sim::VoErrorParameters& e) {
  StateSpaceTruth t;
  t.present = e.use_state_space;
  t.alone = e.use_state_space && !e.use_noise && !e.use_physical;
  t.generator_input = e.state_space_input_is_truth ? "true_position" : "vo_position";
  if (!t.present) return t;
  t.tav = e.state_space.variable_value;
  t.A = e.state_space.A;
  t.B = e.state_space.B;
  t.C = e.state_space.C;
  t.K = e.state_space.K;
  t.innovation_cov = e.state_space.innovation_covariance;
  return t;
}

estimation::InnovationForm InnovationFormOf(const IdentResult& ident) {
  return estimation::MakeInnovationForm(ident.A, ident.B, ident.C, ident.K, ident.innovation_cov);
}

estimation::InnovationForm TrueModelForInput(const StateSpaceTruth& t, IdentInput input) {
  estimation::InnovationForm f = estimation::MakeInnovationForm(t.A, t.B, t.C, t.K, t.innovation_cov);
  const bool generator_truth = t.generator_input == "true_position";
  const bool input_truth = input == IdentInput::kTruePosition;
  if (generator_truth == input_truth) return f;
  if (input_truth) {
    // The generator is driven by u = p + y (VO position): with y = C x + e,
    // x' = A x + B (p + C x + e) + K e = (A + BC) x + B p + (B + K) e.
    f.model.A = t.A + t.B * t.C;
    f.K = t.K + t.B;
  } else {
    // The generator is driven by p; in terms of u = p + y: x' = (A − BC) x + B u + (K − B) e.
    f.model.A = t.A - t.B * t.C;
    f.K = t.K - t.B;
  }
  return f;
}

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

void CompareWithTruth(IdentVariant& v, const StateSpaceTruth& truth, IdentInput input, const Eigen::MatrixXd& y) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  v.truth_known = false;
  v.eig_abs.clear();
  v.eig_abs_true.clear();
  v.rel_h2_error = v.rel_h2_noise_error = v.rel_freq_error = v.dsigma_B_true = v.e_max_true = kNaN;
  v.sigma_G_max_true.fill(kNaN);
  if (!v.ident.ok) return;
  try {
    const estimation::InnovationForm true_model = TrueModelForInput(truth, input);
    const estimation::ModelComparison c = estimation::CompareInnovationModels(InnovationFormOf(v.ident), true_model);
    v.eig_abs = ToVector(c.eig_abs);
    v.eig_abs_true = ToVector(c.eig_abs_true);
    v.rel_h2_error = c.rel_h2_error;
    v.rel_h2_noise_error = c.rel_h2_noise_error;
    v.rel_freq_error = c.rel_freq_error;
    const estimation::ModelCharacteristics mc = estimation::ComputeModelCharacteristics(true_model.model, y, {});
    v.dsigma_B_true = mc.dsigma_B;
    for (int k = 0; k < kAxes && k < mc.sigma_G_max.size(); ++k) v.sigma_G_max_true[k] = mc.sigma_G_max[k];
    v.e_max_true = mc.e_max;
    v.truth_known = true;
  } catch (const std::exception&) {
    // A comparison that cannot be made (shapes that do not fit) leaves NaN and truth_known false.
  }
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
  f.state_space_truth = StateSpaceTruthOf(truth);
  for (const estimation::SubspaceMethod method : spec.ident.methods) {
    for (const IdentInput input : spec.ident.inputs) {
      AnalysisSpec one = spec;
      one.ident.method = method;
      IdentVariant v;
      v.method = estimation::ToString(method);
      v.input = IdentInputName(input);
      const Eigen::MatrixXd u = input == IdentInput::kTruePosition ? Eigen::MatrixXd(record.vo_truth)
                                                                   : Eigen::MatrixXd(record.vo_position);
      v.ident = IdentifyFlightModel(u, record.vo_error, one);
      if (f.state_space_truth.alone && v.ident.ok) CompareWithTruth(v, f.state_space_truth, input, record.vo_error);
      f.ident_variants.push_back(std::move(v));
    }
  }
  f.ident = f.ident_variants.front().ident;
  return f;
}

}  // namespace vodoe::doe
