// `vodoe plan [SCENARIO] [--campaigns M] [--target P] [--threads T] [--out DIR]
// [--format table|json]`: the planning study of doe/plan.h — the candidate designs of the
// scenario's studies.plan (without one: the default candidates, 2^4 with 1, 2, 3 replicates per
// cell and with three times the laps, for N_x and N_y) side by side: Monte Carlo and analytic power
// of each named source, type-I error of the null sources, bias/RMSE of the named fitted terms,
// flights and flight minutes, and the verdict — the cheapest candidate that reaches the target
// for every named source, or which source falls short and by how much.
//
// Writes DIR/plan.json (printed by --format json), DIR/plan.csv (one row per candidate ×
// response × source), DIR/report.html with DIR/figures/plan_power_cost.png.
//
// JSON: {"scenario","seed","alpha","target","campaigns","flights_flown","seconds","verdict",
//  "chosen" (the verdict's candidate name, null when none reaches the target),"candidates":[
//  {"name","flights","flight_minutes","replicates","anova_model","group","reaches_target",
//   "worst_source","worst_power","any_null_significant":{"analysed","rejected","rate","low","high"},
//   "sources":[{"response","source","named","truth","true_share","power","mc_se",
//   "mc_low","mc_high","analysed","rejected","analytic_power","analytic_power_true","note","null_check"}],
//   "terms":[{"response","flights","bias","rmse","rel_bias","rel_rmse"}]}],"paths":{…}};
// unknown numbers are null; truth is "yes", "no" or "unknown".
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "cli/commands.h"
#include "cli/null_check_json.h"
#include "cli/options.h"
#include "cli/output_checks.h"
#include "cli/progress_line.h"
#include "doe/campaign_checks.h"
#include "doe/plan.h"
#include "doe/resource_limits.h"
#include "doe/scenario.h"
#include "results/atomic_file.h"
#include "results/plan_report.h"

namespace po = boost::program_options;

