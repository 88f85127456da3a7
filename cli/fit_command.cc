// `vodoe fit MANIFEST --out SCENARIO.yaml [--generator spectral|terms] [--split FACTOR]
// [--select p<0.05|topK] [--format table|json]`: the loop from real logs to the simulator.
//
// --generator spectral (the default): per logged condition (cell) the pooled PSD of the VO error
// per axis and the spread of its level between the cell's trials (doe/spectral_scenario.h) — the
// generator that reproduces real VIO errors, whose Allan deviations rise at short τ and turn over
// at a few seconds, which the noise terms cannot describe (issue 21); `vodoe check MANIFEST
// SCENARIO.yaml` measures how well. --generator terms: the thesis' route below. The logged campaign of the
// manifest is analysed as `vodoe analyze` analyses it (doe/logged_campaign.h: per flight the
// VO error, its Allan variance and noise-term fit per axis), then every noise coefficient of the
// analysis' model on every axis is modelled over the flights as the thesis did (chapter 4:
// ANOVA of the main effects, the terms the rule selects, least squares in natural units, one
// model per level of --split), and a scenario is written whose error_model.noise.source: models
// reproduces them, with the campaign's factors and design (doe/noise_term_models.h); `vodoe run
// SCENARIO.yaml` then simulates campaigns with that noise.
//
// Output: one line per model — coefficient, axis, split level, the selected terms, the
// coefficients with their standard errors, R² — and the path written. JSON:
// {"manifest","scenario","split","models":[{"coefficient","axis","split_level","terms":[…],
//  "coefficients":[{"name","estimate","std_error","p"}],"r_squared","residual_sd","df_residual"}],
//  "misfits": number of flight axes whose noise model did not describe the data}.
#include <cmath>
#include <filesystem>
#include <map>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "cli/commands.h"
#include "cli/options.h"
#include "cli/output_checks.h"
#include "doe/logged_campaign.h"
#include "doe/manifest.h"
#include "doe/noise_term_models.h"
#include "doe/predictive_check.h"
#include "doe/spectral_scenario.h"
#include "results/atomic_file.h"

namespace po = boost::program_options;

