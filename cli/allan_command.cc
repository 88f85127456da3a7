// `vodoe allan --csv F --column C --rate HZ [--taus octave|decade|all|LIST]
// [--estimator oadev|adev|mdev] [--confidence P] [--fit nk|nkgm|nkgmr|auto]
// [--noise-model-out FILE] [--kalibr-out FILE] [--stream [--alpha A]] [--format table|json]`:
// the Allan deviation of one CSV column treated as rate-type data (τ = m/fs, IEEE Std 952),
// its chi-squared confidence intervals (Greenhall–Riley EDF, lag-1 noise identification), and
// optionally the fit of the thesis' noise terms with standard errors plus the IEEE 952 slope
// read-outs, exported on request as the simulator's noise-model YAML and a Kalibr-style summary.
// --stream reads the file in blocks (memory independent of its length; octave grid, oadev or
// adev only); the noise type of the EDF then cannot be identified from the series and is --alpha
// (default 0, white) at every tau.
//
// JSON: {"estimator","rate_hz","samples","confidence","tau":[…],"m":[…],"avar":[…],"adev":[…],
// "n":[…],"alpha":[…],"edf":[…],"ci_low":[…],"ci_high":[…] (bounds of adev),
// "fit":{"model","automatic","N","K","T_B","Q_B","R","se":{"N","K","T_B","Q_B","R"},
// "bound":{"N","K","T_B","Q_B","R": true where the term sits at its bound},"at_bound":[…],
// "se_method":"correlated"|"independent","chi2","dof","reduced_chi2","misfit_threshold","misfit",
// "warning" (null when the model describes the data),"effective_points","aicc",
// "candidates":[{"model","chi2","dof","reduced_chi2","effective_points","aicc","misfit",
// "chosen"}] (with --fit auto; else [])} or null, "slopes":{"N","K","B"} (null where not found)}.
// A term at its bound prints as "0 (bound)" (T_B at the edge of the tau range as its value and
// "(bound)"), never as a bare zero; a misfit prints a "warning:" line.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "cli/commands.h"
#include "cli/options.h"
#include "cli/output_checks.h"
#include "estimation/allan/allan_confidence.h"
#include "estimation/allan/allan_variance.h"
#include "estimation/allan/noise_fit.h"
#include "estimation/allan/noise_model_export.h"
#include "estimation/allan/streaming_allan.h"
#include "results/atomic_file.h"
#include "results/csv_table.h"

namespace po = boost::program_options;

