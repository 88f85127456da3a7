#include "doe/flight_analysis.h"

#include <exception>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Core>

#include "doe/builtin_identification_methods.h"
#include "doe/identification_method_registry.h"
#include "estimation/allan/allan_confidence.h"
#include "estimation/subspace/kalman_predictor.h"
#include "estimation/subspace/minimum_phase_form.h"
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
  t.alone = e.use_state_space && !e.use_noise && !e.use_physical && !e.use_spectral;
  t.generator_input = e.state_space_input_is_truth ? "true_position" : "vo_position";
  if (!t.present) return t;
  t.tav = e.state_space.variable_value;
  t.A = e.state_space.A;
  t.B = e.state_space.B;
  t.C = e.state_space.C;
  t.K = e.state_space.K;
  t.innovation_cov = e.state_space.innovation_covariance;
  SetMinimumPhaseTruth(t);
  return t;
}

void SetMinimumPhaseTruth(StateSpaceTruth& t) {
  t.K_min_phase = t.K;
  t.innovation_cov_min_phase = t.innovation_cov;
  if (!t.present || t.innovation_cov.size() == 0) return;
  try {
    const estimation::InnovationForm mp =
        estimation::MinimumPhaseInnovationForm(estimation::MakeInnovationForm(t.A, t.B, t.C, t.K, t.innovation_cov));
    t.K_min_phase = mp.K;
    t.innovation_cov_min_phase = mp.innovation_cov;
  } catch (const std::exception&) {
    // Σe singular (a noise-free generator) or a noise zero on the unit circle: the generator's
    // form is the only one there is.
  }
}

estimation::InnovationForm InnovationFormOf(const IdentResult& ident) {
  return estimation::MakeInnovationForm(ident.A, ident.B, ident.C, ident.K, ident.innovation_cov);
}

namespace {

// (A, B, C, K, Σe) of the generator's input, seen from `input`.
estimation::InnovationForm SeenFrom(const StateSpaceTruth& t, const Eigen::MatrixXd& k, const Eigen::MatrixXd& sigma,
                                    IdentInput input) {
  estimation::InnovationForm f = estimation::MakeInnovationForm(t.A, t.B, t.C, k, sigma);
  const bool generator_truth = t.generator_input == "true_position";
  const bool input_truth = input == IdentInput::kTruePosition;
  if (generator_truth == input_truth) return f;
  if (input_truth) {
    // The generator is driven by u = p + y (VO position): with y = C x + e,
    // x' = A x + B (p + C x + e) + K e = (A + BC) x + B p + (B + K) e.
    f.model.A = t.A + t.B * t.C;
    f.K = k + t.B;
  } else {
    // The generator is driven by p; in terms of u = p + y: x' = (A − BC) x + B u + (K − B) e.
    f.model.A = t.A - t.B * t.C;
    f.K = k - t.B;
  }
  return f;
}

}  // namespace

estimation::InnovationForm TrueModelForInput(const StateSpaceTruth& t, IdentInput input) {
  return SeenFrom(t, t.K, t.innovation_cov, input);
}

estimation::InnovationForm ReachableModelForInput(const StateSpaceTruth& t, IdentInput input) {
  if (t.K_min_phase.size() == 0) return TrueModelForInput(t, input);
  return SeenFrom(t, t.K_min_phase, t.innovation_cov_min_phase, input);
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
  r.point_misfit = fit.point_misfit;
  r.worst_point_tau = fit.worst_point_tau;
  r.worst_point_ratio = fit.worst_point_ratio;
  r.se_correlated = fit.se_method == "correlated";
  for (std::size_t c = 0; c < fit.candidates.size() && c < r.aicc.size(); ++c) r.aicc[c] = fit.candidates[c].aicc;
  r.tau = allan.tau;
  r.adev = allan.adev;
  r.ci_low = ci.adev_low;
  r.ci_high = ci.adev_high;
  return r;
}

namespace {

IdentResult Failed(const std::exception& e) {
  IdentResult r;
  r.ok = false;
  r.error = e.what();
  return r;
}

// The series of one identification input of the flight.
IdentificationSeries SeriesOf(const std::string& flight, IdentInput input, const Eigen::MatrixXd& u,
                              const Eigen::MatrixXd& y, const Eigen::MatrixXd& reference, double rate_hz,
                              const std::vector<IdentificationLevel>& levels, const AnalysisSpec& spec,
                              const IdentMethodSpec& method) {
  return IdentificationSeries{.flight = flight, .input = IdentInputName(input), .u = u, .y = y, .reference = reference,
                              .rate_hz = rate_hz, .levels = levels,
                              .order = method.order >= 0 ? method.order : spec.ident.order,
                              .block_rows = spec.ident.block_rows, .feedthrough = spec.ident.feedthrough};
}

// One identification through `method`, described on (u, y); never throws.
IdentResult IdentifyWith(const IdentificationMethod& method, const IdentificationSeries& series, bool check) {
  try {
    const IdentifiedModel model = method.Identify(series);
    if (check) CheckIdentifiedModel(model, series.u.cols(), series.y.cols(), series.order, series.feedthrough);
    return DescribeIdentifiedModel(model, series.u, series.y);
  } catch (const std::exception& e) {
    return Failed(e);
  }
}

}  // namespace