namespace vodoe::cli {
namespace {

nlohmann::ordered_json Finite(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

void WriteText(const std::string& path, const std::string& text) {
  results::WriteFileAtomically(path, text, "the fitted scenario");
}

}  // namespace

int RunFitCommand(const std::vector<std::string>& args, std::ostream& out) {
  po::options_description desc(
      "vodoe fit MANIFEST --out SCENARIO.yaml [options]\n"
      "Analyses a logged campaign as vodoe analyze does, models every noise term per axis over the flights "
      "(ANOVA-driven terms, least squares in natural units, split by a factor) and writes a scenario whose "
      "error model reproduces them");
  desc.add_options()("manifest", po::value<std::string>()->required(), "campaign manifest (YAML), as for vodoe analyze")(
      "out", po::value<std::string>()->required(), "the scenario file to write")(
      "generator", po::value<std::string>()->default_value("spectral"),
      "spectral (per-cell PSD and flight-to-flight spread: reproduces the logged errors) or terms (the thesis' "
      "per-factor models of the noise terms)")(
      "split", po::value<std::string>(), "a two-level factor to model separately by level (the thesis' yaw following)")(
      "select", po::value<std::string>()->default_value("p<0.05"),
      "term selection: p<ALPHA (terms with p < ALPHA in the ANOVA of the main effects) or topK (the K largest F)");
  const std::vector<std::string> formats = {"table", "json"};
  AddFormatOption(desc, formats);
  po::variables_map vm;
  if (!ParseCommandLine(args, desc, {"manifest"}, vm, out)) return 0;
  const OutputFormat format = ParseFormat(vm, formats);
  const auto rule = ParseSelectionRule(vm["select"].as<std::string>());
  if (!rule) throw UsageError("--select needs a rule, p<ALPHA or topK");

  // Before the analysis: --out must not be the manifest or one of the logs it names.
  const std::string out_path = vm["out"].as<std::string>();
  RefuseOutputOverInputs("--out", out_path, {{"manifest", vm["manifest"].as<std::string>()}});
  const doe::Manifest manifest = doe::LoadManifestFile(vm["manifest"].as<std::string>());
  RefuseOutputOverInputs("--out", out_path, ManifestInputs(manifest, vm["manifest"].as<std::string>()));
  // Models over the factors need factors that vary; trials of one condition have none to model.
  if (!doe::HasDesign(manifest)) {
    throw std::runtime_error("The noise-term models are fitted over the campaign's factors, but " + manifest.source +
                             " has no factor with two or more levels (trials of one condition); list the factors and "
                             "each flight's levels, or use vodoe analyze for the per-flight and pooled figures.");
  }
  const std::string generator = vm["generator"].as<std::string>();
  if (generator != "spectral" && generator != "terms") {
    throw UsageError("--generator must be spectral or terms, found '" + generator + "'");
  }
  if (generator == "spectral" && (vm.count("split") || !vm["select"].defaulted())) {
    throw UsageError("--split and --select choose the noise-term models: they need --generator terms");
  }
  const doe::LoggedCampaign campaign = doe::AnalyzeLoggedCampaignDetailed(manifest);
  if (generator == "spectral") {
    const doe::SpectralScenario fitted = doe::FitSpectralScenario(manifest, campaign, doe::AllFlights(campaign));
    WriteText(out_path, fitted.yaml);
    if (format == OutputFormat::kJson) {
      nlohmann::ordered_json cells = nlohmann::ordered_json::array();
      for (const doe::SpectralCell& c : fitted.cells) {
        cells.push_back({{"levels", c.levels},
                         {"flights", c.logged_flights},
                         {"duration", c.logged_duration},
                         {"rate", c.logged_rate},
                         {"frequencies", c.model.frequencies.size()},
                         {"flight_to_flight", {{"frequencies", c.model.variation_frequencies},
                                               {"sd", {{"x", c.model.variation_sd[0]}, {"y", c.model.variation_sd[1]},
                                                       {"z", c.model.variation_sd[2]}}}}}});
      }
      out << nlohmann::ordered_json{{"manifest", manifest.name}, {"scenario", out_path}, {"generator", "spectral"},
                                    {"duration", fitted.duration}, {"rate", fitted.rate}, {"laps", fitted.laps},
                                    {"cells", cells}}
                 .dump(2)
          << "\n";
      return 0;
    }
    out << "vodoe fit: " << manifest.name << ", " << campaign.flights.size()
        << " logged flights, spectral error model per cell (pooled PSD per axis, flight-to-flight spread)\n";
    for (const doe::SpectralCell& c : fitted.cells) {
      std::string levels;
      for (const auto& [name, level] : c.levels) levels += (levels.empty() ? "" : ", ") + name + "=" + level;
      out << "  " << std::left << std::setw(28) << levels << std::right << c.logged_flights << " flights, "
          << std::setprecision(4) << c.logged_duration << " s at " << c.logged_rate << " Hz, "
          << c.model.frequencies.size() << " PSD bins, flight-to-flight log-amplitude sd (x, y, z at τ short…long)";
      for (int a = 0; a < 3; ++a) {
        out << (a ? "; " : " ");
        const std::vector<double>& sd = c.model.variation_sd[static_cast<std::size_t>(a)];
        for (std::size_t i = sd.size(); i-- > 0;) out << std::setprecision(2) << sd[i] << (i ? " " : "");
      }
      out << "\n";
    }
    out << "wrote " << out_path << " (error_model.components: [spectral]; vodoe run " << out_path
        << " simulates it, vodoe check " << vm["manifest"].as<std::string>() << " " << out_path << " checks it)\n";
    return 0;
  }
  // One model family for every flight: with analysis.noise_model auto each axis keeps the model
  // of smallest AICc, and averaging coefficients over flights fitted with different models —
  // a missing term counted as 0 — would give a hybrid no flight has (T_B with Q_B = 0). The
  // family chosen most often is refitted on every flight (ties: the smaller model).
  std::string refit_note;
  doe::LoggedCampaign refitted;
  const doe::LoggedCampaign* terms_campaign = &campaign;
  if (manifest.analysis.noise_model == estimation::NoiseModelKind::kAuto) {
    std::map<estimation::NoiseModelKind, int> chosen;
    for (const doe::FlightResult& f : campaign.results.flights) {
      for (const doe::AxisNoiseResult& a : f.noise) ++chosen[a.model];
    }
    estimation::NoiseModelKind family = estimation::NoiseModelKind::kNK;
    int most = -1;
    std::string counts;
    for (const auto& [kind, count] : chosen) {  // map order nk < nkgm < nkgmr: ties keep the smaller
      counts += (counts.empty() ? "" : ", ") + estimation::NoiseModelName(kind) + " on " + std::to_string(count);
      if (count > most) {
        most = count;
        family = kind;
      }
    }
    doe::Manifest one_family = manifest;
    one_family.analysis.noise_model = family;
    refitted = doe::AnalyzeLoggedCampaignDetailed(one_family);
    terms_campaign = &refitted;
    refit_note = "noise model auto chose " + counts + " axes: every flight refitted with " +
                 estimation::NoiseModelName(family) + ", so that each coefficient is modelled over one model's terms";
  }
  doe::NoiseTermModelOptions options;
  options.rule = *rule;
  if (vm.count("split")) options.split_by = vm["split"].as<std::string>();
  const doe::NoiseTermModels models = doe::FitNoiseTermModels(terms_campaign->results, options);
  const std::string path = vm["out"].as<std::string>();
  WriteText(path, doe::FittedScenarioYaml(manifest, *terms_campaign, models));
  int misfits = 0;
  for (const doe::FlightResult& f : terms_campaign->results.flights) {
    for (const doe::AxisNoiseResult& a : f.noise) misfits += a.misfit ? 1 : 0;
  }

  if (format == OutputFormat::kJson) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const doe::CoefficientModelFit& m : models.fits) {
      nlohmann::ordered_json coefficients = nlohmann::ordered_json::array();
      for (const estimation::Coefficient& c : m.model.fit.coefficients) {
        coefficients.push_back({{"name", c.name}, {"estimate", c.estimate}, {"std_error", Finite(c.std_error)}, {"p", Finite(c.p)}});
      }
      list.push_back({{"coefficient", m.coefficient},
                      {"axis", doe::kAxisNames[static_cast<std::size_t>(m.axis)]},
                      {"split_level", m.split_level},
                      {"terms", m.model.selection.names},
                      {"coefficients", coefficients},
                      {"r_squared", Finite(m.model.fit.r_squared)},
                      {"residual_sd", Finite(m.model.fit.residual_sd)},
                      {"df_residual", m.model.fit.df_residual}});
    }
    out << nlohmann::ordered_json{{"manifest", manifest.name},
                                  {"scenario", path},
                                  {"split", models.split_factor},
                                  {"refit", refit_note},
                                  {"models", list},
                                  {"misfits", misfits}}
               .dump(2)
        << "\n";
    return 0;
  }
  out << "vodoe fit: " << manifest.name << ", " << campaign.flights.size() << " logged flights, noise model "
      << estimation::NoiseModelName(manifest.analysis.noise_model) << ", terms selected by ANOVA ("
      << vm["select"].as<std::string>() << ")" << (models.split_factor.empty() ? "" : ", split by " + models.split_factor)
      << "\n";
  for (const doe::CoefficientModelFit& m : models.fits) {
    std::ostringstream line;
    line << "  " << std::left << std::setw(4) << m.coefficient << doe::kAxisNames[static_cast<std::size_t>(m.axis)];
    if (!m.split_level.empty()) line << "  " << models.split_factor << "=" << m.split_level;
    line << "  " << m.coefficient << " =";
    for (const estimation::Coefficient& c : m.model.fit.coefficients) {
      line << std::setprecision(4) << " " << (c.name == "(Intercept)" ? "" : "+ ") << c.estimate << " (± " << c.std_error
           << ")" << (c.name == "(Intercept)" ? "" : "·" + c.name);
    }
    // An intercept-only model explains nothing by construction (R² is 0 up to round-off) and a
    // response that is the same on every flight (a term at its bound throughout) has no R².
    const double r2 = m.model.fit.r_squared;
    if (!std::isfinite(r2)) {
      line << "  R² - (the same value on every flight)";
    } else {
      line << "  R² " << std::setprecision(3) << (std::abs(r2) < 1e-9 ? 0.0 : r2);
    }
    out << line.str() << "\n";
  }
  if (!refit_note.empty()) out << "note: " << refit_note << "\n";
  if (misfits > 0) {
    out << "warning: on " << misfits << " flight axes the noise model does not describe the data (vodoe analyze lists "
           "them); the models above are fitted to those terms all the same\n";
  }
  out << "wrote " << path << " (error_model.noise.source: models; vodoe run " << path << " simulates it)\n";
  return 0;
}

}  // namespace vodoe::cli
