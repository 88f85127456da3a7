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
//   "terms":[{"response","flights","bias","rmse","rel_bias","rel_rmse"}]}],
//  "search" (null unless no candidate reaches the target and the design search ran: the "search"
//  object below with its "verdict" and "chosen"),"search_error" (why the search could not run, or
//  null),"paths":{…}}; unknown numbers are null; truth is "yes", "no" or "unknown".
// When no candidate reaches the target, the design search (doe/plan_search_fallback.h; its settings
// from studies.plan.search, --no-search turns it off) runs and the verdict, the table, plan.json and
// the page show the cheapest design it found that does.
//
// `vodoe plan [SCENARIO] --search` (or a scenario with studies.plan.search): the design search of
// doe/design_search.h instead of the listed candidates — the cheapest design (unequal allocations,
// the fractions, flight variants, other factor levels) whose joint power reaches the target, verified by sequential
// Monte Carlo. Writes DIR/plan.json and DIR/report.html with DIR/figures/plan_search_front.png.
// JSON: {"scenario","seed","alpha","target","seconds","verdict","chosen" (null when none),
//  "search":{"pilot_flights_per_cell","screened","flights_flown","targets":[{"response","source"}],
//  "design_yaml","front":[DESIGN],"finalists":[DESIGN + {"campaigns","joint":COUNT,"decision",
//  "targets":[COUNT + {"response","source"}],"null_sources":[COUNT + {"response","source"}],
//  "any_null_significant":COUNT}]},"paths":{…}}; DESIGN = {"name","fraction","anova_model","flights",
//  "flight_minutes","cost","counts" (per cell of the full design — of the level set's full
//  factorial for a level-set design — standard order, first factor fastest),"analytic_power"
//  (per target),"analytic_joint_low","analytic_joint_high", "flight_variant" (with
//  studies.plan.search.flight_variants only), "level_set" (null: the scenario's levels) and
//  "levels" ({factor: [the labels of the levels it flies]}) (with studies.plan.search.levels
//  only)}; COUNT = {"analysed","rejected","rate", "low","high"}. With flight variants the
//  "search" object also holds "flight_variants": each variant's changes, pilot per cell and best
//  design against the scenario's flight's (cli/flight_variant_json.h), and the table a line per
//  variant.
//
// `vodoe plan SCENARIO --augment PILOT.h5 [--draws B] [--per-draw M] [--max-added N]`: the runs to
// add to a campaign already flown (the results file of `vodoe analyze` or `vodoe run`), with the
// pilot's uncertainty carried through by a parametric bootstrap (doe/pilot_augmentation.h,
// cli/plan_augment.h for its JSON). Writes DIR/plan.json and DIR/report.html with
// DIR/figures/plan_augment_assurance.png.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "cli/commands.h"
#include "cli/flight_variant_json.h"
#include "cli/null_check_json.h"
#include "cli/options.h"
#include "cli/output_checks.h"
#include "cli/plan_augment.h"
#include "cli/progress_line.h"
#include "doe/anova_test_caveat.h"
#include "doe/campaign_checks.h"
#include "doe/design.h"
#include "doe/design_search.h"
#include "doe/plan.h"
#include "doe/plan_search_fallback.h"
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

nlohmann::ordered_json CountJson(const doe::RejectionCount& c) {
  const doe::Interval w = doe::WilsonInterval(c.rejected, c.analysed);
  return {{"analysed", c.analysed}, {"rejected", c.rejected},
          {"rate", Number(c.analysed ? static_cast<double>(c.rejected) / c.analysed : std::nan(""))},
          {"low", Number(w.low)}, {"high", Number(w.high)}};
}

nlohmann::ordered_json SearchDesignJson(const doe::DesignSearch& s, const doe::SearchDesign& d) {
  nlohmann::ordered_json j = {{"name", d.name}, {"fraction", d.fraction}, {"anova_model", d.model}, {"flights", d.flights},
                              {"flight_minutes", Number(d.minutes)}, {"cost", Number(d.cost)}, {"counts", d.counts},
                              {"analytic_power", d.analytic}, {"analytic_joint_low", Number(d.joint_low)},
                              {"analytic_joint_high", Number(d.joint_high)}};
  // With studies.plan.search.flight_variants only: the flight variant the design flies.
  if (!d.variant_name.empty()) j["flight_variant"] = d.variant_name;
  // With studies.plan.search.levels only: the level set and the levels of every factor it flies.
  if (!s.level_pilots.empty()) {
    const doe::SearchPilot& p = d.level_set >= 0 ? s.level_pilots[static_cast<std::size_t>(d.level_set)] : s.pilot;
    j["level_set"] = d.level_set >= 0 ? nlohmann::ordered_json(d.levels_name) : nlohmann::ordered_json(nullptr);
    nlohmann::ordered_json levels = nlohmann::ordered_json::object();
    for (std::size_t f = 0; f < p.factors.size(); ++f) levels[p.factors[f]] = p.level_labels[f];
    j["levels"] = levels;
  }
  return j;
}