IdentResult IdentifyFlightModel(const Eigen::MatrixXd& u, const Eigen::MatrixXd& y, const AnalysisSpec& spec) {
  // indirect-po-moesp from an input that is not in a loop with y is PO-MOESP itself.
  const estimation::SubspaceMethod method = spec.ident.method == estimation::SubspaceMethod::kIndirectPoMoesp
                                                ? estimation::SubspaceMethod::kPoMoesp
                                                : spec.ident.method;
  const IdentMethodSpec m{.name = estimation::ToString(method)};
  return IdentifyWith(SubspaceIdentificationMethod(method),
                      SeriesOf("", IdentInput::kTruePosition, u, y, u, 0.0, {}, spec, m), false);
}

IdentResult IdentifyFlightModelThroughReference(const Eigen::MatrixXd& reference, const Eigen::MatrixXd& y,
                                                const AnalysisSpec& spec) {
  // The VO position is the true position plus the VO error: u = r + y, F = I.
  const Eigen::MatrixXd u = reference + y;
  const IdentMethodSpec m{.name = "indirect-po-moesp"};
  return IdentifyWith(SubspaceIdentificationMethod(estimation::SubspaceMethod::kIndirectPoMoesp),
                      SeriesOf("", IdentInput::kVoPosition, u, y, reference, 0.0, {}, spec, m), false);
}

void CompareWithTruth(IdentVariant& v, const StateSpaceTruth& truth, IdentInput input, const Eigen::MatrixXd& y) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  v.truth_known = false;
  v.eig_abs.clear();
  v.eig_abs_true.clear();
  v.rel_h2_error = v.rel_h2_noise_error = v.rel_h2_noise_error_generator = v.rel_freq_error = v.dsigma_B_true =
      v.e_max_true = kNaN;
  v.sigma_G_max_true.fill(kNaN);
  if (!v.ident.ok) return;
  try {
    const estimation::InnovationForm true_model = TrueModelForInput(truth, input);
    const estimation::InnovationForm identified = InnovationFormOf(v.ident);
    const estimation::ModelComparison c = estimation::CompareInnovationModels(identified, true_model);
    v.eig_abs = ToVector(c.eig_abs);
    v.eig_abs_true = ToVector(c.eig_abs_true);
    v.rel_h2_error = c.rel_h2_error;
    v.rel_h2_noise_error_generator = c.rel_h2_noise_error;
    v.rel_h2_noise_error =
        estimation::CompareInnovationModels(identified, ReachableModelForInput(truth, input)).rel_h2_noise_error;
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
  return AnalyzeFlight(record, spec, FlightIdentificationContext{});
}

FlightResult AnalyzeFlight(const sim::FlightRecord& record, const AnalysisSpec& spec,
                           const FlightIdentificationContext& context) {
  FlightResult f;
  f.design_point = static_cast<int>(record.spec.key.design_point);
  f.replicate = static_cast<int>(record.spec.key.replicate);
  f.status = sim::FlightStatusName(record.status);
  f.duration = record.duration;
  f.tracking_rms = record.tracking_rms;
  f.vo_samples = static_cast<int>(record.vo_error.rows());

  const sim::VoErrorParameters& truth = record.spec.error;
  const bool truth_known = truth.use_noise && !truth.use_state_space && !truth.use_physical && !truth.use_spectral;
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
  std::vector<std::unique_ptr<IdentificationMethod>> own;
  const std::vector<std::unique_ptr<IdentificationMethod>>* methods = context.methods;
  if (!methods) {
    own = MakeIdentificationMethods(spec, {});
    methods = &own;
  }
  if (methods->size() != spec.ident.methods.size()) {
    throw std::invalid_argument("AnalyzeFlight: " + std::to_string(methods->size()) + " method objects for the " +
                                std::to_string(spec.ident.methods.size()) + " methods of analysis.ident.methods");
  }
  const Eigen::MatrixXd vo_position = record.vo_position, vo_truth = record.vo_truth, vo_error = record.vo_error;
  for (std::size_t k = 0; k < spec.ident.methods.size(); ++k) {
    const IdentMethodSpec& method = spec.ident.methods[k];
    // The built-in methods' results are as they were before the interface: no note, no size check.
    const bool users = !BuiltinSubspaceMethod(method.name) || method.external();
    for (const IdentInput input : spec.ident.inputs) {
      IdentVariant v;
      v.method = method.name;
      v.input = IdentInputName(input);
      const Eigen::MatrixXd& u = input == IdentInput::kTruePosition ? vo_truth : vo_position;
      v.ident = IdentifyWith(*(*methods)[k],
                             SeriesOf(context.flight, input, u, vo_error, vo_truth, truth.rate, context.levels, spec, method),
                             users);
      if (users && !v.ident.ok) {
        f.notes += (f.notes.empty() ? "" : "\n") + (context.flight.empty() ? std::string("the flight") : context.flight) +
                   ": the identification " + v.method + "." + v.input + " failed: " + v.ident.error;
      }
      if (f.state_space_truth.alone && v.ident.ok) CompareWithTruth(v, f.state_space_truth, input, record.vo_error);
      f.ident_variants.push_back(std::move(v));
    }
  }
  f.ident = f.ident_variants.front().ident;
  return f;
}

}  // namespace vodoe::doe
