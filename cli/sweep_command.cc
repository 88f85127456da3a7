// `vodoe sweep SCENARIO --out DIR [--list] [--replicates N] [--threads T] [--resume]
// [--shard I/N] [--no-report] [--format table|json]`: the scenario's sweep (doe/sweep.h) — every
// variant run as `vodoe run` runs a scenario, N Monte Carlo campaigns each, into
// DIR/<variant>/results.h5 with its journal DIR/<variant>/results.journal and report — then the
// summary across the variants, DIR/summary.csv, DIR/summary.h5 and DIR/report.html
// (results/sweep_summary.h, results/sweep_report.h). DIR/sweep.json records the scenario.
//
// Every variant is expanded and checked before any flight; --list prints them (name, values,
// seed, runs and the complete scenario text) and runs nothing. Without --resume, results or
// journals of this run already in DIR are an error; --resume continues every variant from its
// journal (a variant not started yet starts) and writes what an uninterrupted sweep writes.
//
// --shard I/N flies the flights g ≡ I − 1 (mod N) of all variants' flights in (variant,
// campaign, run) order into DIR/<variant>/results.shard-I-of-N.{journal,h5}, without ANOVAs,
// reports or summary; `vodoe merge DIR --out MERGED` joins the shards (cli/sweep_files.h).
//
// JSON: {"scenario","variants":[{"name","values":{label: value},"seed","runs","flights","flown",
//  "from_journal","results"}],"campaigns","shard":{"index","count"},"flights","flown",
//  "paths":{"out","manifest","summary_csv","summary_h5","report"}} (the summary paths null for a
//  shard); with --list {"scenario","zip","axes":[{"key","label","values"}],"variants":[{"name",
//  "values","seed","runs","text"}]}.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "cli/commands.h"
#include "cli/limit_options.h"
#include "cli/options.h"
#include "cli/progress_line.h"
#include "cli/sweep_files.h"
#include "doe/analysis_spec.h"
#include "doe/anova_test_caveat.h"
#include "doe/campaign_checks.h"
#include "doe/campaign_runner.h"
#include "doe/resource_limits.h"
#include "doe/scenario.h"
#include "doe/sweep.h"
#include "results/atomic_file.h"
#include "results/campaign_store.h"
#include "results/flight_journal.h"
#include "results/run_directory_lock.h"
#include "results/report.h"
#include "results/sweep_summary.h"

namespace po = boost::program_options;