namespace vodoe::cli {
namespace {

nlohmann::ordered_json Number(double x) {
  return std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json(nullptr);
}

std::string Csv(double x) {
  if (!std::isfinite(x)) return "";
  char b[64];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}

std::string CsvText(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string q = "\"";
  for (char c : text) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string Fixed(double x, int digits) {
  if (!std::isfinite(x)) return "-";
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << x;
  return s.str();
}

void WriteText(const std::string& path, const std::string& text) {
  results::WriteFileAtomically(path, text, "the plan");
}

nlohmann::ordered_json PlanJson(const doe::PlanStudy& plan, std::uint64_t seed, double seconds) {
  nlohmann::ordered_json j;
  j["scenario"] = plan.scenario;
  j["seed"] = seed;
  j["alpha"] = plan.alpha;
  j["target"] = plan.target;
  j["campaigns"] = plan.campaigns;
  j["flights_flown"] = plan.flights_flown;
  j["seconds"] = seconds;
  j["verdict"] = plan.verdict;
  j["chosen"] = plan.chosen >= 0 ? nlohmann::ordered_json(plan.candidates[static_cast<std::size_t>(plan.chosen)].name)
                                 : nlohmann::ordered_json(nullptr);
  nlohmann::ordered_json candidates = nlohmann::ordered_json::array();
  for (const doe::PlanCandidateResult& c : plan.candidates) {
    nlohmann::ordered_json sources = nlohmann::ordered_json::array(), terms = nlohmann::ordered_json::array();
    for (const doe::PlanSourceResult& s : c.sources) {
      sources.push_back({{"response", s.response}, {"source", s.source}, {"named", s.named},
                         {"truth", doe::TrueEffectName(s.truth)}, {"true_share", Number(s.true_share)}, {"power", Number(s.mc_power)}, {"mc_se", Number(s.mc_se)},
                         {"mc_low", Number(s.mc_low)}, {"mc_high", Number(s.mc_high)}, {"analysed", s.analysed},
                         {"rejected", s.rejected}, {"analytic_power", Number(s.analytic_power)},
                         {"analytic_power_true", Number(s.analytic_power_true)}, {"note", s.note},
                         {"null_check", NullCheckJson(s.null_check)}});
    }
    for (const doe::PlanTermResult& t : c.terms) {
      terms.push_back({{"response", t.response}, {"flights", t.flights}, {"bias", Number(t.bias)}, {"rmse", Number(t.rmse)},
                       {"rel_bias", Number(t.rel_bias)}, {"rel_rmse", Number(t.rel_rmse)}});
    }
    candidates.push_back({{"name", c.name}, {"flights", c.flights}, {"flight_minutes", Number(c.flight_minutes)},
                          {"replicates", c.replicates}, {"anova_model", c.anova_model}, {"group", c.group},
                          {"reaches_target", c.reaches_target}, {"worst_source", c.worst_source},
                          {"worst_power", Number(c.worst_power)},
                          {"any_null_significant", {{"analysed", c.any_null.analysed}, {"rejected", c.any_null.rejected},
                                                    {"rate", Number(c.any_null_rate)}, {"low", Number(c.any_null_low)},
                                                    {"high", Number(c.any_null_high)}}},
                          {"sources", sources}, {"terms", terms}});
  }
  j["candidates"] = candidates;
  return j;
}

std::string PlanCsv(const doe::PlanStudy& plan) {
  std::ostringstream out;
  out << "candidate,flights,flight_minutes,response,source,named,truth,power,mc_se,mc_low,mc_high,analysed,rejected,"
         "analytic_power,analytic_power_true,bias,rmse,rel_bias,rel_rmse"
      << NullCheckCsvHeader() << "\n";
  for (const doe::PlanCandidateResult& c : plan.candidates) {
    for (const doe::PlanSourceResult& s : c.sources) {
      const doe::PlanTermResult* term = nullptr;
      for (const doe::PlanTermResult& t : c.terms) {
        if (t.response == s.response) term = &t;
      }
      const double nan = std::nan("");
      out << CsvText(c.name) << "," << c.flights << "," << Csv(c.flight_minutes) << "," << s.response << ","
          << CsvText(s.source) << "," << (s.named ? 1 : 0) << "," << doe::TrueEffectName(s.truth) << "," << Csv(s.mc_power)
          << "," << Csv(s.mc_se) << "," << Csv(s.mc_low) << "," << Csv(s.mc_high) << "," << s.analysed << ","
          << s.rejected << "," << Csv(s.analytic_power) << "," << Csv(s.analytic_power_true) << ","
          << Csv(term ? term->bias : nan) << "," << Csv(term ? term->rmse : nan) << "," << Csv(term ? term->rel_bias : nan)
          << "," << Csv(term ? term->rel_rmse : nan) << NullCheckCsv(s.null_check) << "\n";
    }
  }
  return out.str();
}

}  // namespace

int RunPlanCommand(const std::vector<std::string>& args, std::ostream& out) {
  po::options_description desc(
      "vodoe plan [SCENARIO] [options]\n"
      "Candidate designs side by side — Monte Carlo and analytic power of the named sources, type-I error of the null "
      "sources, bias/RMSE of the fitted terms, flights and flight minutes — and the verdict: the cheapest candidate "
      "that reaches the target power (without SCENARIO, the thesis campaign against the default candidates)");
  desc.add_options()("scenario", po::value<std::string>()->default_value(""), "scenario YAML file, or embedded:NAME")(
      "campaigns", po::value<int>(), "Monte Carlo campaigns per candidate (default: studies.plan.campaigns, else 100)")(
      "target", po::value<double>(), "the power every named source must reach, in (0, 1) (default: studies.plan.target, else 0.8)")(
      "threads", po::value<int>()->default_value(0), "OpenMP threads over flights (0: all cores); no result depends on it")(
      "out", po::value<std::string>(), "output directory (default: vodoe-out/<scenario name>-plan)");
  const std::vector<std::string> formats = {"table", "json"};
  AddFormatOption(desc, formats);
  po::variables_map vm;
  if (!ParseCommandLine(args, desc, {"scenario"}, vm, out)) return 0;
  const OutputFormat format = ParseFormat(vm, formats);

  const doe::Scenario scenario = doe::LoadScenario(ScenarioArgument(vm));
  doe::PlanSpec spec = doe::ParsePlan(scenario);  // every candidate built and checked before any flight
  if (vm.count("campaigns")) spec.campaigns = vm["campaigns"].as<int>();
  if (spec.campaigns < 1) throw UsageError("--campaigns must be at least 1, not " + std::to_string(spec.campaigns));
  if (vm.count("target")) spec.target = vm["target"].as<double>();
  if (!(spec.target > 0.0 && spec.target < 1.0)) {
    throw UsageError("--target must lie strictly between 0 and 1, not " + std::to_string(spec.target));
  }
  spec.threads = vm["threads"].as<int>();
  if (spec.threads < 0) throw UsageError("--threads must be 0 (all cores) or more, not " + std::to_string(spec.threads));

  const std::string name = doe::DisplayName(scenario);
  namespace fs = std::filesystem;
  const fs::path dir = vm.count("out") ? fs::path(vm["out"].as<std::string>()) : fs::path("vodoe-out") / (doe::OutputFolderName(scenario) + "-plan");
  // Bounded before anything exists: a billion campaigns used to grow to 7.5 GB.
  {
    const doe::ResourceLimits limits = doe::ScenarioLimits(scenario);
    doe::CheckFlightWork(scenario, doe::BuildScenarioDesign(scenario), limits);
    // Each candidate flies its own flight: settings (flight.trajectory.laps: 1e9 in a candidate
    // hung the plan for hours), bounded as the base is.
    for (const doe::PlanCandidateSpec& c : spec.candidates) {
      try {
        doe::CheckFlightWork(c.scenario, c.design, doe::ScenarioLimits(c.scenario));
      } catch (const std::exception& e) {
        throw std::runtime_error("plan candidate " + c.name + ": " + e.what());
      }
    }
    double bound = 0.0;  // flights shared between candidates counted once each
    for (const doe::PlanCandidateSpec& c : spec.candidates) {
      bound += static_cast<double>(spec.campaigns) * static_cast<double>(c.design.runs.size());
    }
    doe::CheckStudyFlights(bound, limits,
                           "--campaigns " + std::to_string(spec.campaigns) +
                               " (or studies.plan.campaigns) of every candidate");
  }
  for (const char* written : {"plan.json", "plan.csv", "report.html"}) {
    RefuseOutputOverInputs("--out", (dir / written).string(), {{"scenario file", scenario.source}});
  }
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("Cannot create the output directory '" + dir.string() + "' (" + ec.message() + ").");

  const auto start = std::chrono::steady_clock::now();
  ProgressLine progress("flying", doe::PlanFlightCount(spec), "flights");
  const doe::PlanStudy plan = doe::RunPlanStudy(scenario, spec, [&](const doe::FlightResult&) { progress.Advance(); });
  progress.Finish();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const std::string json_path = (dir / "plan.json").string(), csv_path = (dir / "plan.csv").string();
  nlohmann::ordered_json j = PlanJson(plan, scenario.seed, seconds);
  const std::string report = results::WritePlanReport(plan, dir.string());
  j["paths"] = {{"json", json_path}, {"csv", csv_path}, {"report", report},
                {"figure", (dir / "figures" / "plan_power_cost.png").string()}};
  WriteText(csv_path, PlanCsv(plan));
  WriteText(json_path, j.dump(2) + "\n");
  if (format == OutputFormat::kJson) {
    out << j.dump(2) << "\n";
    return 0;
  }

  out << "vodoe plan: " << plan.scenario << ", " << plan.candidates.size() << " candidates, " << plan.campaigns
      << " campaigns each, " << plan.flights_flown << " flights in " << Fixed(seconds, 1) << " s; F tests at alpha "
      << plan.alpha << ", target power " << plan.target << "\n\n";
  std::size_t width = 9;
  for (const doe::PlanCandidateResult& c : plan.candidates) width = std::max(width, c.name.size());
  out << std::left << std::setw(static_cast<int>(width) + 2) << "candidate" << std::setw(9) << "flights" << std::setw(9)
      << "minutes" << "named sources: MC power [analytic]; null sources: type-I error\n";
  for (std::size_t i = 0; i < plan.candidates.size(); ++i) {
    const doe::PlanCandidateResult& c = plan.candidates[i];
    std::ostringstream named, null;
    for (const doe::PlanSourceResult& s : c.sources) {
      if (s.named) {
        named << (named.tellp() > 0 ? ", " : "") << s.response << ":" << s.source << " " << Fixed(s.mc_power, 2) << " ["
              << Fixed(s.analytic_power, 2) << "]";
      } else if (std::isfinite(s.mc_power) && s.mc_power > 0.0) {
        null << (null.tellp() > 0 ? ", " : "") << s.response << ":" << s.source << " " << Fixed(s.mc_power, 2);
      }
    }
    out << std::setw(static_cast<int>(width) + 2) << (c.name + (static_cast<int>(i) == plan.chosen ? " *" : ""))
        << std::setw(9) << c.flights << std::setw(9) << Fixed(c.flight_minutes, 1) << named.str()
        << (null.tellp() > 0 ? "; type-I: " + null.str() : std::string()) << "\n";
    if (std::isfinite(c.any_null_rate)) {
      out << std::setw(static_cast<int>(width) + 20) << "" << "P(at least one null source significant) "
          << Fixed(c.any_null_rate, 2) << " [" << Fixed(c.any_null_low, 2) << "," << Fixed(c.any_null_high, 2) << "]\n";
    }
    for (const doe::PlanSourceResult& s : c.sources) {
      if (s.null_check.computed && s.null_check.flagged) {
        out << std::setw(static_cast<int>(width) + 20) << "" << "flag: " << s.null_check.explanation << "\n";
      }
    }
    for (const doe::PlanTermResult& t : c.terms) {
      out << std::setw(static_cast<int>(width) + 20) << "" << t.response << " fit: rel. bias " << Fixed(t.rel_bias, 3)
          << ", rel. RMSE " << Fixed(t.rel_rmse, 3) << " (" << t.flights << " flights)\n";
    }
  }
  out << "\nverdict: " << plan.verdict << "\nwrote " << json_path << ", " << csv_path << " and " << report << "\n";
  return 0;
}

}  // namespace vodoe::cli
