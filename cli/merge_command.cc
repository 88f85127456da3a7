// `vodoe merge SHARD.h5... --out RESULTS.h5 [--no-report] [--format table|json]`: joins the
// results files of the shards of one campaign run (`vodoe run --shard I/N`, on several machines
// or batch jobs) into one, recomputes the campaign ANOVAs over the complete campaigns (a shard
// holds only every N-th flight, so it has none), writes RESULTS.h5 and, unless --no-report, the
// HTML report beside it. Shards of different runs, a flight in two shards or a missing flight
// are errors naming the files and flights.
//
// `vodoe merge DIR --out MERGED` with the directory of a sharded sweep (`vodoe sweep --shard I/N
// --out DIR`) merges every variant's shards into MERGED/<variant>/results.h5 and writes the
// sweep's summary and report into MERGED (cli/sweep_files.h, RunSweepMerge).
#include <filesystem>
#include <stdexcept>

#include <boost/program_options.hpp>

#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "cli/commands.h"
#include "cli/sweep_files.h"
#include "doe/campaign_runner.h"
#include "doe/anova_transforms.h"
#include "doe/scenario.h"
#include "results/campaign_store.h"
#include "results/report.h"
#include "results/run_directory_lock.h"

namespace po = boost::program_options;

namespace vodoe::cli {

int RunMergeCommand(const std::vector<std::string>& args, std::ostream& out) {
  po::options_description desc("vodoe merge SHARD.h5... --out RESULTS.h5 [options]\n"
                               "vodoe merge SWEEP_DIR --out MERGED_DIR [options]\n"
                               "Merges the results files of the shards of one `vodoe run` (or of every variant of a sharded "
                               "`vodoe sweep`) and recomputes the ANOVAs");
  desc.add_options()("out", po::value<std::string>()->required(), "the merged results file (.h5)")(
      "no-report", "do not write the HTML report beside --out")(
      "format", po::value<std::string>()->default_value("table"), "output format: table json")(
      "help,h", "show this help");
  // ParseCommandLine (cli/options.h) takes one value per positional name; the shards are a list.
  po::options_description hidden;
  hidden.add_options()("shards", po::value<std::vector<std::string>>()->multitoken(), "shard files");
  po::options_description all;
  all.add(desc).add(hidden);
  po::positional_options_description positional;
  positional.add("shards", -1);
  po::variables_map vm;
  try {
    po::store(po::command_line_parser(args).options(all).positional(positional).run(), vm);
    if (vm.count("help")) {
      out << desc << "\n";
      return 0;
    }
    po::notify(vm);
  } catch (const po::error& e) {
    throw UsageError(e.what());
  }
  const std::string format = vm["format"].as<std::string>();
  if (format != "table" && format != "json") throw UsageError("--format '" + format + "' is not one of: table, json");
  if (!vm.count("shards")) throw UsageError("give the results files of the shards to merge (SHARD.h5 ...)");
  const std::vector<std::string> paths = vm["shards"].as<std::vector<std::string>>();
  const std::string out_path = vm["out"].as<std::string>();
  namespace fs = std::filesystem;
  {
    std::error_code ec;
    if (paths.size() == 1 && fs::is_directory(paths[0], ec)) {
      // `vodoe merge DIR --out MERGED`: the shards of a sweep (cli/sweep_files.h).
      return RunSweepMerge(paths[0], out_path, vm.count("no-report") > 0, format == "json", out);
    }
  }
  for (std::size_t i = 0; i < paths.size(); ++i) {
    std::error_code ec;
    if (fs::equivalent(paths[i], out_path, ec)) {
      throw UsageError("--out '" + out_path + "' is one of the shard files; write the merged results to another file");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (fs::equivalent(paths[i], paths[j], ec)) {
        throw UsageError("the shard file '" + paths[i] + "' is given twice (also as '" + paths[j] + "'); give each once");
      }
    }
  }

  std::vector<doe::CampaignResults> shards;
  shards.reserve(paths.size());
  for (const std::string& p : paths) shards.push_back(results::ReadCampaignHdf5(p));
  doe::CampaignResults merged = results::MergeCampaignShards(shards, paths);
  shards.clear();  // the flights are in `merged` now; a large campaign should not be held twice

  // The ANOVA from the scenario the shards were run with, as `vodoe run` computes it unsharded.
  const doe::Scenario scenario = doe::LoadScenarioText(merged.scenario_text, "<results of " + merged.scenario_name + ">");
  merged.anova = doe::AnalyzeCampaigns(scenario, merged.design, merged.flights);
  merged.anova_transform = estimation::ResponseTransformName(scenario.analysis.anova.transform);
  merged.anova_transforms = doe::AnalyzeEveryTransform(scenario, merged.design, merged.flights);
  const fs::path dir = fs::path(out_path).parent_path();
  if (!dir.empty()) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw std::runtime_error("Cannot create the output directory '" + dir.string() + "' (" + ec.message() + ").");
  }
  // Held until the command ends: a run or another merge writing the same results file is refused.
  const results::RunDirectoryLock lock = results::RunDirectoryLock::Acquire(
      dir.empty() ? std::string(".") : dir.string(), fs::path(out_path).stem().string(), "vodoe merge");
  results::WriteCampaignHdf5(out_path, merged);
  std::string report;
  if (!vm.count("no-report")) {
    results::ReportOptions options;
    options.alpha = scenario.analysis.anova.alpha;  // as `vodoe run` draws it
    report = results::WriteReport(merged, dir.empty() ? std::string(".") : dir.string(), options);
  }

  if (format == "json") {
    nlohmann::json j = {{"out", out_path},
                        {"shards", paths},
                        {"flights", merged.flights.size()},
                        {"campaigns", merged.campaigns},
                        {"analysed_campaigns", merged.anova.size()}};
    if (!report.empty()) j["report"] = report;
    out << j.dump(2) << "\n";
  } else {
    out << "merged " << merged.flights.size() << " flights of " << merged.campaigns << " campaign"
        << (merged.campaigns == 1 ? "" : "s") << " from " << paths.size() << " shard file"
        << (paths.size() == 1 ? "" : "s") << " into " << out_path << " (" << merged.anova.size()
        << " campaign ANOVAs)\n";
    if (!report.empty()) out << "report: " << report << "\n";
  }
  return 0;
}

}  // namespace vodoe::cli