namespace vodoe::cli {
namespace {

namespace fs = std::filesystem;

struct Shard {
  int index = 1;  // 1-based, as typed
  int count = 1;
};

Shard ParseSweepShard(const std::string& text) {
  const auto fail = [&text]() {
    return UsageError("--shard '" + text + "' is not I/N with 1 <= I <= N (shards are numbered from 1), e.g. --shard 1/4");
  };
  const auto slash = text.find('/');
  if (slash == std::string::npos) throw fail();
  Shard s;
  const auto number = [&](const std::string& part, int& value) {
    if (part.empty() || part.size() > 9 || part.find_first_not_of("0123456789") != std::string::npos) throw fail();
    value = std::stoi(part);
  };
  number(text.substr(0, slash), s.index);
  number(text.substr(slash + 1), s.count);
  if (s.count < 1 || s.index < 1 || s.index > s.count) throw fail();
  return s;
}

struct VariantRun {
  std::string results_path, journal_path;
  std::size_t flights = 0, flown = 0, from_journal = 0;
};

std::string AxisList(const doe::Sweep& sweep) {
  std::string s;
  for (const doe::SweepAxis& a : sweep.axes) s += (s.empty() ? "" : sweep.zip ? " with " : " x ") + a.key;
  return s;
}

int List(const doe::Sweep& sweep, OutputFormat format, std::ostream& out) {
  if (format == OutputFormat::kJson) {
    nlohmann::ordered_json axes = nlohmann::ordered_json::array(), variants = nlohmann::ordered_json::array();
    for (const doe::SweepAxis& a : sweep.axes) axes.push_back({{"key", a.key}, {"label", a.label}, {"values", a.values}});
    for (const doe::SweepVariant& v : sweep.variants) {
      nlohmann::ordered_json values = nlohmann::ordered_json::object();
      for (std::size_t a = 0; a < sweep.axes.size(); ++a) values[sweep.axes[a].label] = v.values[a];
      variants.push_back({{"name", v.name}, {"values", values}, {"seed", v.scenario.seed},
                          {"runs", v.design.runs.size()}, {"text", v.scenario.text}});
    }
    out << nlohmann::ordered_json{{"scenario", sweep.name}, {"zip", sweep.zip}, {"axes", axes}, {"variants", variants}}.dump(2)
        << "\n";
    return 0;
  }
  out << "# sweep " << sweep.name << ": " << sweep.variants.size() << " variants, " << (sweep.zip ? "zip of " : "grid of ")
      << AxisList(sweep) << "\n";
  for (const doe::SweepVariant& v : sweep.variants) {
    out << "# ---- variant " << v.index + 1 << "/" << sweep.variants.size() << ": " << v.name << " (";
    for (std::size_t a = 0; a < sweep.axes.size(); ++a) out << (a ? ", " : "") << sweep.axes[a].key << " = " << v.values[a];
    out << "), seed " << v.scenario.seed << ", " << v.design.runs.size() << " runs\n" << v.scenario.text;
  }
  return 0;
}

}  // namespace

int RunSweepCommand(const std::vector<std::string>& args, std::ostream& out) {
  po::options_description desc(
      "vodoe sweep SCENARIO --out DIR [options]\n"
      "Runs every variant of the scenario's sweep: section (a grid or zip of key paths and values) as vodoe run does, "
      "then summarises power and errors across the variants");
  desc.add_options()("scenario", po::value<std::string>()->default_value(""), "scenario YAML file with a sweep: section")(
      "out", po::value<std::string>(), "output directory (default: vodoe-out/<scenario name>-sweep)")(
      "list", po::bool_switch(), "print the variants (values, seed, complete scenario text) and run nothing")(
      "replicates", po::value<int>()->default_value(1), "Monte Carlo replicates of each variant's whole campaign")(
      "threads", po::value<int>()->default_value(0), "OpenMP threads over flights (0: all cores); no result depends on it")(
      "resume", po::bool_switch(), "continue the sweep in --out from its journals, flying only the missing flights")(
      "shard", po::value<std::string>(), "fly only shard I of N (1-based) of all variants' flights; merge with vodoe merge DIR")(
      "no-report", po::bool_switch(), "write no HTML reports (summary.csv and summary.h5 are still written)");
  AddLimitOptions(desc, "sweep (or shard of it)");
  const std::vector<std::string> formats = {"table", "json"};
  AddFormatOption(desc, formats);
  po::variables_map vm;
  if (!ParseCommandLine(args, desc, {"scenario"}, vm, out)) return 0;
  const OutputFormat format = ParseFormat(vm, formats);
  const int campaigns = vm["replicates"].as<int>();
  if (campaigns < 1) throw UsageError("--replicates must be at least 1, not " + std::to_string(campaigns));
  const int threads = vm["threads"].as<int>();
  if (threads < 0) throw UsageError("--threads must be 0 (all cores) or more, not " + std::to_string(threads));
  const Shard shard = vm.count("shard") ? ParseSweepShard(vm["shard"].as<std::string>()) : Shard{};
  const bool resume = vm["resume"].as<bool>();
  const bool report = !vm["no-report"].as<bool>();
  if (vm["scenario"].defaulted()) {
    throw UsageError("give the scenario file whose sweep: section to run (vodoe sweep SCENARIO --out DIR)");
  }

  const doe::Scenario scenario = doe::LoadScenario(ScenarioArgument(vm));
  // A test measured to reject true nulls above alpha on fitted noise terms is never used silently.
  if (const std::string caveat = doe::AnovaTestCaveat(scenario.analysis.anova); !caveat.empty()) {
    std::cerr << "vodoe sweep: warning: " << caveat << "\n";
  }
  const doe::Sweep sweep = doe::ExpandSweep(scenario);  // every variant checked before anything runs
  if (vm["list"].as<bool>()) return List(sweep, format, out);

  const fs::path dir = vm.count("out") ? fs::path(vm["out"].as<std::string>()) : fs::path("vodoe-out") / (doe::OutputFolderName(scenario) + "-sweep");
  const std::string stem = SweepResultsStem(shard.index, shard.count);
  std::vector<VariantRun> runs(sweep.variants.size());
  for (std::size_t v = 0; v < sweep.variants.size(); ++v) {
    runs[v].journal_path = (dir / sweep.variants[v].name / (stem + ".journal")).string();
    runs[v].results_path = (dir / sweep.variants[v].name / (stem + ".h5")).string();
  }
  if (!resume) {
    std::vector<std::string> mine;
    for (const VariantRun& r : runs) mine.insert(mine.end(), {r.journal_path, r.results_path});
    if (shard.count == 1) mine.insert(mine.end(), {(dir / "summary.csv").string(), (dir / "summary.h5").string()});
    for (const std::string& p : mine) {
      std::error_code ec;
      if (fs::exists(p, ec)) {
        throw std::runtime_error("'" + p + "' exists from an earlier sweep; pass --resume to continue that sweep, or " +
                                 "choose another --out directory.");
      }
    }
  }
  // Which flights of each variant are this shard's, and how many there are in all.
  const std::vector<std::int64_t> offsets = doe::VariantFlightOffsets(sweep, campaigns);
  std::vector<doe::CampaignRunOptions> options(sweep.variants.size());
  for (std::size_t v = 0; v < sweep.variants.size(); ++v) {
    options[v].campaigns = campaigns;
    options[v].threads = threads;
    options[v].shard_count = shard.count;
    options[v].ident_work_dir = (dir / sweep.variants[v].name / "external_ident").string();
    options[v].shard_index = doe::VariantShardIndex(offsets[v], shard.index - 1, shard.count);
  }

  // As vodoe run: every variant's flights and error models checked, each variant's needs held
  // against its own limits (a sweep axis may set limits.*), and what the whole sweep needs (its
  // flights and disk summed; memory that of the largest variant, they run one after the other)
  // against the base scenario's limits — the command line's --max-* over both — before any
  // directory or journal exists.
  doe::CampaignNeeds needs;
  std::vector<doe::CampaignNeeds> variant_needs;
  const doe::ResourceLimits limits = WithLimitOptions(doe::ScenarioLimits(scenario), vm);
  for (std::size_t v = 0; v < sweep.variants.size(); ++v) {
    const doe::SweepVariant& variant = sweep.variants[v];
    const doe::ResourceLimits own = WithLimitOptions(doe::ScenarioLimits(variant.scenario), vm);
    doe::FlightWork work;
    try {
      work = doe::CheckFlightWork(variant.scenario, variant.design, own);
    } catch (const doe::ResourceLimitError& e) {
      throw doe::ResourceLimitError("sweep variant " + variant.name + ": " + e.what());
    }
    try {
      doe::CheckCampaignInputs(variant.scenario, variant.design, options[v]);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("sweep variant " + variant.name + ": " + doe::LocateInScenario(scenario, e.what()));
    }
    const doe::CampaignNeeds n = doe::EstimateCampaignNeeds(static_cast<std::int64_t>(variant.design.runs.size()),
                                                            campaigns, shard.count, threads, report, false, work);
    variant_needs.push_back(n);
    needs.runs += n.runs;
    needs.campaigns = n.campaigns;
    needs.flights += n.flights;
    needs.disk_bytes += n.disk_bytes;
    needs.memory_bytes = std::max(needs.memory_bytes, n.memory_bytes);
  }
  doe::CheckCampaignNeeds(needs, limits, dir.string());
  for (std::size_t v = 0; v < sweep.variants.size(); ++v) {
    const doe::SweepVariant& variant = sweep.variants[v];
    try {
      doe::CheckCampaignNeeds(variant_needs[v], WithLimitOptions(doe::ScenarioLimits(variant.scenario), vm),
                              (dir / variant.name).string());
    } catch (const doe::ResourceLimitError& e) {
      throw doe::ResourceLimitError("sweep variant " + variant.name + ": " + e.what());
    }
  }
  // Only now the flights' list: a billion campaigns would not fit in memory (issue 25).
  std::size_t units = 0;
  for (std::size_t v = 0; v < sweep.variants.size(); ++v) units += doe::CampaignUnits(sweep.variants[v].design, options[v]).size();

  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("Cannot create the output directory '" + dir.string() + "' (" + ec.message() + ").");
  WriteSweepManifest(dir.string(), scenario);


  // Every variant's output is locked first, as vodoe run locks its own
  // (results/run_directory_lock.h): a second sweep, run or merge into one of them is refused
  // before this sweep touches any journal. Then every journal is opened (a resume with another
  // scenario or options fails before any flight).
  std::vector<results::RunDirectoryLock> locks;
  for (const doe::SweepVariant& variant : sweep.variants) {
    fs::create_directories(dir / variant.name, ec);
    if (ec) throw std::runtime_error("Cannot create '" + (dir / variant.name).string() + "' (" + ec.message() + ").");
    locks.push_back(results::RunDirectoryLock::Acquire((dir / variant.name).string(), stem,
                                                       resume ? "vodoe sweep --resume" : "vodoe sweep"));
  }
  std::vector<results::FlightJournal> journals;
  std::size_t from_journal = 0;
  for (std::size_t v = 0; v < sweep.variants.size(); ++v) {
    const doe::SweepVariant& variant = sweep.variants[v];
    results::JournalHeader header;
    header.scenario_name = doe::DisplayName(variant.scenario);
    header.scenario_hash = results::HashText(variant.scenario.text);
    header.seed = variant.scenario.seed;
    header.campaigns = campaigns;
    header.shard_index = options[v].shard_index;
    header.shard_count = options[v].shard_count;
    header.analysis = doe::DescribeAnalysis(variant.scenario.analysis);
    const bool continue_journal = resume && fs::exists(runs[v].journal_path, ec);
    results::RefuseSymbolicLink(runs[v].journal_path, "the variant's journal");  // appended in place, not renamed
    journals.push_back(results::FlightJournal::Open(runs[v].journal_path, header, continue_journal));
    runs[v].from_journal = journals.back().Finished().size();
    from_journal += runs[v].from_journal;
  }

  ProgressLine progress("flying", units > from_journal ? units - from_journal : 0, "flights");
  std::vector<doe::CampaignResults> all(sweep.variants.size());
  for (std::size_t v = 0; v < sweep.variants.size(); ++v) {
    const doe::SweepVariant& variant = sweep.variants[v];
    doe::CampaignResults& r = all[v];
    results::FlightJournal& journal = journals[v];
    r.flights = doe::RunFlights(variant.scenario, variant.design, options[v], journal.Finished(),
                                [&](const doe::FlightResult& f) {
                                  journal.Append(f);
                                  progress.Advance();
                                });
    r.scenario_name = doe::DisplayName(variant.scenario);
    r.scenario_text = variant.scenario.text;
    r.seed = variant.scenario.seed;
    r.design = variant.design;
    r.campaigns = campaigns;
    r.noise_model = variant.scenario.analysis.noise_model;
    r.anova_model = doe::ResolveAnovaModel(variant.scenario, variant.design);
    r.shard_index = options[v].shard_index;
    r.shard_count = options[v].shard_count;
    r.vodoe_version = kVodoeVersion;
    if (shard.count == 1) r.anova = doe::AnalyzeCampaigns(variant.scenario, variant.design, r.flights);
    results::WriteCampaignHdf5(runs[v].results_path, r);
    if (report && shard.count == 1) {
      results::ReportOptions ro;
      ro.alpha = variant.scenario.analysis.anova.alpha;
      ro.threads = threads;
      results::WriteReport(r, (dir / variant.name).string(), ro);
    }
    runs[v].flights = r.flights.size();
    runs[v].flown = r.flights.size() - runs[v].from_journal;
  }
  progress.Finish();

  SweepOutputs outputs;
  if (shard.count == 1) outputs = WriteSweepOutputs(sweep, all, dir.string(), report);
  std::size_t flights = 0, flown = 0;
  for (const VariantRun& r : runs) {
    flights += r.flights;
    flown += r.flown;
  }

  if (format == OutputFormat::kJson) {
    nlohmann::ordered_json variants = nlohmann::ordered_json::array();
    for (std::size_t v = 0; v < sweep.variants.size(); ++v) {
      const doe::SweepVariant& variant = sweep.variants[v];
      nlohmann::ordered_json values = nlohmann::ordered_json::object();
      for (std::size_t a = 0; a < sweep.axes.size(); ++a) values[sweep.axes[a].label] = variant.values[a];
      variants.push_back({{"name", variant.name}, {"values", values}, {"seed", variant.scenario.seed},
                          {"runs", variant.design.runs.size()}, {"flights", runs[v].flights}, {"flown", runs[v].flown},
                          {"from_journal", runs[v].from_journal}, {"results", runs[v].results_path}});
    }
    const auto path_or_null = [](const std::string& p) {
      return p.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(p);
    };
    nlohmann::ordered_json j = {{"scenario", sweep.name}, {"variants", variants}, {"campaigns", campaigns},
                                {"shard", {{"index", shard.index}, {"count", shard.count}}},
                                {"flights", flights}, {"flown", flown}};
    j["paths"] = {{"out", dir.string()}, {"manifest", SweepManifestPath(dir.string())},
                  {"summary_csv", path_or_null(outputs.summary_csv)}, {"summary_h5", path_or_null(outputs.summary_h5)},
                  {"report", path_or_null(outputs.report)}};
    out << j.dump(2) << "\n";
    return 0;
  }

  out << "vodoe sweep: " << sweep.name << ", " << sweep.variants.size() << " variants (" << (sweep.zip ? "zip of " : "grid of ")
      << AxisList(sweep) << "), " << campaigns << " campaign" << (campaigns == 1 ? "" : "s") << " each";
  if (shard.count > 1) out << ", shard " << shard.index << "/" << shard.count;
  out << ": " << flights << " flights (" << flown << " flown now, " << from_journal << " from the journals)\n";
  if (shard.count > 1) {
    out << "no summary in a shard: merge the shards with 'vodoe merge " << dir.string() << " --out MERGED'\n";
    return 0;
  }
  // Per variant: the rejection rate of each source of the key responses (read from the summary).
  const results::SweepSummary summary = results::SummarizeSweep(sweep, all);
  std::size_t width = 8;
  for (const doe::SweepVariant& v : sweep.variants) width = std::max(width, v.name.size());
  out << "\n" << std::left << std::setw(static_cast<int>(width)) << "variant" << "  response  rejection rate per source "
      << "(* = true effect: power; others: type-I error)\n";
  for (std::size_t v = 0; v < sweep.variants.size(); ++v) {
    for (const char* key : {"N_x", "N_y", "N_z", "e_max"}) {
      std::ostringstream rates;
      rates << std::fixed << std::setprecision(2);
      bool any = false;
      for (const results::SweepRow& row : summary.rows) {
        if (row.variant != static_cast<int>(v) || row.response != key || row.source.empty()) continue;
        rates << (any ? ", " : "") << row.source << (row.truth == "active" ? "*" : "") << " " << row.power;
        any = true;
      }
      if (!any) continue;
      out << std::setw(static_cast<int>(width)) << sweep.variants[v].name << "  " << std::setw(8) << key << "  "
          << rates.str() << "\n";
    }
  }
  out << "\nwrote " << outputs.summary_csv << ", " << outputs.summary_h5;
  if (!outputs.report.empty()) out << " and " << outputs.report;
  out << " (variants in " << dir.string() << "/<variant>/)\n";
  return 0;
}

}  // namespace vodoe::cli
