// `vodoe power [SCENARIO] [--replicates 1,2,3,4] [--campaigns M] [--target 0.8] [--threads N]
// [--responses N_x,...] [--out DIR] [--format table|json]`: the power study of doe/power_study.h
// — before a campaign is flown, per response of the campaign analysis and per ANOVA source, the
// Monte Carlo power (M simulated campaigns per replicate count, with its Wilson 95 % interval) and
// the analytic noncentral-F power from the pilot's cell means and within-cell variance, whether
// the source has a true effect in the generator's truth (the noise terms; for a source without
// one the power is the type-I error rate), and the replicates per cell needed for the target.
//
// Writes DIR/power.csv (one row per response × source × replicate count), DIR/power.json (the
// JSON printed by --format json) and, when gnuplot is found, DIR/power_curves.png: power against
// replicates for up to four responses (N_x, N_y, N_z, e_max when studied), Monte Carlo points with
// their intervals and the analytic power as lines, one colour per source.
//
// JSON: {"scenario","seed","alpha","target","campaigns","replicates":[…],"models":[…],
//  "error_df":[…],"pilot_replicates","flights","seconds","responses":[{"response","truth_known",
//  "error","pilot":{"values","missing","sigma2","sigma2_df","cell_variance_ratio","lambda_error",
//  "cell_means":[…],"true_values":[…]},"sources":[{"source","true_effect","true_ss_share",
//  "needed":{"mc","analytic","analytic_true"},"points":[{"replicates","in_model","note","df1",
//  "df2","analysed","rejected","mc_power","mc_low","mc_high","lambda","power","lambda_true",
//  "power_true","null_check"}]}]}],"any_null_significant":[{"replicates","analysed","rejected",
//  "rate","low","high"}],"paths":{"csv","json","figure"}}; unknown numbers are null; a needed count
// of 0 means the target is not reached (within the list, or up to r = 64 analytically).
// null_check (null unless the source has no true effect): {"flagged","cause","calibration":
//  {"analysed","rejected","rate","low","high"},"artefact":{"df","contrast","true_contrast","se","z",
//  "p"},"explanation"} — doe/null_source_checks.h: the rejection rate on cell-centred data (the
//  test's calibration) and the fitted-mean contrast against the truth (the estimator's artefact).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "cli/commands.h"
#include "cli/null_check_json.h"
#include "cli/options.h"
#include "cli/output_checks.h"
#include "cli/threads_option.h"
#include "cli/progress_line.h"
#include "doe/anova_test_caveat.h"
#include "doe/campaign_checks.h"
#include "doe/power_study.h"
#include "doe/resource_limits.h"
#include "doe/scenario.h"
#include "results/atomic_file.h"
#include "results/gnuplot_figure.h"
#include "results/power_report.h"

namespace po = boost::program_options;

