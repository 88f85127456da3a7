#include "cli/sweep_files.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "doe/campaign_runner.h"
#include "doe/unreadable_file.h"
#include "results/campaign_store.h"
#include "results/report.h"
#include "results/sweep_report.h"
#include "results/sweep_summary.h"

namespace vodoe::cli {
namespace {

namespace fs = std::filesystem;

std::string ReadText(const std::string& path) {
  if (const std::string why = doe::WhyUnreadable(path); !why.empty()) {
    throw std::runtime_error("Cannot open '" + path + "' for reading: " + why + ".");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("Cannot read '" + path + "'.");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void WriteText(const std::string& path, const std::string& text) {
  // A name of this process's own: shards writing the same manifest at once must not share a
  // partial file.
  const std::string partial = path + ".partial-" + std::to_string(::getpid());
  {
    std::ofstream out(partial, std::ios::binary);
    if (!out) throw std::runtime_error("Cannot write '" + partial + "'; check that the directory is writable.");
    out << text;
    if (!out.flush()) throw std::runtime_error("Writing '" + partial + "' failed; check the free space.");
  }
  std::error_code ec;
  fs::rename(partial, path, ec);
  if (ec) throw std::runtime_error("Cannot rename '" + partial + "' to '" + path + "' (" + ec.message() + ").");
}

}  // namespace

std::string SweepManifestPath(const std::string& dir) { return (fs::path(dir) / "sweep.json").string(); }

void WriteSweepManifest(const std::string& dir, const doe::Scenario& scenario) {
  const std::string path = SweepManifestPath(dir);
  std::error_code ec;
  if (fs::exists(path, ec)) {
    const doe::Scenario existing = ReadSweepManifest(dir);
    if (existing.text != scenario.text) {
      throw std::runtime_error("'" + path + "' holds the sweep of another scenario ('" + doe::DisplayName(existing) +
                               "' from " + existing.source + "); give each sweep its own --out directory.");
    }
    return;
  }
  const nlohmann::ordered_json j = {{"format", "vodoe-sweep"},
                                    {"version", 1},
                                    {"name", doe::DisplayName(scenario)},
                                    {"source", scenario.source},
                                    {"scenario_text", scenario.text}};
  WriteText(path, j.dump(2) + "\n");
}

doe::Scenario ReadSweepManifest(const std::string& dir) {
  const std::string path = SweepManifestPath(dir);
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    throw std::runtime_error("'" + dir + "' is not a sweep directory: it has no sweep.json (written by `vodoe sweep --out " +
                             dir + "`).");
  }
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(ReadText(path));
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error("'" + path + "' is not valid JSON (" + std::string(e.what()) + "); it is damaged.");
  }
  if (!j.is_object() || j.value("format", "") != "vodoe-sweep" || !j.contains("scenario_text") ||
      !j["scenario_text"].is_string() || !j.contains("source") || !j["source"].is_string()) {
    throw std::runtime_error("'" + path + "' is not a vodoe sweep manifest (format vodoe-sweep with source and scenario_text).");
  }
  return doe::LoadScenarioText(j["scenario_text"].get<std::string>(), j["source"].get<std::string>());
}

std::string SweepResultsStem(int shard_index_1based, int shard_count) {
  if (shard_count == 1) return "results";
  return "results.shard-" + std::to_string(shard_index_1based) + "-of-" + std::to_string(shard_count);
}

SweepOutputs WriteSweepOutputs(const doe::Sweep& sweep, const std::vector<doe::CampaignResults>& results,
                               const std::string& dir, bool report) {
  const results::SweepSummary summary = results::SummarizeSweep(sweep, results);
  SweepOutputs o;
  o.summary_csv = (fs::path(dir) / "summary.csv").string();
  o.summary_h5 = (fs::path(dir) / "summary.h5").string();
  results::WriteSweepSummaryCsv(o.summary_csv, summary);
  results::WriteSweepSummaryHdf5(o.summary_h5, summary);
  if (report) o.report = results::WriteSweepReport(summary, dir);
  return o;
}

int RunSweepMerge(const std::string& dir, const std::string& out_dir, bool no_report, bool json, std::ostream& out) {
  const doe::Scenario scenario = ReadSweepManifest(dir);
  const doe::Sweep sweep = doe::ExpandSweep(scenario);
  const std::regex shard_name(R"(results\.shard-([0-9]+)-of-([0-9]+)\.h5)");
  std::vector<doe::CampaignResults> merged;
  std::size_t shard_files = 0, flights = 0;
  std::vector<std::int64_t> offsets;  // of the campaigns the shards ran, known from the first file
  for (std::size_t vi = 0; vi < sweep.variants.size(); ++vi) {
    const doe::SweepVariant& v = sweep.variants[vi];
    const fs::path vdir = fs::path(dir) / v.name;
    std::vector<std::string> paths;
    std::error_code ec;
    if (fs::is_directory(vdir, ec)) {
      for (const auto& entry : fs::directory_iterator(vdir, ec)) {
        if (std::regex_match(entry.path().filename().string(), shard_name)) paths.push_back(entry.path().string());
      }
    }
    std::sort(paths.begin(), paths.end());
    if (paths.empty()) {
      throw std::runtime_error("The sweep variant " + v.name + " has no shard results in '" + vdir.string() +
                               "' (results.shard-I-of-N.h5); run its shards with `vodoe sweep --shard I/N --out " + dir +
                               "` first.");
    }
    std::vector<doe::CampaignResults> shards;
    for (const std::string& p : paths) shards.push_back(results::ReadCampaignHdf5(p));
    // A missing flight is named by the sweep shard that flies it (doe/sweep.h), which is not the
    // variant's own campaign shard index.
    if (offsets.empty()) offsets = doe::VariantFlightOffsets(sweep, shards.front().campaigns);
    doe::CampaignResults m = results::MergeCampaignShards(shards, paths, offsets[vi]);
    if (m.scenario_text != v.scenario.text) {
      throw std::runtime_error("The shards in '" + vdir.string() + "' were not run from the variant " + v.name +
                               " of the sweep in '" + SweepManifestPath(dir) + "'.");
    }
    m.anova = doe::AnalyzeCampaigns(v.scenario, v.design, m.flights);
    shard_files += paths.size();
    flights += m.flights.size();
    merged.push_back(std::move(m));
  }
  // Written once every variant has merged: a variant whose shards are missing must not leave the
  // earlier variants' files in --out as if the merge had half succeeded.
  for (std::size_t vi = 0; vi < sweep.variants.size(); ++vi) {
    const doe::SweepVariant& v = sweep.variants[vi];
    const fs::path target = fs::path(out_dir) / v.name;
    std::error_code ec;
    fs::create_directories(target, ec);
    if (ec) throw std::runtime_error("Cannot create the output directory '" + target.string() + "' (" + ec.message() + ").");
    results::WriteCampaignHdf5((target / "results.h5").string(), merged[vi]);
    if (!no_report) {
      results::ReportOptions report;
      report.alpha = v.scenario.analysis.anova.alpha;
      results::WriteReport(merged[vi], target.string(), report);
    }
  }
  WriteSweepManifest(out_dir, scenario);
  const SweepOutputs o = WriteSweepOutputs(sweep, merged, out_dir, !no_report);
  if (json) {
    nlohmann::ordered_json j = {{"dir", dir}, {"out", out_dir}, {"variants", sweep.variants.size()},
                                {"shard_files", shard_files}, {"flights", flights},
                                {"summary_csv", o.summary_csv}, {"summary_h5", o.summary_h5},
                                {"report", o.report.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(o.report)}};
    out << j.dump(2) << "\n";
  } else {
    out << "merged the sweep " << sweep.name << ": " << sweep.variants.size() << " variants, " << flights
        << " flights from " << shard_files << " shard files into " << out_dir << "\nwrote " << o.summary_csv << ", "
        << o.summary_h5 << (o.report.empty() ? "" : " and " + o.report) << "\n";
  }
  return 0;
}

}  // namespace vodoe::cli
