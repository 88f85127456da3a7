// `vodoe run [SCENARIO] [--out DIR] [--replicates N] [--threads T] [--seed S] [--resume]
// [--shard I/N] [--format table|json] [--no-report] [--keep-series]`: the campaign run — N Monte Carlo
// replicates of the scenario's whole run sheet, every flight simulated and analysed (Allan
// variance and noise-term fit per axis, PO-MOESP model, characteristics, Kalman predictor), the
// ANOVA of every response over the runs of each campaign, written to DIR/results.h5 with the
// HTML report DIR/report.html beside it (doe/campaign_runner.h, results/campaign_store.h,
// results/report.h).
//
// Every finished flight is appended to the journal DIR/results.journal as it ends; a run that
// is killed is continued with --resume (same scenario, seed, replicates, shard and analysis, or
// the journal refuses), which flies only the missing flights. Without --resume an existing
// journal or results file in DIR is an error, so that nothing is overwritten by accident.
//
// --shard I/N (1-based: 1 <= I <= N) flies only the flights i (0-based, in (campaign, run) order)
// with i % N == I − 1, into DIR/results.shard-I-of-N.journal and .h5, without ANOVA or report
// (a shard holds no complete campaign); `vodoe merge` joins the shards.
//
// Output: per response, the ANOVA sources significant at the scenario's analysis.anova.alpha in
// campaign 1, and each source's rejection rate (share of campaigns with p < alpha). JSON:
// {"scenario","seed","campaigns","runs","flights","flown","from_journal","not_completed",
//  "ident_failed","shard":{"index","count"},"flight_reuse":{"mode","block"},"anova":{"model","sstype","alpha","responses":[
//  {"response","campaign_1":{"ok","error","significant":[…]},"analysed_campaigns",
//   "rejection_rate":{source: rate,…}}]} (null for a shard),"paths":{"out","journal","results",
//  "report"}}.
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "cli/commands.h"
#include "cli/limit_options.h"
#include "cli/options.h"
#include "cli/output_checks.h"
#include "cli/threads_option.h"
#include "cli/progress_line.h"
#include "doe/analysis_spec.h"
#include "doe/anova_test_caveat.h"
#include "doe/anova_transforms.h"
#include "doe/campaign_checks.h"
#include "doe/campaign_runner.h"
#include "doe/flights_in_order.h"
#include "doe/scenario.h"
#include "results/atomic_file.h"
#include "results/campaign_store.h"
#include "results/flight_journal.h"
#include "results/report.h"
#include "results/run_directory_lock.h"

namespace po = boost::program_options;

