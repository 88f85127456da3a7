// The files of a sweep directory (`vodoe sweep --out DIR`, `vodoe merge DIR`): DIR/sweep.json —
// the sweep's scenario text and source, from which every variant is derived again — the variants'
// directories DIR/<variant>/ with their results files, and the summary DIR/summary.csv,
// DIR/summary.h5 and DIR/report.html.
//
//   WriteSweepManifest("runs/s", scenario);               // every shard writes the same one
//   doe::Scenario s = ReadSweepManifest("runs/s");         // `vodoe merge runs/s`
//   SweepOutputs o = WriteSweepOutputs(sweep, results, "runs/s", true);
//
// sweep.json: {"format":"vodoe-sweep","version":1,"name":…,"source":…,"scenario_text":…}.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "doe/campaign_result.h"
#include "doe/scenario.h"
#include "doe/sweep.h"

namespace vodoe::cli {

// DIR/sweep.json.
std::string SweepManifestPath(const std::string& dir);
// Writes DIR/sweep.json (beside and renamed); when it exists with the same scenario it is left as
// it is, and when it holds another scenario that is an error (one directory, one sweep).
void WriteSweepManifest(const std::string& dir, const doe::Scenario& scenario);
// The scenario a sweep directory was run from; std::runtime_error naming the file when it is
// missing or damaged.
doe::Scenario ReadSweepManifest(const std::string& dir);

// The stem of a variant's results files: "results", or "results.shard-I-of-N" (1-based I, the
// sweep shard).
std::string SweepResultsStem(int shard_index_1based, int shard_count);

struct SweepOutputs {
  std::string summary_csv, summary_h5, report;  // report empty when not written
};
// The summary of the variants' results into DIR (doe/sweep.h, results/sweep_summary.h) and,
// when `report`, DIR/report.html.
SweepOutputs WriteSweepOutputs(const doe::Sweep& sweep, const std::vector<doe::CampaignResults>& results,
                               const std::string& dir, bool report);

// `vodoe merge DIR --out MERGED` of a sweep directory: every variant's shard files
// DIR/<variant>/results.shard-*-of-N.h5 merged (results::MergeCampaignShards), the ANOVAs
// recomputed, MERGED/<variant>/results.h5 (and its report unless no_report) and the summary in
// MERGED — the same files, bit for bit, as a one-process `vodoe sweep`.
int RunSweepMerge(const std::string& dir, const std::string& out_dir, bool no_report, bool json, std::ostream& out);

}  // namespace vodoe::cli
