// `vodoe simulate [SCENARIO] --run K|--all-runs [--campaign C] [--replicates N] [--out FILE.csv|FILE.h5]
// [--tum DIR] [--threads T] [--format table|json]`: simulates run K of a scenario's design (or,
// with --all-runs, every run of it, into one HDF5 flight file whose groups are
// campaign_C_run_K: results/flight_file.h) in
// campaigns C … C+N−1 — N Monte Carlo replicates, each the very flight `vodoe run` flies as that
// (campaign, run) (doe::CampaignFlightSpec's stream key; with flight.reuse none) — and prints one
// summary line per flight — duration, samples, tracking RMS, status — plus every coefficient the
// scenario's non-positive policy changed for that cell. Run K is the run sheet's 1-based number,
// the campaign 0-based, as in the results file (README, "Files and indices").
// --tum DIR writes each flight as the logs a real campaign would have, in the TUM trajectory
// format ("timestamp tx ty tz qx qy qz qw", what `vodoe analyze` and `vodoe fit` read):
// DIR/runK_campaignC_vo.txt (VO position and yaw) and DIR/runK_campaignC_mocap.txt (MOCAP position
// and attitude; only when the scenario records MOCAP, flight.record_mocap).
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "cli/commands.h"
#include "cli/options.h"
#include "cli/output_checks.h"
#include "cli/threads_option.h"
#include "cli/progress_line.h"
#include "doe/campaign_checks.h"
#include "doe/campaign_runner.h"
#include "doe/design.h"
#include "doe/flight_setup.h"
#include "doe/flights_in_order.h"
#include "doe/resource_limits.h"
#include "doe/scenario.h"
#include "results/atomic_file.h"
#include "results/flight_file.h"
#include "results/flight_truth.h"
#include "sim/flight_simulator.h"

namespace po = boost::program_options;

namespace vodoe::cli {
namespace {

std::string Summary(const sim::FlightRecord& r, int campaign) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(1) << r.spec.cell << " campaign " << campaign << ": "
    << r.duration << " s, " << r.vo_t.size() << " VO samples, " << r.mocap_t.size() << " MOCAP samples, tracking RMS "
    << std::setprecision(4) << r.tracking_rms << " m (peak " << r.tracking_peak << " m), status "
    << sim::FlightStatusName(r.status);
  if (r.status != sim::FlightStatus::kCompleted) s << ": " << r.status_message;
  return s.str();
}

nlohmann::json SummaryJson(const sim::FlightRecord& r, int campaign) {
  nlohmann::json adjustments = nlohmann::json::array();
  for (const auto& a : r.spec.error.adjustments) {
    adjustments.push_back({{"cell", a.cell}, {"coefficient", a.coefficient}, {"axis", sim::kAxisNames[a.axis]},
                           {"value", a.value}, {"action", a.action}});
  }
  return {{"cell", r.spec.cell},
          {"campaign", campaign},
          {"stream_replicate", r.spec.key.replicate},
          {"duration", r.duration},
          {"vo_samples", r.vo_t.size()},
          {"mocap_samples", r.mocap_t.size()},
          {"tracking_rms", r.tracking_rms},
          {"tracking_peak", r.tracking_peak},
          {"yaw_following_peak_error", r.yaw_following_peak_error},
          {"status", sim::FlightStatusName(r.status)},
          {"status_message", r.status_message},
          {"policy_adjustments", adjustments}};
}

// One TUM trajectory file: t x y z qx qy qz qw per row, full precision.
void WriteTum(const std::string& path, const Eigen::VectorXd& t, const Eigen::MatrixX3d& p,
              const Eigen::Matrix<double, Eigen::Dynamic, 4>& q_wxyz, const std::string& what) {
  std::ostringstream out;
  out << "# " << what << " of a flight simulated by vodoe simulate: timestamp tx ty tz qx qy qz qw\n"
      << std::setprecision(17);
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    out << t[i] << ' ' << p(i, 0) << ' ' << p(i, 1) << ' ' << p(i, 2) << ' ' << q_wxyz(i, 1) << ' ' << q_wxyz(i, 2) << ' '
        << q_wxyz(i, 3) << ' ' << q_wxyz(i, 0) << '\n';
  }
  // Beside the log and renamed into place: a full disk keeps an earlier log, a planted link is refused.
  results::WriteFileAtomically(path, out.str(), "the " + what + " log");
}