// The "search" object of plan.json: what the search screened, flew and verified.
nlohmann::ordered_json SearchSectionJson(const doe::DesignSearch& s) {
  nlohmann::ordered_json targets = nlohmann::ordered_json::array(), front = nlohmann::ordered_json::array(),
                         finalists = nlohmann::ordered_json::array();
  for (const doe::SearchTarget& t : s.targets) targets.push_back({{"response", t.response}, {"source", t.source}});
  for (const doe::SearchDesign& d : s.front) front.push_back(SearchDesignJson(s, d));
  for (const doe::SearchVerification& v : s.finalists) {
    nlohmann::ordered_json per_target = nlohmann::ordered_json::array(), nulls = nlohmann::ordered_json::array();
    for (std::size_t i = 0; i < v.targets.size() && i < s.targets.size(); ++i) {
      nlohmann::ordered_json c = CountJson(v.targets[i]);
      c["response"] = s.targets[i].response;
      c["source"] = s.targets[i].source;
      per_target.push_back(c);
    }
    for (std::size_t i = 0; i < v.nulls.size(); ++i) {
      nlohmann::ordered_json c = CountJson(v.nulls[i]);
      c["response"] = v.null_sources[i].response;
      c["source"] = v.null_sources[i].source;
      nulls.push_back(c);
    }
    nlohmann::ordered_json f = SearchDesignJson(s, v.design);
    f["campaigns"] = v.analysed;
    f["joint"] = CountJson({.analysed = v.analysed, .rejected = v.joint});
    f["decision"] = v.decision;
    f["targets"] = per_target;
    f["null_sources"] = nulls;
    f["any_null_significant"] = CountJson(v.any_null);
    finalists.push_back(f);
  }
  nlohmann::ordered_json j = {{"pilot_flights_per_cell", s.pilot_flights}, {"screened", s.screened},
                              {"flights_flown", s.flights_flown}, {"targets", targets}, {"design_yaml", s.design_yaml},
                              {"front", front}, {"finalists", finalists}};
  // With studies.plan.search.flight_variants only (cli/flight_variant_json.h).
  if (!s.variant_outcomes.empty()) j["flight_variants"] = FlightVariantsJson(s);
  return j;
}

nlohmann::ordered_json SearchChosen(const doe::DesignSearch& s) {
  return s.chosen >= 0 ? nlohmann::ordered_json(s.finalists[static_cast<std::size_t>(s.chosen)].design.name)
                       : nlohmann::ordered_json(nullptr);
}