namespace vodoe::cli {
namespace {

nlohmann::json Number(double v) {
  if (!std::isfinite(v)) return nullptr;
  return v;
}

std::string ShortNumber(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", v);
  return text;
}


}  // namespace

int RunAllanCommand(const std::vector<std::string>& args, std::ostream& out) {
  po::options_description desc("vodoe allan --csv F --column C --rate HZ [options]");
  desc.add_options()
      ("csv", po::value<std::string>()->required(), "input CSV file (header line, one column per series)")
      ("column", po::value<std::string>()->required(), "column holding the rate-type samples")
      ("rate", po::value<double>()->required(), "sample rate fs in Hz (tau = m / fs)")
      ("taus", po::value<std::string>()->default_value("octave"),
       "averaging times: octave, decade, all, or a comma-separated list of seconds")
      ("estimator", po::value<std::string>()->default_value("oadev"), "oadev (overlapping), adev, mdev")
      ("confidence", po::value<double>()->default_value(0.682689492137085897),
       "two-sided confidence of the intervals (default one sigma)")
      ("fit", po::value<std::string>(), "fit the noise terms: nk, nkgm, nkgmr, or auto (smallest AICc of the three)")
      ("noise-model-out", po::value<std::string>(), "with --fit: write the simulator's noise-model YAML here")
      ("kalibr-out", po::value<std::string>(), "with --fit: write a Kalibr-style imu.yaml summary here")
      ("stream", "read the CSV in chunks (octave grid; for files larger than memory)")
      ("alpha", po::value<int>(), "noise exponent for the EDF at every tau (+2 ... -2); default: identified (0 with --stream)");
  AddFormatOption(desc, {"table", "json"});
  po::variables_map vm;
  if (!ParseCommandLine(args, desc, {}, vm, out)) return 0;
  const OutputFormat format = ParseFormat(vm, {"table", "json"});
  const double rate = vm["rate"].as<double>();
  if (!(rate > 0.0) || !std::isfinite(rate)) {
    std::ostringstream msg;
    msg << "--rate " << rate << " is not a sample rate; give a positive number of Hz";
    throw UsageError(msg.str());
  }
  estimation::AllanOptions options;
  try {
    options.estimator = estimation::ParseAllanEstimator(vm["estimator"].as<std::string>());
    estimation::ParseTauGrid(vm["taus"].as<std::string>(), options);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  std::optional<estimation::NoiseModelKind> model;
  if (vm.count("fit")) {
    try {
      model = estimation::ParseNoiseModel(vm["fit"].as<std::string>());
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--fit: ") + e.what());
    }
  }
  if (!model && (vm.count("noise-model-out") || vm.count("kalibr-out"))) {
    throw UsageError("--noise-model-out and --kalibr-out need --fit nk|nkgm|nkgmr|auto");
  }

  const std::string path = vm["csv"].as<std::string>();
  const std::string column = vm["column"].as<std::string>();
  // Checked before the (possibly long) computation, so a wrong path costs nothing.
  for (const char* option : {"noise-model-out", "kalibr-out"}) {
    if (vm.count(option)) RefuseOutputOverInputs(std::string("--") + option, vm[option].as<std::string>(), {{"--csv file", path}});
  }
  if (vm.count("noise-model-out") && vm.count("kalibr-out") &&
      vm["noise-model-out"].as<std::string>() == vm["kalibr-out"].as<std::string>()) {
    throw UsageError("--noise-model-out and --kalibr-out are the same file '" + vm["kalibr-out"].as<std::string>() +
                     "'; give each its own path");
  }
  estimation::AllanConfidenceOptions ci_options;
  ci_options.confidence = vm["confidence"].as<double>();
  if (!(ci_options.confidence > 0.0 && ci_options.confidence < 1.0)) {
    throw UsageError("--confidence must lie strictly between 0 and 1");
  }
  if (vm.count("alpha")) {
    ci_options.fixed_alpha = true;
    ci_options.alpha = vm["alpha"].as<int>();
    if (ci_options.alpha > 2 || ci_options.alpha < -2) throw UsageError("--alpha must be one of 2, 1, 0, -1, -2");
  }
  estimation::AllanResult r;
  estimation::AllanIntervals ci;
  if (vm.count("stream")) {
    if (options.grid != estimation::TauGrid::kOctave || options.estimator == estimation::AllanEstimator::kModified) {
      throw UsageError("--stream works on the octave grid with --estimator oadev or adev");
    }
    estimation::StreamingAllanOptions stream_options;
    stream_options.estimator = options.estimator;
    estimation::StreamingAllanVariance stream(rate, stream_options);
    results::StreamCsvColumn(path, column, 65536, [&](const double* v, std::size_t n) {
      stream.Add(v, static_cast<std::int64_t>(n));
    });
    if (stream.Length() == 0) throw std::invalid_argument("Column '" + column + "' of " + path + " has no samples.");
    try {
      r = stream.Result();
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("Column '" + column + "' of " + path + ": " + e.what());
    }
    ci_options.fixed_alpha = true;  // no series in memory to identify the noise on
    ci = estimation::ComputeConfidenceIntervals(Eigen::VectorXd(), r, ci_options);
  } else {
    const results::CsvTable table = results::CsvTable::Read(path, {.numeric = {column}, .text = {}});
    const Eigen::Map<const Eigen::VectorXd> y = table.NumericView(column);  // throws naming file:line on NaN, Inf
    if (y.size() == 0) throw std::invalid_argument("Column '" + column + "' of " + path + " has no samples.");
    try {
      r = estimation::ComputeAllanVariance(y, rate, options);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("Column '" + column + "' of " + path + ": " + e.what());
    }
    ci = estimation::ComputeConfidenceIntervals(y, r, ci_options);
  }
  std::optional<estimation::NoiseFit> fit;
  if (model) {
    estimation::NoiseFitOptions fit_options;
    fit_options.model = *model;
    fit = estimation::FitNoiseModel(r, ci, fit_options);
    const std::vector<estimation::AxisNoiseModel> axes = {{column, *fit}};
    if (vm.count("noise-model-out")) {
      results::WriteFileAtomically(vm["noise-model-out"].as<std::string>(), estimation::NoiseModelYaml(axes, rate),
                                   "the noise model");
    }
    if (vm.count("kalibr-out")) {
      results::WriteFileAtomically(vm["kalibr-out"].as<std::string>(), estimation::KalibrImuYaml(axes, rate),
                                   "the Kalibr summary");
    }
  }
  const estimation::SlopeReadouts slopes = estimation::ReadSlopes(r);

  if (format == OutputFormat::kJson) {
    nlohmann::json j;
    j["estimator"] = estimation::AllanEstimatorName(r.estimator);
    j["rate_hz"] = rate;
    j["samples"] = r.length;
    j["confidence"] = ci_options.confidence;
    j["tau"] = r.tau;
    j["m"] = r.m;
    j["avar"] = r.avar;
    j["adev"] = r.adev;
    j["n"] = r.n;
    j["alpha"] = ci.alpha;
    j["edf"] = ci.edf;
    j["ci_low"] = ci.adev_low;
    j["ci_high"] = ci.adev_high;
    if (fit) {
      const auto& t = fit->terms;
      const int bound = fit->BoundMask();
      nlohmann::json candidates = nlohmann::json::array();
      for (const auto& c : fit->candidates) {
        candidates.push_back({{"model", estimation::NoiseModelName(c.model)},
                              {"chi2", Number(c.chi2)},
                              {"dof", c.dof},
                              {"reduced_chi2", Number(c.reduced_chi2)},
                              {"effective_points", Number(c.effective_points)},
                              {"aicc", Number(c.aicc)},
                              {"misfit", c.misfit},
                              {"chosen", c.model == fit->model}});
      }
      const std::string warning = estimation::NoiseFitWarning(*fit);
      j["fit"] = {{"model", estimation::NoiseModelName(fit->model)},
                  {"automatic", fit->automatic},
                  {"N", t.n}, {"K", t.k}, {"T_B", Number(t.t_b)}, {"Q_B", t.q_b}, {"R", t.r},
                  {"se", {{"N", Number(fit->se.n)}, {"K", Number(fit->se.k)}, {"T_B", Number(fit->se.t_b)},
                          {"Q_B", Number(fit->se.q_b)}, {"R", Number(fit->se.r)}}},
                  {"bound", {{"N", (bound & estimation::kBoundN) != 0}, {"K", (bound & estimation::kBoundK) != 0},
                             {"T_B", (bound & estimation::kBoundTB) != 0}, {"Q_B", (bound & estimation::kBoundQB) != 0},
                             {"R", (bound & estimation::kBoundR) != 0}}},
                  {"at_bound", fit->at_bound},
                  {"se_method", fit->se_method},
                  {"chi2", fit->chi2},
                  {"dof", fit->dof},
                  {"reduced_chi2", Number(fit->reduced_chi2)},
                  {"misfit_threshold", Number(fit->misfit_threshold)},
                  {"misfit", fit->misfit},
                  {"warning", warning.empty() ? nlohmann::json(nullptr) : nlohmann::json(warning)},
                  {"effective_points", Number(fit->effective_points)},
                  {"aicc", Number(fit->aicc)},
                  {"candidates", candidates}};
    } else {
      j["fit"] = nullptr;
    }
    auto slope = [](const estimation::SlopeReadout& s) -> nlohmann::json {
      if (!s.found) return nullptr;
      return {{"value", s.value}, {"tau", s.tau}};
    };
    j["slopes"] = {{"N", slope(slopes.n)}, {"K", slope(slopes.k)}, {"B", slope(slopes.b)}};
    out << j.dump(2) << "\n";
    return 0;
  }

  char line[256];
  out << "Allan deviation (" << estimation::AllanEstimatorName(r.estimator) << ") of '" << column << "' in " << path
      << ": " << r.length << " samples at " << rate << " Hz\n";
  std::snprintf(line, sizeof line, "%12s %8s %10s %14s %14s %14s %6s %9s\n", "tau [s]", "m", "n",
                estimation::AllanEstimatorName(r.estimator).c_str(), "ci_low", "ci_high", "alpha", "edf");
  out << line;
  for (std::size_t i = 0; i < r.m.size(); ++i) {
    std::snprintf(line, sizeof line, "%12.6g %8lld %10lld %14.6e %14.6e %14.6e %6d %9.4g\n", r.tau[i],
                  static_cast<long long>(r.m[i]), static_cast<long long>(r.n[i]), r.adev[i], ci.adev_low[i],
                  ci.adev_high[i], ci.alpha[i], ci.edf[i]);
    out << line;
  }
  std::snprintf(line, sizeof line, "Intervals at %.4g %% confidence (chi-squared, Greenhall-Riley EDF).\n",
                100.0 * ci_options.confidence);
  out << line;
  if (fit) {
    const auto& t = fit->terms;
    const int bound = fit->BoundMask();
    out << "Noise-term fit (" << estimation::NoiseModelName(fit->model) << (fit->automatic ? ", chosen by AICc" : "")
        << ", weighted LS; standard errors "
        << (fit->se_method == "correlated" ? "with the covariance of the correlated tau estimates" : "treating the tau as independent")
        << "):\n";
    auto row = [&](const char* name, double v, double se, int bit) {
      if (bound & bit) {
        std::snprintf(line, sizeof line, "  %-4s %14s  (bound)\n", name, v == 0.0 ? "0" : ShortNumber(v).c_str());
      } else {
        std::snprintf(line, sizeof line, "  %-4s %14.6e  se %12.4e\n", name, v, se);
      }
      out << line;
    };
    row("N", t.n, fit->se.n, estimation::kBoundN);
    row("K", t.k, fit->se.k, estimation::kBoundK);
    if (fit->model != estimation::NoiseModelKind::kNK) {
      row("T_B", t.t_b, fit->se.t_b, estimation::kBoundTB);
      row("Q_B", t.q_b, fit->se.q_b, estimation::kBoundQB);
    }
    if (fit->model == estimation::NoiseModelKind::kNKGMR) row("R", t.r, fit->se.r, estimation::kBoundR);
    std::snprintf(line, sizeof line, "  chi2 %.4g on %d dof (reduced %.4g; misfit above %.4g)\n", fit->chi2, fit->dof,
                  fit->reduced_chi2, fit->misfit_threshold);
    out << line;
    if (!fit->at_bound.empty()) {
      out << "  at a bound (no standard error):";
      for (const auto& name : fit->at_bound) out << " " << name;
      out << "\n";
    }
    if (!fit->candidates.empty()) {
      out << "  candidates (AICc with " << ShortNumber(fit->effective_points) << " effective tau points for the chosen):\n";
      for (const auto& c : fit->candidates) {
        std::snprintf(line, sizeof line, "    %-6s AICc %10.4g  reduced chi2 %9.4g on %2d dof%s%s\n",
                      estimation::NoiseModelName(c.model).c_str(), c.aicc, c.reduced_chi2, c.dof,
                      c.misfit ? "  misfit" : "", c.model == fit->model ? "  <- chosen" : "");
        out << line;
      }
    }
    if (fit->misfit) out << "warning: " << estimation::NoiseFitWarning(*fit) << "\n";
  }
  out << "IEEE 952 slope read-outs:";
  auto readout = [&](const char* name, const estimation::SlopeReadout& s) {
    if (s.found) {
      std::snprintf(line, sizeof line, " %s %.6e (read at tau %.4g s);", name, s.value, s.tau);
    } else {
      std::snprintf(line, sizeof line, " %s not found;", name);
    }
    out << line;
  };
  readout("N", slopes.n);
  readout("K", slopes.k);
  readout("B", slopes.b);
  out << "\n";
  return 0;
}

}  // namespace vodoe::cli