void WriteTumLogs(const std::string& dir, int run, int campaign, const sim::FlightRecord& r) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("Cannot create the directory '" + dir + "' (" + ec.message() + ").");
  const std::string stem =
      (std::filesystem::path(dir) / ("run" + std::to_string(run) + "_campaign" + std::to_string(campaign))).string();
  Eigen::Matrix<double, Eigen::Dynamic, 4> yaw(r.vo_t.size(), 4);
  for (Eigen::Index i = 0; i < r.vo_t.size(); ++i) {
    const double half = 0.5 * (i < r.vo_yaw.size() ? r.vo_yaw[i] : 0.0);
    yaw.row(i) << std::cos(half), 0.0, 0.0, std::sin(half);
  }
  WriteTum(stem + "_vo.txt", r.vo_t, r.vo_position, yaw, "VO");
  if (r.mocap_t.size() > 0) WriteTum(stem + "_mocap.txt", r.mocap_t, r.mocap_position, r.mocap_attitude, "MOCAP");
}

// The flights' memory is checked before the first flight, so that `--replicates 1000000000` is
// refused with a sentence, not by std::bad_alloc: the count against limits.max_flights and the
// records' memory (the planned duration's VO and MOCAP rows) against limits.max_memory_mb. One run
// keeps every record until the output is written, and the file's image beside them (doubled, as
// in doe/resource_limits.h); --all-runs frees each record once it is in the file's image, so the
// image is held once, with a batch of records. Each flight is estimated with its own settings
// (`options`, one per spec: its flight.cells entry's, whose laps may be three times the others').
void CheckFlightsFit(const doe::Scenario& scenario, const std::vector<sim::FlightSpec>& specs,
                     const std::vector<const sim::FlightOptions*>& options, int replicates, bool all_runs,
                     std::size_t batch, const po::variables_map& vm) {
  doe::ResourceLimits limits = doe::ScenarioLimits(scenario);
  if (vm.count("max-flights")) limits.max_flights = vm["max-flights"].as<std::int64_t>();
  if (vm.count("max-memory")) limits.max_memory_mb = vm["max-memory"].as<double>();
  if (limits.max_flights < 1) throw UsageError("--max-flights must be at least 1");
  if (limits.max_memory_mb < 0) throw UsageError("--max-memory must be >= 0 (MB)");
  const std::int64_t flights = static_cast<std::int64_t>(replicates) * static_cast<std::int64_t>(specs.size());
  const std::string what = all_runs ? "--all-runs with --replicates " + std::to_string(replicates) + " (" +
                                          std::to_string(flights) + " flights)"
                                    : "--replicates " + std::to_string(replicates);
  if (flights > limits.max_flights) {
    throw doe::ResourceLimitError(what + " is beyond the limit of " + std::to_string(limits.max_flights) +
                                  " flights (limits.max_flights in the scenario, or --max-flights); vodoe run flies "
                                  "large numbers of flights into its journal instead of memory.");
  }
  constexpr double kVoDoubles = 16.0, kMocapDoubles = 8.0;  // per row of a FlightRecord (sim/flight_simulator.h)
  double all_bytes = 0.0, largest = 0.0, longest = 0.0;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const sim::FlightOptions& o = *options[i];
    const double seconds = sim::BuildFlightTrajectory(specs[i], o).Duration();
    const double bytes = 8.0 * seconds * (o.vo.rate * kVoDoubles + (o.record_mocap ? o.mocap.rate * kMocapDoubles : 0.0));
    all_bytes += replicates * bytes;
    largest = std::max(largest, bytes);
    longest = std::max(longest, seconds);
  }
  const double needed = doe::kMemoryBaseBytes + (all_runs ? all_bytes + static_cast<double>(batch) * largest : 2.0 * all_bytes);
  const bool memory_default = limits.max_memory_mb <= 0.0;
  const double limit_mb = memory_default ? doe::DefaultMemoryLimitMb() : limits.max_memory_mb;
  if (limit_mb > 0.0 && needed > limit_mb * 1e6) {
    std::ostringstream msg;
    msg << std::setprecision(3) << what << " keeps every flight in memory until the output is written: an estimated "
        << needed / 1e6 << " MB (up to " << (all_runs ? 1.0 : 2.0) * largest / 1e6 << " MB a flight of " << longest
        << " s), beyond the limit of " << limit_mb << " MB" << (memory_default ? " (80 % of this machine's memory)" : "")
        << "; simulate fewer replicates, or raise limits.max_memory_mb (or --max-memory MB).";
    throw doe::ResourceLimitError(msg.str());
  }
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// `--all-runs`: every run of the design in campaigns C … C+N−1, in the runner's (campaign, run)
// order, flown a batch at a time over the threads and added to the file's image in that order (so
// its numbers do not depend on the thread count), then written through F.partial and a rename.
int SimulateAllRuns(const doe::Scenario& scenario, int first_campaign, int replicates, int threads,
                    OutputFormat format, const po::variables_map& vm, std::ostream& out) {
  const std::string path = vm["out"].as<std::string>();
  RefuseOutputOverInputs("--out", path, {{"scenario file", scenario.source}});
  results::PreparePartialPath(path + ".partial");  // a planted link is refused before anything is flown
  const doe::Design design = doe::BuildScenarioDesign(scenario);
  doe::CheckFlightWork(scenario, design, doe::ScenarioLimits(scenario));
  std::vector<sim::FlightSpec> specs;
  std::vector<const sim::FlightOptions*> options;
  for (const doe::DesignRun& r : design.runs) {
    specs.push_back(doe::MakeFlightSpec(scenario, design, r));
    options.push_back(&doe::FlightOptionsOf(scenario, r));
  }
  CheckFlightsFit(scenario, specs, options, replicates, true, doe::FlyInOrderBatch(threads), vm);
  std::vector<doe::FlightUnit> units;
  for (int c = first_campaign; c < first_campaign + replicates; ++c) {
    for (int r = 0; r < static_cast<int>(design.runs.size()); ++r) units.push_back({.campaign = c, .run_index = r});
  }
  const std::string scenario_name = scenario.name.empty() ? scenario.source : scenario.name;
  results::FlightHdf5Builder file({.scenario_name = scenario_name,
                                   .scenario_text = scenario.text,
                                   .run = 0,
                                   .replicate = -1,
                                   .campaigns = {},
                                   .mocap_rate_hz = scenario.simulation.flight.mocap.rate,
                                   .vo_rate_hz = scenario.simulation.flight.vo.rate},
                                  /*all_runs=*/true);
  ProgressLine progress("simulating", units.size(), "flights");
  std::vector<std::string> lines;
  nlohmann::json summaries = nlohmann::json::array();
  int failed = 0;
  // The flight `vodoe simulate --run K --campaign C` flies (MOCAP as the scenario records it).
  const auto fly = [&](const doe::FlightUnit& u) {
    sim::FlightRecord r = sim::SimulateFlight(doe::CampaignFlightSpec(scenario, design, u),
                                              doe::FlightOptionsOf(scenario, design.runs[static_cast<std::size_t>(u.run_index)]));
    progress.Advance();
    return r;
  };
  doe::FlyInOrder(design, units, threads, fly, [&](const doe::FlightUnit& u, const sim::FlightRecord& record) {
    const doe::DesignRun& r = design.runs[static_cast<std::size_t>(u.run_index)];
    file.Add(record, {.campaign = u.campaign, .run = r.run, .replicate = r.replicate});
    if (vm.count("tum")) WriteTumLogs(vm["tum"].as<std::string>(), r.run, u.campaign, record);
    failed += record.status != sim::FlightStatus::kCompleted;
    if (format == OutputFormat::kJson) {
      nlohmann::json j = SummaryJson(record, u.campaign);
      j["run"] = r.run;
      j["design_point"] = r.design_point;
      j["replicate"] = r.replicate;
      summaries.push_back(std::move(j));
    } else {
      lines.push_back(Summary(record, u.campaign));
    }
  });
  progress.Finish();
  file.Write(path);
  if (format == OutputFormat::kJson) {
    nlohmann::json j;
    j["scenario"] = scenario_name;
    j["runs"] = design.runs.size();
    j["campaigns"] = replicates;
    j["first_campaign"] = first_campaign;
    j["flights"] = std::move(summaries);
    j["out"] = path;
    out << j.dump(2) << "\n";
  } else {
    for (const sim::FlightSpec& spec : specs) {
      for (const auto& a : spec.error.adjustments) {
        out << "note: " << a.cell << ": " << a.coefficient << "_" << sim::kAxisNames[a.axis] << " = " << a.value << ", "
            << a.action << " (non-positive policy)\n";
      }
    }
    for (const std::string& l : lines) out << l << "\n";
    out << "wrote " << units.size() << " flights (" << replicates << " campaign" << (replicates == 1 ? "" : "s") << " x "
        << design.runs.size() << " runs) to " << path << "\n";
  }
  return failed == 0 ? 0 : 1;
}

}  // namespace