namespace vodoe::cli {
namespace {

struct Shard {
  int index = 1;  // 1-based, as typed
  int count = 1;
};

// "I/N" with 1 <= I <= N.
Shard ParseShard(const std::string& text) {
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

// Per response: campaign 1's significant sources and each source's rejection rate.
struct ResponseSummary {
  std::string response;
  bool first_ok = false;
  std::string first_error;
  std::vector<std::string> first_significant;
  int analysed = 0;
  std::vector<std::pair<std::string, double>> rejection;  // in model order, every source
};

// The summary of the campaign ANOVAs, gathered campaign by campaign (in campaign order) as
// they are written to the results file.
class AnovaSummary {
 public:
  explicit AnovaSummary(double alpha) : alpha_(alpha) {}

  void Add(const doe::CampaignAnova& c) {
    if (tallies_.empty()) {  // the first campaign
      for (const doe::ResponseAnova& first : c.responses) {
        Tally t;
        t.summary.response = first.response;
        t.summary.first_ok = first.ok;
        t.summary.first_error = first.error;
        for (const auto& row : first.sources) {
          if (row.p < alpha_) t.summary.first_significant.push_back(row.name);
        }
        tallies_.push_back(std::move(t));
      }
    }
    for (std::size_t j = 0; j < tallies_.size() && j < c.responses.size(); ++j) {
      const doe::ResponseAnova& r = c.responses[j];
      if (!r.ok) continue;
      Tally& t = tallies_[j];
      ++t.summary.analysed;
      for (const auto& row : r.sources) {
        if (!t.rejected.count(row.name)) t.names.push_back(row.name);
        t.rejected[row.name] += row.p < alpha_ ? 1 : 0;
      }
    }
  }

  std::vector<ResponseSummary> Responses() const {
    std::vector<ResponseSummary> out;
    for (const Tally& t : tallies_) {
      ResponseSummary s = t.summary;
      for (const std::string& n : t.names) {
        s.rejection.emplace_back(n, static_cast<double>(t.rejected.at(n)) / s.analysed);
      }
      out.push_back(std::move(s));
    }
    return out;
  }

 private:
  struct Tally {
    ResponseSummary summary;
    std::vector<std::string> names;  // in the order they were first seen
    std::map<std::string, int> rejected;
  };
  double alpha_;
  std::vector<Tally> tallies_;
};

// The shape of the campaign ANOVAs of a run before any is computed: every campaign, the
// responses of the noise model, the terms of the campaign model (none when it cannot be fitted:
// then no response has sources), under the scenario's transform and the three of the
// transform study.
results::CampaignAnovaLayout CampaignAnovaLayoutOf(const doe::Scenario& scenario, const doe::Design& design,
                                                   const doe::CampaignResults& results, bool analysed) {
  results::CampaignAnovaLayout layout;
  layout.transform = results.anova_transform;
  if (!analysed) return layout;
  results::AnovaGroupLayout group;
  group.campaigns = static_cast<std::size_t>(results.campaigns);
  group.responses = doe::ResponseNames(scenario.analysis.noise_model);
  try {
    group.sources = doe::CampaignAnovaModel(scenario, design, results.anova_model).TermNames();
  } catch (const std::invalid_argument&) {
    // No response can be analysed; AnalyzeCampaigns says why in each.
  }
  layout.anova = group;
  for (const auto t : {estimation::ResponseTransform::kNone, estimation::ResponseTransform::kLog,
                       estimation::ResponseTransform::kBoxCox}) {
    layout.transforms.emplace_back(estimation::ResponseTransformName(t), group);
  }
  return layout;
}

// --keep-series: each flight's identification series into the results file. The flights are
// flown again (doe::FlyUnit: a flight is a pure function of its unit, so these are the series its
// analysis used, with flight.reuse cell too), a batch at a time over the threads and written in
// (campaign, run) order — rather than carried through the journal, which would grow by the series
// of every flight and make a resumed run's series depend on the journal's format.
void KeepSeries(const doe::Scenario& scenario, const doe::Design& design, const std::vector<std::pair<int, int>>& flights,
                int threads, results::CampaignFileWriter& file) {
  std::map<int, int> index_of_run;
  for (std::size_t i = 0; i < design.runs.size(); ++i) index_of_run[design.runs[i].run] = static_cast<int>(i);
  std::vector<doe::FlightUnit> units;
  for (const auto& [campaign, run] : flights) units.push_back({.campaign = campaign, .run_index = index_of_run.at(run)});
  ProgressLine progress("keeping the series of", units.size(), "flights");
  const auto fly = [&](const doe::FlightUnit& u) {
    sim::FlightRecord r = doe::FlyUnit(scenario, design, u);
    progress.Advance();
    return r;
  };
  doe::FlyInOrder(design, units, threads, fly, [&](const doe::FlightUnit& u, const sim::FlightRecord& record) {
    const doe::DesignRun& r = design.runs[static_cast<std::size_t>(u.run_index)];
    file.AddSeries({.flight = "c" + std::to_string(u.campaign) + "-r" + std::to_string(r.run),
                    .campaign = u.campaign,
                    .run = r.run,
                    .design_point = r.design_point,
                    .replicate = r.replicate,
                    .rate_hz = record.spec.error.rate,
                    .t = record.vo_t,
                    .vo_position = record.vo_position,
                    .true_position = record.vo_truth,
                    .vo_error = record.vo_error});
  });
  progress.Finish();
}

std::string Join(const std::vector<std::string>& items) {
  std::string s;
  for (const auto& i : items) s += (s.empty() ? "" : ", ") + i;
  return s.empty() ? "-" : s;
}

}  // namespace

int RunRunCommand(const std::vector<std::string>& args, std::ostream& out) {
  po::options_description desc(
      "vodoe run [SCENARIO] [options]\n"
      "Simulates and analyses every flight of N Monte Carlo replicates of the scenario's campaign (without "
      "SCENARIO, the embedded thesis campaign), with the ANOVA of every response per campaign");
  desc.add_options()("scenario", po::value<std::string>()->default_value(""), "scenario YAML file, or embedded:NAME")(
      "out", po::value<std::string>(), "output directory (default: vodoe-out/<scenario name>)")(
      "replicates", po::value<int>()->default_value(1), "Monte Carlo replicates of the whole campaign")(
      "threads", po::value<int>()->default_value(0), "OpenMP threads over flights (0: all cores); no result depends on it")(
      "seed", po::value<std::uint64_t>(), "master seed of every random stream, instead of the scenario's")(
      "resume", po::bool_switch(), "continue the run in --out from its journal, flying only the missing flights")(
      "shard", po::value<std::string>(), "fly only shard I of N (1-based, e.g. 2/4); merge the shards with vodoe merge")(
      "no-report", po::bool_switch(), "do not write report.html")(
      "keep-series", po::bool_switch(),
      "keep each flight's identification series (t, VO position, true position, VO error) in the results file "
      "under /series/<flight> (about 80 bytes a VO sample a flight)");
  AddLimitOptions(desc, "run (or shard)");
  const std::vector<std::string> formats = {"table", "json"};
  AddFormatOption(desc, formats);
  po::variables_map vm;
  if (!ParseCommandLine(args, desc, {"scenario"}, vm, out)) return 0;
  const OutputFormat format = ParseFormat(vm, formats);
  const int campaigns = vm["replicates"].as<int>();
  if (campaigns < 1) throw UsageError("--replicates must be at least 1, not " + std::to_string(campaigns));
  const int threads = ThreadsOption(vm);
  const Shard shard = vm.count("shard") ? ParseShard(vm["shard"].as<std::string>()) : Shard{};
  const bool resume = vm["resume"].as<bool>();

  doe::Scenario scenario = doe::LoadScenario(ScenarioArgument(vm));
  // A test measured to reject true nulls above alpha on fitted noise terms is never used silently.
  if (const std::string caveat = doe::AnovaTestCaveat(scenario.analysis.anova); !caveat.empty()) {
    std::cerr << "vodoe run: warning: " << caveat << "\n";
  }
  if (vm.count("seed")) scenario.seed = vm["seed"].as<std::uint64_t>();
  const doe::Design design = doe::BuildScenarioDesign(scenario);
  const std::string name = doe::DisplayName(scenario);

  namespace fs = std::filesystem;
  const fs::path dir = vm.count("out") ? fs::path(vm["out"].as<std::string>()) : fs::path("vodoe-out") / doe::OutputFolderName(scenario);
  const std::string stem = shard.count == 1 ? "results" : "results.shard-" + std::to_string(shard.index) + "-of-" +
                                                               std::to_string(shard.count);
  const std::string journal_path = (dir / (stem + ".journal")).string();
  const std::string results_path = (dir / (stem + ".h5")).string();
  for (const std::string& written : {journal_path, results_path, (dir / "report.html").string()}) {
    RefuseOutputOverInputs("--out", written, {{"scenario file", scenario.source}});
  }

  doe::CampaignRunOptions options;
  options.campaigns = campaigns;
  options.threads = threads;
  options.shard_index = shard.index - 1;
  options.shard_count = shard.count;
  // External identification methods' files: a failed flight's are kept here.
  options.ident_work_dir = (dir / "external_ident").string();

  // Everything the run needs is checked before the output directory, its lock or the journal
  // exists, so that a refused command leaves nothing that would block it once corrected.
  const doe::ResourceLimits limits = WithLimitOptions(doe::ScenarioLimits(scenario), vm);
  const bool report = !vm["no-report"].as<bool>() && shard.count == 1;
  const doe::FlightWork work = doe::CheckFlightWork(scenario, design, limits);
  doe::CheckCampaignNeeds(doe::EstimateCampaignNeeds(static_cast<std::int64_t>(design.runs.size()), campaigns,
                                                     shard.count, threads, report, /*streamed=*/true, work),
                          limits, dir.string());
  try {
    doe::CheckCampaignInputs(scenario, design, options);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(doe::LocateInScenario(scenario, e.what()));
  }
  const auto check_earlier_run = [&]() {
    std::error_code ec;
    if (resume) {
      if (!fs::exists(journal_path, ec)) {
        throw std::runtime_error("There is no journal '" + journal_path +
                                 "' to resume; run without --resume to start the campaign.");
      }
      return;
    }
    for (const std::string& p : {journal_path, results_path}) {
      if (fs::exists(p, ec)) {
        throw std::runtime_error("'" + p + "' exists from an earlier run; pass --resume to continue that run, or " +
                                 "choose another --out directory.");
      }
    }
  };
  check_earlier_run();
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("Cannot create the output directory '" + dir.string() + "' (" + ec.message() + ").");
  // Held until the command ends: a second run, resume or merge into the same output is refused.
  const results::RunDirectoryLock lock =
      results::RunDirectoryLock::Acquire(dir.string(), stem, resume ? "vodoe run --resume" : "vodoe run");
  check_earlier_run();  // again under the lock: another process may have started in between

  const std::size_t units = doe::CampaignUnits(design, options).size();

  results::JournalHeader header;
  header.scenario_name = name;
  header.scenario_hash = results::HashText(scenario.text);
  header.seed = scenario.seed;
  header.campaigns = campaigns;
  header.shard_index = options.shard_index;
  header.shard_count = options.shard_count;
  header.analysis = doe::DescribeAnalysis(scenario.analysis);
  // What the run keeps of each finished flight: where its journal line is, and what the results
  // file's layout and the summary need. The flights themselves are read back from the journal
  // in batches when the file is written, so memory does not grow with the campaigns.
  struct JournalLine {
    int campaign = 0, run = 0;
    std::uint64_t offset = 0;
  };
  std::vector<JournalLine> lines;
  results::CampaignFileLayout layout;
  doe::PooledBoxCox box_cox(scenario, design);  // every campaign's Box–Cox ANOVA uses the λ of the run
  int not_completed = 0, ident_failed = 0;
  const auto note = [&](const doe::FlightResult& f, std::uint64_t offset) {
    layout.Add(f);
    box_cox.Add(f);
    lines.push_back({f.campaign, f.run, offset});
    not_completed += f.status != "completed";
    ident_failed += !f.ident.ok;
  };
  results::RefuseSymbolicLink(journal_path, "the run's journal");  // it is appended in place, not renamed
  results::FlightJournal journal = results::FlightJournal::Open(journal_path, header, resume, note);
  const std::size_t from_journal = lines.size();
  std::set<std::pair<int, int>> done;
  for (const JournalLine& l : lines) done.emplace(l.campaign, l.run);

  ProgressLine progress("flying", units > from_journal ? units - from_journal : 0, "flights");
  doe::FlyFlights(scenario, design, options, done, [&](const doe::FlightResult& f) {
    note(f, journal.Append(f));
    progress.Advance();
  });
  progress.Finish();

  doe::CampaignResults results;
  results.scenario_name = name;
  results.scenario_text = scenario.text;
  results.seed = scenario.seed;
  results.design = design;
  results.campaigns = campaigns;
  results.noise_model = scenario.analysis.noise_model;
  results.anova_model = doe::ResolveAnovaModel(scenario, design);
  results.shard_index = options.shard_index;
  results.shard_count = options.shard_count;
  results.vodoe_version = kVodoeVersion;
  results.flight_reuse = doe::FlightReuseName(scenario.simulation.reuse.mode);
  results.flight_reuse_block = scenario.simulation.reuse.mode == doe::FlightReuse::kCell ? scenario.simulation.reuse.block : 0;
  results.anova_transform = estimation::ResponseTransformName(scenario.analysis.anova.transform);

  // The results file in (campaign, run) order, a few whole campaigns at a time, each batch's
  // campaign ANOVAs computed as it passes (they depend on that campaign's flights only).
  std::sort(lines.begin(), lines.end(), [](const JournalLine& x, const JournalLine& y) {
    return std::pair(x.campaign, x.run) < std::pair(y.campaign, y.run);
  });
  AnovaSummary summary(scenario.analysis.anova.alpha);
  {
    results::CampaignFileWriter file(results_path, results, layout);
    file.BeginAnovas(CampaignAnovaLayoutOf(scenario, design, results, shard.count == 1));
    results::FlightJournalReader reader(journal_path);
    constexpr std::size_t kBatchFlights = 128;  // about 1.3 MB of thesis flights
    std::vector<doe::FlightResult> batch;
    const doe::BoxCoxLambdas lambdas = box_cox.Lambdas();
    const auto write_batch = [&]() {
      file.AddFlights(batch);
      if (shard.count == 1) {
        const std::vector<doe::CampaignAnova> anova = doe::AnalyzeCampaigns(scenario, design, batch, &lambdas);
        file.AddAnovas(anova, doe::AnalyzeEveryTransform(scenario, design, batch, &lambdas));
        for (const doe::CampaignAnova& c : anova) summary.Add(c);
      }
      batch.clear();
    };
    for (std::size_t i = 0; i < lines.size(); ++i) {
      batch.push_back(reader.ReadAt(lines[i].offset));
      const bool campaign_ends = i + 1 == lines.size() || lines[i + 1].campaign != lines[i].campaign;
      if (campaign_ends && batch.size() >= kBatchFlights) write_batch();
    }
    if (!batch.empty()) write_batch();
    if (vm["keep-series"].as<bool>()) {
      std::vector<std::pair<int, int>> flown_units;
      for (const JournalLine& l : lines) flown_units.emplace_back(l.campaign, l.run);
      KeepSeries(scenario, design, flown_units, threads, file);
    }
    file.Finish();
  }
  std::string report_path;
  if (!vm["no-report"].as<bool>() && shard.count == 1) {
    // The report reads every flight: from the file just written.
    doe::CampaignResults all = results::ReadCampaignHdf5(results_path);
    results::ReportOptions report;
    report.alpha = scenario.analysis.anova.alpha;
    report.threads = threads;
    report_path = results::WriteReport(all, dir.string(), report);
  }

  const double alpha = scenario.analysis.anova.alpha;
  const std::vector<ResponseSummary> summarised = summary.Responses();
  const std::size_t flights = lines.size();
  const std::size_t flown = flights - from_journal;

  if (format == OutputFormat::kJson) {
    nlohmann::ordered_json j;
    j["scenario"] = name;
    j["seed"] = scenario.seed;
    j["campaigns"] = campaigns;
    j["runs"] = design.runs.size();
    j["flights"] = flights;
    j["flown"] = flown;
    j["from_journal"] = from_journal;
    j["not_completed"] = not_completed;
    j["ident_failed"] = ident_failed;
    j["shard"] = {{"index", shard.index}, {"count", shard.count}};
    j["flight_reuse"] = {{"mode", results.flight_reuse}, {"block", results.flight_reuse_block}};
    if (shard.count == 1) {
      nlohmann::ordered_json responses = nlohmann::ordered_json::array();
      for (const ResponseSummary& s : summarised) {
        nlohmann::ordered_json rates = nlohmann::ordered_json::object();
        for (const auto& [source, rate] : s.rejection) rates[source] = rate;
        responses.push_back({{"response", s.response},
                             {"campaign_1", {{"ok", s.first_ok}, {"error", s.first_error}, {"significant", s.first_significant}}},
                             {"analysed_campaigns", s.analysed},
                             {"rejection_rate", rates}});
      }
      j["anova"] = {{"model", results.anova_model},
                    {"sstype", scenario.analysis.anova.sstype},
                    {"alpha", alpha},
                    {"responses", responses}};
    } else {
      j["anova"] = nullptr;
    }
    j["paths"] = {{"out", dir.string()},
                  {"journal", journal_path},
                  {"results", results_path},
                  {"report", report_path.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(report_path)}};
    out << j.dump(2) << "\n";
    return 0;
  }

  out << "vodoe run: " << name << ", seed " << scenario.seed << ", " << campaigns << " campaign"
      << (campaigns == 1 ? "" : "s") << " x " << design.runs.size() << " runs";
 if (shard.count > 1) out << ", shard " << shard.index << "/" << shard.count;
  if (results.flight_reuse == "cell") {
    out << ", flight reuse: cell (one path per design point per "
        << (results.flight_reuse_block > 0 ? std::to_string(results.flight_reuse_block) + " stream replicates" : "run")
        << ")";
  }
  out << ": " << flights << " flights (" << flown << " flown now, " << from_journal
      << " from the journal), " << not_completed << " not completed, " << ident_failed << " identifications failed\n";
  if (shard.count > 1) {
    out << "no ANOVA in a shard: merge the shards with 'vodoe merge' to analyse the campaigns\n";
  } else {
    static const char* const kTypes[] = {"", "I", "II", "III"};
    out << "ANOVA of each campaign: " << results.anova_model << " model, Type " << kTypes[scenario.analysis.anova.sstype]
        << " sums of squares, significance level " << alpha << "\n\n";
    std::size_t width = 8;
    for (const ResponseSummary& s : summarised) width = std::max(width, s.response.size());
    std::ostringstream rate_header;
    rate_header << "rejection rate over " << campaigns << " campaign" << (campaigns == 1 ? "" : "s");
    out << std::left << std::setw(static_cast<int>(width)) << "response" << "  " << std::setw(34)
        << "significant in campaign 1" << "  " << rate_header.str() << "\n";
    for (const ResponseSummary& s : summarised) {
      std::ostringstream rates;
      rates << std::fixed << std::setprecision(2);
      bool any = false;
      for (const auto& [source, rate] : s.rejection) {
        if (rate == 0.0) continue;
        rates << (any ? ", " : "") << source << " " << rate;
        any = true;
      }
      std::string rate_text = s.analysed == 0 ? "not analysed" : any ? rates.str() : "-";
      if (s.analysed > 0 && s.analysed < campaigns) rate_text += " (of " + std::to_string(s.analysed) + " analysed)";
      out << std::setw(static_cast<int>(width)) << s.response << "  " << std::setw(34)
          << (s.first_ok ? Join(s.first_significant) : std::string("not analysed")) << "  " << rate_text << "\n";
    }
    for (const ResponseSummary& s : summarised) {
      if (!s.first_ok) out << "note: " << s.response << " in campaign 1: " << s.first_error << "\n";
    }
    out << "\n";
  }
  out << "wrote " << results_path;
  if (!report_path.empty()) out << " and " << report_path;
  out << " (journal " << journal_path << ")\n";
  return 0;
}

}  // namespace vodoe::cli