namespace vodoe::cli {
namespace {

std::vector<std::string> SplitList(const std::string& text) {
  std::vector<std::string> items;
  std::string item;
  std::istringstream in(text);
  while (std::getline(in, item, ',')) {
    const auto b = item.find_first_not_of(" \t"), e = item.find_last_not_of(" \t");
    if (b != std::string::npos) items.push_back(item.substr(b, e - b + 1));
  }
  return items;
}

std::vector<int> ParseReplicates(const std::string& text) {
  std::vector<int> out;
  for (const std::string& item : SplitList(text)) {
    if (item.size() > 6 || item.find_first_not_of("0123456789") != std::string::npos || std::stoi(item) < 1) {
      throw UsageError("--replicates '" + text + "' is not a comma-separated list of counts >= 1, e.g. --replicates 1,2,3,4");
    }
    out.push_back(std::stoi(item));
  }
  if (out.empty()) throw UsageError("--replicates is empty; give counts such as --replicates 1,2,3,4");
  return out;
}

nlohmann::ordered_json Number(double x) { return std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json(nullptr); }

std::string Fixed(double x, int digits) {
  if (!std::isfinite(x)) return "-";
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << x;
  return s.str();
}

std::string Csv(double x) {
  if (!std::isfinite(x)) return "";
  std::ostringstream s;
  s << std::setprecision(17) << x;
  return s.str();
}

std::string CsvText(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string q = "\"";
  for (char c : text) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string Needed(int r) { return r > 0 ? std::to_string(r) : ">"; }

nlohmann::ordered_json AnyNullJson(const doe::PowerStudy& study) {
  nlohmann::ordered_json any = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < study.any_null.size(); ++i) {
    const doe::RejectionCount& c = study.any_null[i];
    const doe::Interval w = doe::WilsonInterval(c.rejected, c.analysed);
    any.push_back({{"replicates", study.replicates[i]}, {"analysed", c.analysed}, {"rejected", c.rejected},
                   {"rate", Number(c.analysed ? static_cast<double>(c.rejected) / c.analysed : std::nan(""))},
                   {"low", Number(w.low)}, {"high", Number(w.high)}});
  }
  return any;
}

nlohmann::ordered_json StudyJson(const doe::PowerStudy& study, std::uint64_t seed, double seconds) {
  nlohmann::ordered_json j;
  j["scenario"] = study.scenario;
  j["seed"] = seed;
  j["alpha"] = study.alpha;
  j["target"] = study.target;
  j["campaigns"] = study.campaigns;
  j["replicates"] = study.replicates;
  j["models"] = study.models;
  j["error_df"] = study.error_df;
  j["pilot_replicates"] = study.pilot_replicates;
  j["flights"] = study.flights;
  j["seconds"] = seconds;
  nlohmann::ordered_json responses = nlohmann::ordered_json::array();
  for (const doe::ResponsePower& r : study.responses) {
    nlohmann::ordered_json means = nlohmann::ordered_json::array(), truth = nlohmann::ordered_json::array();
    for (double m : r.cell_means) means.push_back(Number(m));
    for (double t : r.true_values) truth.push_back(Number(t));
    nlohmann::ordered_json sources = nlohmann::ordered_json::array();
    for (const doe::SourcePower& s : r.sources) {
      nlohmann::ordered_json points = nlohmann::ordered_json::array();
      for (const doe::PowerPoint& p : s.points) {
        points.push_back({{"replicates", p.replicates}, {"in_model", p.in_model}, {"note", p.note},
                          {"df1", Number(p.df1)}, {"df2", Number(p.df2)}, {"analysed", p.analysed},
                          {"rejected", p.rejected}, {"mc_power", Number(p.mc_power)}, {"mc_low", Number(p.mc_low)},
                          {"mc_high", Number(p.mc_high)}, {"lambda", Number(p.lambda)}, {"power", Number(p.power)},
                          {"lambda_true", Number(p.lambda_true)}, {"power_true", Number(p.power_true)},
                          {"null_check", NullCheckJson(p.null_check)}});
      }
      sources.push_back({{"source", s.source},
                         {"true_effect", doe::TrueEffectName(s.truth)},
                         {"true_ss_share", Number(s.true_ss_share)},
                         {"needed", {{"mc", s.mc_needed}, {"analytic", s.analytic_needed}, {"analytic_true", s.analytic_true_needed}}},
                         {"points", points}});
    }
    responses.push_back({{"response", r.response},
                         {"truth_known", r.truth_known},
                         {"error", r.error},
                         {"pilot", {{"values", r.pilot_values}, {"missing", r.pilot_missing}, {"sigma2", Number(r.sigma2)},
                                    {"sigma2_df", r.sigma2_df}, {"cell_variance_ratio", Number(r.cell_variance_ratio)},
                                    {"lambda_error", Number(r.lambda_error)}, {"cell_means", means}, {"true_values", truth}}},
                         {"sources", sources}});
  }
  j["responses"] = responses;
  j["any_null_significant"] = AnyNullJson(study);
  return j;
}

void WriteCsv(const doe::PowerStudy& study, const std::string& path) {
  {
    std::ostringstream out;
    out << "response,source,true_effect,true_ss_share,replicates,model,df1,df2,analysed,rejected,mc_power,mc_low,"
           "mc_high,lambda,power,lambda_true,power_true,mc_needed,analytic_needed,analytic_true_needed,note"
        << NullCheckCsvHeader() << "\n";
    for (const doe::ResponsePower& r : study.responses) {
      for (const doe::SourcePower& s : r.sources) {
        for (std::size_t i = 0; i < s.points.size(); ++i) {
          const doe::PowerPoint& p = s.points[i];
          out << r.response << "," << CsvText(s.source) << "," << doe::TrueEffectName(s.truth) << ","
              << Csv(s.true_ss_share) << "," << p.replicates << "," << study.models[i] << "," << Csv(p.df1) << ","
              << Csv(p.df2) << "," << p.analysed << "," << p.rejected << "," << Csv(p.mc_power) << ","
              << Csv(p.mc_low) << "," << Csv(p.mc_high) << "," << Csv(p.lambda) << "," << Csv(p.power) << ","
              << Csv(p.lambda_true) << "," << Csv(p.power_true) << "," << s.mc_needed << "," << s.analytic_needed
              << "," << s.analytic_true_needed << "," << CsvText(p.note.empty() ? r.error : p.note)
              << NullCheckCsv(p.null_check) << "\n";
        }
      }
    }
    results::WriteFileAtomically(path, out.str(), "the power table");
  }
}

void WriteText(const std::string& path, const std::string& text) {
  results::WriteFileAtomically(path, text, "the power study");
}

// The test of the study's ANOVAs, in words (the table's and the page's first line).
std::string TestDescription(const doe::Scenario& scenario) {
  static const char* const kTypes[] = {"", "I", "II", "III"};
  const doe::AnalysisSpec::Anova& a = scenario.analysis.anova;
  const std::string ss = std::string(", Type ") + kTypes[a.sstype] + " sums of squares";
  switch (a.test) {
    case doe::AnovaTest::kPermutation:
      return "Freedman-Lane permutation tests (" + std::to_string(a.permutations) + " permutations)" + ss;
    case doe::AnovaTest::kTobit:
      return "Tobit (left-censored at 0) likelihood-ratio tests on the F scale" + ss;
    case doe::AnovaTest::kWild:
      return "heteroscedasticity-consistent (" + estimation::HcTypeName(a.hc) + ") Wald tests, wild restricted bootstrap (" +
             std::to_string(a.bootstrap) + " " + doe::WildAuxiliaryName(a.auxiliary) + " draws)" + ss;
    case doe::AnovaTest::kF: break;
  }
  return std::string(a.weights == doe::AnovaWeights::kFitSe ? "weighted (w = 1/SE^2 of the fits) F tests" : "F tests") + ss;
}

// power_curves.png: the key responses (N_x, N_y, N_z, e_max when studied, else the first four).
std::string DrawCurves(const doe::PowerStudy& study, const std::string& png) {
  std::vector<const doe::ResponsePower*> shown;
  for (const char* key : {"N_x", "N_y", "N_z", "e_max"}) {
    for (const doe::ResponsePower& r : study.responses) {
      if (r.response == key) shown.push_back(&r);
    }
  }
  for (const doe::ResponsePower& r : study.responses) {
    if (shown.size() >= 4) break;
    if (std::find(shown.begin(), shown.end(), &r) == shown.end()) shown.push_back(&r);
  }
  return results::DrawPowerCurves(study, shown, png, "gnuplot");
}

}  // namespace

int RunPowerCommand(const std::vector<std::string>& args, std::ostream& out) {
  po::options_description desc(
      "vodoe power [SCENARIO] [options]\n"
      "Power of every ANOVA source of every response against the replicates per cell: Monte Carlo on the simulator "
      "(M campaigns per count) and analytic (noncentral F from the pilot), with the replicates needed for a target "
      "power (without SCENARIO, the embedded thesis campaign)");
  desc.add_options()("scenario", po::value<std::string>()->default_value(""), "scenario YAML file, or embedded:NAME")(
      "replicates", po::value<std::string>()->default_value("1,2,3,4"), "replicates per cell to study, e.g. 1,2,3,4 (default: the scenario's studies.power, else 1,2,3,4)")(
      "campaigns", po::value<int>()->default_value(100), "Monte Carlo campaigns M per replicate count")(
      "target", po::value<double>()->default_value(0.8), "power the needed replicates must reach, in (0, 1)")(
      "threads", po::value<int>()->default_value(0), "OpenMP threads over flights (0: all cores); no result depends on it")(
      "responses", po::value<std::string>(), "responses to study, e.g. N_x,N_y,e_max (default: all)")(
      "out", po::value<std::string>(), "output directory (default: vodoe-out/<scenario name>-power)");
  const std::vector<std::string> formats = {"table", "json"};
  AddFormatOption(desc, formats);
  po::variables_map vm;
  if (!ParseCommandLine(args, desc, {"scenario"}, vm, out)) return 0;
  const OutputFormat format = ParseFormat(vm, formats);

  // The scenario's studies.power settings, where it has them; an option given on the command
  // line overrides its key.
  const doe::Scenario scenario = doe::LoadScenario(ScenarioArgument(vm));
  // A test measured to reject true nulls above alpha on fitted noise terms is never used silently.
  if (const std::string caveat = doe::AnovaTestCaveat(scenario.analysis.anova); !caveat.empty()) {
    std::cerr << "vodoe power: warning: " << caveat << "\n";
  }
  doe::PowerStudyOptions options = scenario.studies.power.value_or(doe::PowerStudyOptions{});
  auto given = [&](const char* key) { return vm.count(key) && !vm[key].defaulted(); };
  if (given("replicates") || !scenario.studies.power) options.replicates = ParseReplicates(vm["replicates"].as<std::string>());
  if (given("campaigns") || !scenario.studies.power) options.campaigns = vm["campaigns"].as<int>();
  if (options.campaigns < 1) throw UsageError("--campaigns must be at least 1, not " + std::to_string(options.campaigns));
  if (given("target") || !scenario.studies.power) options.target = vm["target"].as<double>();
  if (!(options.target > 0.0 && options.target < 1.0)) {
    throw UsageError("--target must lie strictly between 0 and 1, not " + std::to_string(options.target));
  }
  options.threads = ThreadsOption(vm);
  if (vm.count("responses")) options.responses = SplitList(vm["responses"].as<std::string>());

  const std::string name = doe::DisplayName(scenario);
  namespace fs = std::filesystem;
  const fs::path dir = vm.count("out") ? fs::path(vm["out"].as<std::string>()) : fs::path("vodoe-out") / (doe::OutputFolderName(scenario) + "-power");
  // Bounded before anything exists: a billion campaigns used to end in std::bad_alloc at 4 GB.
  {
    const doe::ResourceLimits limits = doe::ScenarioLimits(scenario);
    doe::CheckFlightWork(scenario, doe::BuildScenarioDesign(scenario), limits);
    // An upper bound (flights shared between replicate counts counted once each): the exact
    // count, PowerStudyFlightCount, holds a set of every flight's key.
    double bound = 0.0;
    for (int r : std::set<int>(options.replicates.begin(), options.replicates.end())) {
      bound += static_cast<double>(options.campaigns) * static_cast<double>(doe::ReplicatedDesign(scenario, r).runs.size());
    }
    doe::CheckStudyFlights(bound, limits,
                           "--campaigns " + std::to_string(options.campaigns) +
                               " (or studies.power.campaigns) of each replicate count");
  }
  for (const char* written : {"power.csv", "power.json", "power_curves.png", "power.html"}) {
    RefuseOutputOverInputs("--out", (dir / written).string(), {{"scenario file", scenario.source}});
  }
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("Cannot create the output directory '" + dir.string() + "' (" + ec.message() + ").");

  const auto start = std::chrono::steady_clock::now();
  ProgressLine progress("flying", doe::PowerStudyFlightCount(scenario, options), "flights");
  doe::PowerStudy study = doe::RunPowerStudy(scenario, options, [&](const doe::FlightResult&) { progress.Advance(); });
  progress.Finish();
  study.scenario = name;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const std::string csv_path = (dir / "power.csv").string(), json_path = (dir / "power.json").string();
  const std::string png_path = (dir / "power_curves.png").string();
  WriteCsv(study, csv_path);
  nlohmann::ordered_json j = StudyJson(study, scenario.seed, seconds);
  j["test"] = doe::AnovaTestName(scenario.analysis.anova.test);
  j["weights"] = doe::AnovaWeightsName(scenario.analysis.anova.weights);
  if (scenario.analysis.anova.test == doe::AnovaTest::kWild) {
    j["hc"] = estimation::HcTypeName(scenario.analysis.anova.hc);
    j["auxiliary"] = doe::WildAuxiliaryName(scenario.analysis.anova.auxiliary);
    j["bootstrap"] = scenario.analysis.anova.bootstrap;
  }
  const std::string figure_error = DrawCurves(study, png_path);
  const std::string page = results::WritePowerReport(study, TestDescription(scenario), dir.string());
  j["paths"] = {{"csv", csv_path},
                {"json", json_path},
                {"figure", figure_error.empty() ? nlohmann::ordered_json(png_path) : nlohmann::ordered_json(nullptr)},
                {"page", page}};
  WriteText(json_path, j.dump(2) + "\n");

  if (format == OutputFormat::kJson) {
    out << j.dump(2) << "\n";
    return 0;
  }
  out << "vodoe power: " << name << ", seed " << scenario.seed << ", " << study.campaigns << " campaign"
      << (study.campaigns == 1 ? "" : "s") << " per replicate count, " << study.flights << " flights in "
      << Fixed(seconds, 1) << " s\n"
      << TestDescription(scenario) << " at alpha " << study.alpha << "; models:";
  for (std::size_t i = 0; i < study.replicates.size(); ++i) {
    out << " r=" << study.replicates[i] << " " << study.models[i] << " (error df " << study.error_df[i] << ")";
  }
  out << "\neach r: Monte Carlo power [Wilson 95 %] / analytic power (noncentral F, pilot = the r=" << study.pilot_replicates
      << " flights); needed: smallest r with power >= " << study.target
      << " (MC within the list / analytic / analytic with the true means; > = not reached)\n"
      << "true effect: the generator's truth gives the source a nonzero sum of squares (noise terms only); "
         "for 'no' the power is the type-I error rate\n\n";
  std::size_t width = 10;
  for (const doe::ResponsePower& r : study.responses) {
    for (const doe::SourcePower& s : r.sources) width = std::max(width, s.source.size());
  }
  out << std::left << std::setw(13) << "response" << std::setw(static_cast<int>(width) + 2) << "source" << std::setw(8)
      << "true";
  for (int r : study.replicates) out << std::setw(24) << ("r=" + std::to_string(r));
  out << "needed\n";
  for (const doe::ResponsePower& r : study.responses) {
    if (!r.error.empty()) out << "note: " << r.response << ": " << r.error << "\n";
    for (const doe::SourcePower& s : r.sources) {
      out << std::setw(13) << r.response << std::setw(static_cast<int>(width) + 2) << s.source << std::setw(8)
          << doe::TrueEffectName(s.truth);
      for (const doe::PowerPoint& p : s.points) {
        std::string cell = "-";
        if (p.in_model) {
          cell = Fixed(p.mc_power, 2) + " [" + Fixed(p.mc_low, 2) + "," + Fixed(p.mc_high, 2) + "] " + Fixed(p.power, 2);
        }
        out << std::setw(24) << cell;
      }
      out << Needed(s.mc_needed) << "/" << Needed(s.analytic_needed) << "/"
          << (r.true_values.empty() ? std::string("-") : Needed(s.analytic_true_needed)) << "\n";
    }
    for (const doe::SourcePower& s : r.sources) {
      for (const doe::PowerPoint& p : s.points) {
        if (p.null_check.computed && p.null_check.flagged) {
          out << "  flag r=" << p.replicates << ": " << p.null_check.explanation << "\n";
        }
      }
    }
    if (r.error.empty()) {
      out << "  " << r.response << " pilot: sigma^2 " << std::setprecision(4) << r.sigma2 << " (" << r.sigma2_df
          << " df), cell variance ratio " << Fixed(r.cell_variance_ratio, 1) << ", lack of fit lambda_E "
          << Fixed(r.lambda_error, 1) << (r.pilot_missing ? ", " + std::to_string(r.pilot_missing) + " values missing" : "")
          << "\n";
    }
  }
  out << "\nP(at least one null source significant in a campaign):";
  for (std::size_t i = 0; i < study.any_null.size(); ++i) {
    const doe::RejectionCount& c = study.any_null[i];
    const doe::Interval w = doe::WilsonInterval(c.rejected, c.analysed);
    out << " r=" << study.replicates[i] << " "
        << (c.analysed ? Fixed(static_cast<double>(c.rejected) / c.analysed, 2) + " [" + Fixed(w.low, 2) + "," + Fixed(w.high, 2) + "]"
                       : std::string("-"));
  }
  out << "\n";
  out << "\nwrote " << csv_path << ", " << json_path << ", " << page;
  if (figure_error.empty()) {
    out << " and " << png_path << "\n";
  } else {
    out << " (no figure: " << figure_error << ")\n";
  }
  return 0;
}

}  // namespace vodoe::cli