int RunSimulateCommand(const std::vector<std::string>& args, std::ostream& out) {
  po::options_description desc("vodoe simulate [SCENARIO] --run K | --all-runs [options]\n"
                               "Simulates run K (or every run) of the scenario's design (without SCENARIO, the "
                               "embedded thesis campaign)");
  desc.add_options()("scenario", po::value<std::string>()->default_value(""), "scenario YAML file, or embedded:NAME")(
      "run", po::value<int>(), "1-based run of the design (standard order, as 'vodoe design' lists)")(
      "all-runs", po::bool_switch(),
      "every run of the design instead of one (x --replicates campaigns), into one HDF5 flight file (--out F.h5)")(
      "campaign", po::value<int>()->default_value(0),
      "0-based campaign of the first flight: the flight vodoe run flies as (campaign, run)")(
      "replicates", po::value<int>()->default_value(1),
      "number of Monte Carlo replicates to simulate: campaigns C .. C+N-1, as vodoe run --replicates N")(
      "replicate", po::value<int>(), "(removed: see --campaign)")(
      "out", po::value<std::string>(), "write the flights to FILE.csv or FILE.h5")(
      "tum", po::value<std::string>(), "also write each flight's VO and MOCAP logs in TUM form into this directory")(
      "threads", po::value<int>()->default_value(0), "OpenMP threads over replicates (0: all cores)")(
      "max-flights", po::value<std::int64_t>(), "most replicates to simulate (default: the scenario's limits.max_flights)")(
      "max-memory", po::value<double>(),
      "MB of memory the replicates may take (default: the scenario's limits.max_memory_mb, 0 = 80 % of the machine)");
  const std::vector<std::string> formats = {"table", "json"};
  AddFormatOption(desc, formats);
  po::variables_map vm;
  if (!ParseCommandLine(args, desc, {"scenario"}, vm, out)) return 0;
  const OutputFormat format = ParseFormat(vm, formats);
  if (vm.count("replicate")) {
    // Silently reinterpreting a 1-based --replicate as a 0-based campaign would fly another flight.
    throw UsageError("--replicate R (1-based) is now --campaign C (0-based, the campaign of vodoe run's results): "
                     "--replicate " + std::to_string(vm["replicate"].as<int>()) + " is --campaign " +
                     std::to_string(vm["replicate"].as<int>() - 1));
  }
  const bool all_runs = vm["all-runs"].as<bool>();
  if (all_runs == (vm.count("run") != 0)) {
    throw UsageError(all_runs ? "give --run K or --all-runs, not both" : "give the run to simulate, --run K (1-based), or --all-runs");
  }
  if (all_runs && (!vm.count("out") || !(EndsWith(vm["out"].as<std::string>(), ".h5") ||
                                          EndsWith(vm["out"].as<std::string>(), ".hdf5")))) {
    throw UsageError("--all-runs writes one HDF5 flight file: give --out FILE.h5");
  }
  const int run = all_runs ? 0 : vm["run"].as<int>(), first_campaign = vm["campaign"].as<int>(),
            replicates = vm["replicates"].as<int>();
  if (first_campaign < 0) throw UsageError("--campaign must be at least 0, not " + std::to_string(first_campaign));
  if (replicates < 1) throw UsageError("--replicates must be at least 1, not " + std::to_string(replicates));
  const int threads = ThreadsOption(vm);

  const doe::Scenario scenario = doe::LoadScenario(ScenarioArgument(vm));
  if (all_runs) return SimulateAllRuns(scenario, first_campaign, replicates, threads, format, vm, out);
  if (vm.count("out")) {
    const std::string path = vm["out"].as<std::string>();
    RefuseOutputOverInputs("--out", path, {{"scenario file", scenario.source}});
    results::PreparePartialPath(path + ".partial");  // a planted link is refused before anything is flown
    if (path.size() >= 4 && path.compare(path.size() - 4, 4, ".csv") == 0) {
      RefuseOutputOverInputs("--out's truth file", results::TruthSidecarPath(path), {{"scenario file", scenario.source}});
      results::PreparePartialPath(results::TruthSidecarPath(path) + ".partial");
    }
  }
  const doe::Design design = doe::BuildScenarioDesign(scenario);
  if (run < 1 || run > static_cast<int>(design.runs.size())) {
    throw UsageError("--run must lie in 1.." + std::to_string(design.runs.size()) + " for the design of " +
                     scenario.source + ", not " + std::to_string(run));
  }
  const doe::DesignRun& design_run = design.runs[static_cast<std::size_t>(run - 1)];
  const sim::FlightSpec spec = doe::MakeFlightSpec(scenario, design, design_run);
  {
    doe::Design one = design;  // the work of this run's flight only
    one.runs = {design_run};
    doe::CheckFlightWork(scenario, one, doe::ScenarioLimits(scenario));
  }
  CheckFlightsFit(scenario, {spec}, {&doe::FlightOptionsOf(scenario, design_run)}, replicates, false, 0, vm);
  // The stream keys `vodoe run` gives (campaign, run): campaign · stride + the run's replicate.
  std::vector<int> campaigns;
  std::vector<std::uint32_t> keys;
  for (int c = first_campaign; c < first_campaign + replicates; ++c) {
    campaigns.push_back(c);
    keys.push_back(doe::CampaignFlightSpec(scenario, design, {.campaign = c, .run_index = run - 1}).key.replicate);
  }
  ProgressLine progress("simulating", static_cast<std::size_t>(replicates), "flights");
  const std::vector<sim::FlightRecord> flights =
      sim::SimulateReplicates(spec, doe::FlightOptionsOf(scenario, design_run), keys, threads, [&progress] { progress.Advance(); });
  progress.Finish();
  const std::string scenario_name = scenario.name.empty() ? scenario.source : scenario.name;
  const results::FlightFileInfo info{.scenario_name = scenario_name,
                                     .scenario_text = scenario.text,
                                     .run = run,
                                     .replicate = design_run.replicate,
                                     .campaigns = campaigns,
                                     .mocap_rate_hz = scenario.simulation.flight.mocap.rate,
                                     .vo_rate_hz = scenario.simulation.flight.vo.rate};
  if (vm.count("out")) {
    const std::string path = vm["out"].as<std::string>();
    results::WriteFlightFile(path, flights, info);
    // The CSV has no room for the generator's truth: it goes beside it (F.truth.json).
    if (path.size() >= 4 && path.compare(path.size() - 4, 4, ".csv") == 0) {
      results::WriteFlightTruthSidecar(path, flights, info);
    }
  }
  if (vm.count("tum")) {
    for (std::size_t i = 0; i < flights.size(); ++i) WriteTumLogs(vm["tum"].as<std::string>(), run, campaigns[i], flights[i]);
  }
  if (format == OutputFormat::kJson) {
    nlohmann::json j;
    j["scenario"] = scenario_name;
    j["run"] = run;
    j["design_point"] = design_run.design_point;
    j["replicate"] = design_run.replicate;
    j["flights"] = nlohmann::json::array();
    for (std::size_t i = 0; i < flights.size(); ++i) j["flights"].push_back(SummaryJson(flights[i], campaigns[i]));
    if (vm.count("out")) j["out"] = vm["out"].as<std::string>();
    out << j.dump(2) << "\n";
  } else {
    for (const auto& a : spec.error.adjustments) {
      out << "note: " << a.cell << ": " << a.coefficient << "_" << sim::kAxisNames[a.axis] << " = " << a.value << ", "
          << a.action << " (non-positive policy)\n";
    }
    for (std::size_t i = 0; i < flights.size(); ++i) out << Summary(flights[i], campaigns[i]) << "\n";
  }
  int failed = 0;
  for (const auto& f : flights) failed += f.status != sim::FlightStatus::kCompleted;
  return failed == 0 ? 0 : 1;
}

}  // namespace vodoe::cli
