// The summary of a scenario sweep (doe/sweep.h) across its variants: per variant, response and
// ANOVA source the rejection rate over the Monte Carlo campaigns (the power where the truth has
// the effect, the type-I error where it has not) with its Monte Carlo standard error, and per
// variant and response the error of the fitted value against the truth (bias, RMSE, absolute and
// relative) — the numbers `vodoe sweep` writes to DIR/summary.csv and DIR/summary.h5 and draws on
// the sweep's report page (results/sweep_report.h).
//
//   std::vector<doe::CampaignResults> runs = …;               // one per variant, in sweep order
//   SweepSummary s = SummarizeSweep(sweep, runs);
//   WriteSweepSummaryCsv("out/summary.csv", s);  WriteSweepSummaryHdf5("out/summary.h5", s);
//
// Rejection rates are results/report_statistics.h's RejectionRates at each variant's own
// analysis.anova.alpha (binomial se √(p(1−p)/n), Wilson 95 % interval), truth from TruthEffects.
// The error of a response is taken over the completed flights with a finite value: for a fitted
// noise term (N_x, …) whose truth is known, bias = mean(fit − truth), rmse = √mean((fit − truth)²),
// and rel_bias, rel_rmse the same of fit/truth − 1 over the flights with truth > 0. The identified
// models' characteristics Δσ_B and σ_G1..3 max have a truth when the state-space model is the
// only error component (the characteristics of its matrices at the run's TAV, D = 0): then their
// bias and RMSE are given the same way; otherwise (and always for e_max, a function of the
// flight's samples) only mean and sd.
//
// summary.csv: one row per variant × response × source (a response with no analysable ANOVA has
// one row with an empty source), columns
//   variant, <one per axis, its label>, response, source, truth, analysed, rejected, power, mc_se,
//   power_low, power_high, flights, mean, sd, bias, rmse, rel_bias, rel_rmse, null_cause, calibration,
//   artefact_z
// numbers with 17 significant digits (they read back to the same doubles), unknown ones empty.
// summary.h5: attrs format="vodoe-sweep-summary", version=1, scenario_name, zip (0/1), campaigns;
//   /axes key, label (A strings); /variants name (V strings), values (V × A strings), seed (V
//   uint64), alpha, flights, not_completed, ident_failed (V); /rows the CSV's columns, one dataset
//   each (R): variant (int, 0-based), response, source, truth, null_cause (strings), analysed, rejected,
//   flights (int), the rest float64 with NaN.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "doe/campaign_result.h"
#include "doe/sweep.h"

namespace vodoe::results {

struct SweepRow {
  int variant = 0;            // index into SweepSummary::variants
  std::string response;
  std::string source;         // empty: the response had no analysable ANOVA
  std::string truth;          // "active", "null", "unknown"
  int analysed = 0, rejected = 0;
  double power = 0.0, mc_se = 0.0, power_low = 0.0, power_high = 0.0;
  int flights = 0;            // flights with a finite value of the response
  double mean = 0.0, sd = 0.0;
  double bias = 0.0, rmse = 0.0, rel_bias = 0.0, rel_rmse = 0.0;  // NaN when the truth is unknown
  // A null source (truth "null"): "none" when its rate is within Monte Carlo error of alpha, else
  // the cause (doe::NullSourceCauseName); empty for other rows. calibration: its rejection rate on
  // cell-centred data; artefact_z: the fitted-mean contrast against the truth over its SE (NaN
  // where not computed). doe/null_source_checks.h.
  std::string null_cause;
  double calibration = std::numeric_limits<double>::quiet_NaN();
  double artefact_z = std::numeric_limits<double>::quiet_NaN();
};

struct SweepVariantInfo {
  std::string name;
  std::vector<std::string> values;  // per axis
  std::uint64_t seed = 0;
  double alpha = 0.05;
  int flights = 0, not_completed = 0, ident_failed = 0;
};

struct SweepSummary {
  std::string scenario;
  bool zip = false;
  int campaigns = 0;
  std::vector<doe::SweepAxis> axes;
  std::vector<SweepVariantInfo> variants;
  std::vector<SweepRow> rows;       // variant-major, then response (ResponseNames order), then source
};

// `results[v]` are the merged (or unsharded) results of sweep.variants[v], with their ANOVAs.
// Throws std::invalid_argument when the counts differ or a variant's results are of another scenario.
SweepSummary SummarizeSweep(const doe::Sweep& sweep, const std::vector<doe::CampaignResults>& results);

// Both written beside the target and renamed into place; std::runtime_error naming the path.
void WriteSweepSummaryCsv(const std::string& path, const SweepSummary& summary);
void WriteSweepSummaryHdf5(const std::string& path, const SweepSummary& summary);

// The CSV text (what WriteSweepSummaryCsv writes).
std::string SweepSummaryCsv(const SweepSummary& summary);

}  // namespace vodoe::results