nlohmann::ordered_json SearchJson(const doe::DesignSearch& s, std::uint64_t seed, double seconds) {
  nlohmann::ordered_json j;
  j["scenario"] = s.scenario;
  j["seed"] = seed;
  j["alpha"] = s.alpha;
  j["target"] = s.target;
  j["seconds"] = seconds;
  j["verdict"] = s.verdict;
  j["chosen"] = SearchChosen(s);
  j["search"] = SearchSectionJson(s);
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

// `vodoe plan --search`: the design search's plan.json, report.html and table.
int RunSearch(const doe::Scenario& scenario, const doe::PlanSpec& spec, const doe::DesignSearchSpec& search_spec,
              const std::filesystem::path& dir, OutputFormat format, std::chrono::steady_clock::time_point start,
              std::ostream& out) {
  // The verification adds flights as it goes: the line counts the pilot, then grows.
  ProgressLine progress("flying", doe::SearchPilotFlightCount(scenario, search_spec), "flights");
  const doe::DesignSearch s = doe::RunDesignSearch(scenario, spec, search_spec, [&](const doe::FlightResult&) { progress.Advance(); });
  progress.Finish();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::string json_path = (dir / "plan.json").string();
  nlohmann::ordered_json j = SearchJson(s, scenario.seed, seconds);
  const std::string report = results::WritePlanSearchReport(s, dir.string());
  j["paths"] = {{"json", json_path}, {"report", report}, {"figure", (dir / "figures" / "plan_search_front.png").string()}};
  WriteText(json_path, j.dump(2) + "\n");
  if (format == OutputFormat::kJson) {
    out << j.dump(2) << "\n";
    return 0;
  }
  out << "vodoe plan --search: " << s.scenario << ", " << s.screened << " designs screened, " << s.finalists.size()
      << " verified by Monte Carlo, " << s.flights_flown << " flights in " << Fixed(seconds, 1) << " s; F tests at alpha "
      << s.alpha << ", target joint power " << s.target << "\n\n";
  for (std::size_t i = 0; i < s.finalists.size(); ++i) {
    const doe::SearchVerification& v = s.finalists[i];
    out << (static_cast<int>(i) == s.chosen ? "* " : "  ") << v.design.name << ": " << v.design.flights << " flights, "
        << Fixed(v.design.minutes, 1) << " min, cost " << Fixed(v.design.cost, 1) << "; joint power " << Fixed(v.joint_rate, 2)
        << " [" << Fixed(v.joint_low, 2) << ", " << Fixed(v.joint_high, 2) << "] over " << v.analysed << " campaigns ("
        << v.decision << "; analytic " << Fixed(v.design.joint_low, 2) << "-" << Fixed(v.design.joint_high, 2)
        << "); P(any null significant) " << Fixed(v.any_null_rate, 2) << "\n";
  }
  if (!s.variant_outcomes.empty()) out << "\n" << FlightVariantsText(s);
  out << "\nverdict: " << s.verdict << "\n";
  if (!s.design_yaml.empty()) out << "\n" << s.design_yaml;
  out << "wrote " << json_path << " and " << report << "\n";
  return 0;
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
      "search", po::bool_switch(), "search the designs (unequal allocations, half fractions) for the cheapest whose joint power "
      "reaches the target, instead of ranking the listed candidates (also: studies.plan.search without candidates)")(
      "no-search", po::bool_switch(), "when no listed candidate reaches the target, do not run the design search for the "
      "cheapest design that does (by default it runs, with the settings of studies.plan.search)")(
      "augment", po::value<std::string>(), "the results file of a campaign already flown (vodoe analyze or vodoe run): "
      "recommend the runs to add so that the named sources become significant, with the pilot's uncertainty carried through")(
      "draws", po::value<int>()->default_value(400), "with --augment: truth draws of the pilot's parametric bootstrap")(
      "per-draw", po::value<int>()->default_value(25), "with --augment: campaigns of the added flights per truth draw")(
      "max-added", po::value<int>()->default_value(6), "with --augment: the most flights added to one cell")(
      "threads", po::value<int>()->default_value(0), "OpenMP threads over flights (0: all cores); no result depends on it")(
      "out", po::value<std::string>(), "output directory (default: vodoe-out/<scenario name>-plan)");
  const std::vector<std::string> formats = {"table", "json"};
  AddFormatOption(desc, formats);
  po::variables_map vm;
  if (!ParseCommandLine(args, desc, {"scenario"}, vm, out)) return 0;
  const OutputFormat format = ParseFormat(vm, formats);

  const doe::Scenario scenario = doe::LoadScenario(ScenarioArgument(vm));
  // A test measured to reject true nulls above alpha on fitted noise terms is never used silently.
  if (const std::string caveat = doe::AnovaTestCaveat(scenario.analysis.anova); !caveat.empty()) {
    std::cerr << "vodoe plan: warning: " << caveat << "\n";
  }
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
  if (vm.count("augment")) {
    if (vm["search"].as<bool>() || vm["no-search"].as<bool>() || vm.count("campaigns")) {
      throw UsageError("--augment plans the runs to add to a flown pilot; it takes neither --search, --no-search nor --campaigns");
    }
    AugmentOptions augment;
    augment.pilot = vm["augment"].as<std::string>();
    augment.draws = vm["draws"].as<int>();
    augment.campaigns_per_draw = vm["per-draw"].as<int>();
    augment.max_added = vm["max-added"].as<int>();
    augment.threads = spec.threads;
    if (augment.draws < 2 || augment.draws > 100000) throw UsageError("--draws must be from 2 to 100000, not " + std::to_string(augment.draws));
    if (augment.campaigns_per_draw < 1 || augment.campaigns_per_draw > 10000) {
      throw UsageError("--per-draw must be from 1 to 10000, not " + std::to_string(augment.campaigns_per_draw));
    }
    if (augment.max_added < 1 || augment.max_added > 64) {
      throw UsageError("--max-added must be from 1 to 64, not " + std::to_string(augment.max_added));
    }
    namespace fs = std::filesystem;
    const fs::path dir = vm.count("out") ? fs::path(vm["out"].as<std::string>()) : fs::path("vodoe-out") / (doe::OutputFolderName(scenario) + "-plan");
    for (const char* written : {"plan.json", "report.html"}) {
      RefuseOutputOverInputs("--out", (dir / written).string(), {{"scenario file", scenario.source}, {"pilot", augment.pilot}});
    }
    return RunPlanAugment(scenario, spec, augment, dir, format, out);
  }
  for (const char* option : {"draws", "per-draw", "max-added"}) {
    if (!vm[option].defaulted()) throw UsageError(std::string("--") + option + " applies to --augment only");
  }
  // studies.plan.search beside listed candidates: the candidates first, the search when none reaches.
  const bool search = vm["search"].as<bool>() || (doe::HasDesignSearch(scenario) && !spec.candidates_listed);
  const bool fallback = !search && !vm["no-search"].as<bool>();
  if (search && vm["no-search"].as<bool>()) throw UsageError("--search and --no-search exclude each other");
  if (search && vm.count("campaigns")) {
    throw UsageError("--campaigns sets the campaigns of listed candidates; the search adds campaigns until its Wilson "
                     "interval decides (studies.plan.search.batch and max_campaigns)");
  }
  doe::DesignSearchSpec search_spec;
  if (search || fallback) search_spec = doe::ParseDesignSearch(scenario);
  search_spec.threads = spec.threads;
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
    // Each flight variant of the search flies its settings over the full design (its pilot),
    // bounded as the base is, a too-long flight named at the variant's key.
    for (std::size_t v = 1; v < search_spec.variants.size(); ++v) {
      const doe::FlightVariant& fv = search_spec.variants[v];
      doe::CheckFlightWork(fv.scenario, doe::BuildDesign(fv.scenario.factors, doe::DesignSpec{}, fv.scenario.seed), limits,
                           {.sections = {fv.key, "flight"}, .cells = fv.own_cells ? fv.key + ".cells" : "flight.cells"});
    }
    double bound = 0.0;  // flights shared between candidates counted once each
    for (const doe::PlanCandidateSpec& c : spec.candidates) {
      bound += static_cast<double>(spec.campaigns) * static_cast<double>(c.design.runs.size());
    }
    // The search: the pilot, and at most max_campaigns campaigns of the largest cells of the space.
    const double search_bound =
        static_cast<double>(doe::SearchPilotFlightCount(scenario, search_spec)) +
        static_cast<double>(search_spec.max_campaigns) * std::ldexp(1.0, static_cast<int>(scenario.factors.size())) *
            search_spec.max_replicates;
    if (search) bound = search_bound;
    const std::string candidates = "--campaigns " + std::to_string(spec.campaigns) + " (or studies.plan.campaigns) of every candidate";
    doe::CheckStudyFlights(bound, limits, search ? std::string("studies.plan.search (its pilot and max_campaigns)") : candidates);
    // The candidates fit: then with the search that runs when none of them reaches the target.
    if (fallback) {
      doe::CheckStudyFlights(bound + search_bound, limits,
                             candidates + " and the design search run when none reaches the target (studies.plan.search, "
                                          "or --no-search)");
    }
  }
  for (const char* written : {"plan.json", "plan.csv", "report.html"}) {
    RefuseOutputOverInputs("--out", (dir / written).string(), {{"scenario file", scenario.source}});
  }
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("Cannot create the output directory '" + dir.string() + "' (" + ec.message() + ").");

  const auto start = std::chrono::steady_clock::now();
  if (search) return RunSearch(scenario, spec, search_spec, dir, format, start, out);
  ProgressLine progress("flying", doe::PlanFlightCount(spec), "flights");
  doe::PlanStudy plan = doe::RunPlanStudy(scenario, spec, [&](const doe::FlightResult&) { progress.Advance(); });
  progress.Finish();
  if (fallback && plan.chosen < 0) {
    ProgressLine searching("searching", doe::SearchPilotFlightCount(scenario, search_spec), "flights");
    doe::SearchWhenNoCandidateReaches(scenario, spec, search_spec, plan, [&](const doe::FlightResult&) { searching.Advance(); });
    searching.Finish();
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const std::string json_path = (dir / "plan.json").string(), csv_path = (dir / "plan.csv").string();
  nlohmann::ordered_json j = PlanJson(plan, scenario.seed, seconds);
  if (plan.search) {
    j["search"] = SearchSectionJson(*plan.search);
    j["search"]["verdict"] = plan.search->verdict;
    j["search"]["chosen"] = SearchChosen(*plan.search);
  } else {
    j["search"] = nullptr;
  }
  j["search_error"] = plan.search_error.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(plan.search_error);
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
  out << "\nverdict: " << plan.verdict << "\n";
  if (plan.search && !plan.search->variant_outcomes.empty()) out << "\n" << FlightVariantsText(*plan.search);
  if (plan.search && !plan.search->design_yaml.empty()) out << "\nthe design search's choice:\n" << plan.search->design_yaml;
  out << "wrote " << json_path << ", " << csv_path << " and " << report << "\n";
  return 0;
}

}  // namespace vodoe::cli
