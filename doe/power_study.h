// The power study of a scenario (`vodoe power`): before a campaign is flown, for every response
// of the campaign analysis and every ANOVA source, the probability that the campaign's F test
// rejects "no effect" at the scenario's analysis.anova.alpha, as a function of the replicates per
// cell r — by Monte Carlo on the simulator (the truth known) and analytically from the noncentral
// F distribution — and the smallest r that reaches a target power.
//
//   PowerStudyOptions o{.replicates = {1, 2, 3, 4}, .campaigns = 100, .threads = 2};
//   PowerStudy study = RunPowerStudy(scenario, o, nullptr);
//   const SourcePower& s = study.responses[0].sources[1];      // N_x, tav
//   s.points[2].mc_power;  s.points[2].power;  s.mc_needed;  s.truth;
//
// Monte Carlo. For each r the scenario's design is rebuilt with design.replicates = r (all else
// kept; a design blocked by replicate stays blocked by replicate), M campaigns of it are flown
// and analysed (RunFlights, AnalyzeCampaigns), and the power of a source is the share of the
// analysable campaigns whose p < alpha, with its Wilson score 95 % interval. For a source with no
// true effect that share is the type-I error rate. Flights are shared between the r: a flight is
// a pure function of (seed, design point, stream replicate c·stride + q), so the flights of M
// campaigns of the r-replicate design are a subset of those of the r_max design (with equal
// strides, i.e. without centre points); they are flown once and handed to RunFlights of each r as
// finished flights (RegroupFlights), and only what is not there is flown. The estimates at
// different r are then positively correlated (common random numbers), which makes the curves
// smoother; each one is still an unbiased binomial estimate. Aggregation runs in (r, campaign,
// response, source) order over flights keyed by (design point, stream replicate), so the numbers
// are the same on any thread count. Memory: each flight is kept as it finishes as the few numbers
// the study reads, in flat arrays (the studied responses' values, its key and duration: 8 bytes a
// response and ≈ 40 more; the truths once per design point), never as a FlightResult, and each
// campaign's test of each source as one byte (p < α) — so the memory of `vodoe power` and `vodoe
// plan` grows by well under 1 kB a flight (bench/RESULTS.md, session 9).
//
// The test. The Monte Carlo campaigns, the cell-centred calibration and AnalyzeCampaigns all
// analyse with the scenario's analysis.anova.test and weights (doe/campaign_test.h): the power
// and type-I error the study reports are those of the test the campaign will use.
//
// Null sources (doe/null_source_checks.h): for every source without a true effect, at every r, the
// F test's rejection rate on the cell-centred campaigns (the test's calibration) and the pilot's
// fitted-mean contrast against the truth (the estimator's artefact), the flag and its cause
// (PowerPoint::null_check), and per r the share of campaigns in which at least one null source of
// any studied response is significant (PowerStudy::any_null). analysis.anova.transform log or
// boxcox is refused (std::invalid_argument, one line naming the key) when a studied response has
// values ≤ 0 in the flights (a fitted term at its bound 0): it could not be applied to them.
//
// Analytic power (noncentral F; Montgomery, Design and Analysis of Experiments, 8th ed., §3.7.1
// and §5.3.5; Cohen 1988 §8). The pilot is the r_max Monte Carlo run itself: its M·r_max flights
// per cell are independent replicates of the cell, so the most precise pilot there is at no extra
// flights. Per response: the cell means m_c and the pooled within-cell variance σ² (df = Σ(n_c−1))
// of the estimated response. For the r-replicate design, with its own ANOVA model (auto resolved
// per design, as the analysis does), the noncentrality of source t is
//   λ_t(r) = SS_t(y = m_c repeated on every run of cell c) / σ²   − r·df_t / n̄,
// SS_t the design's Type I/II/III sum of squares of the exact-mean response (which is λσ² for an
// exact mean); the second term removes the bias E[SS_t(m̂)] − SS_t(m) = σ² r df_t / n̄ of cell
// means estimated from n̄ (harmonic mean of n_c) flights, and λ is floored at 0. Then
//   power = P(F'(df_t, df_E, λ_t) > F_{1−α}(df_t, df_E)),
// df_E the error df of the r-design. The variant with the TRUE cell means (the generator's
// coefficients, for the noise-term responses whose truth is known) and the pilot σ² is the power
// the test would have if the estimator were unbiased.
// What the analytic form assumes and the Monte Carlo does not: normal, homoscedastic errors
// (the per-cell variances of a fitted noise term are far from equal: see cell_variance_ratio),
// and an error mean square free of lack of fit. When the cell means have interactions the model
// leaves out (e.g. 3-way terms in a 2-way model), they inflate MS_E (a doubly noncentral F);
// lambda_error = SS_E(cell means)/σ² reports how much, and the analytic power ignores it.
//
// True effect. For a noise-term response whose truth is known in every flight (the noise
// component is the only error component), the true cell values are the generator's coefficients
// (after the non-positive policy). A source has a true effect when the ANOVA of those values
// under the analysis model gives it a sum of squares above 1e-10 of their corrected total (a
// relative round-off bound: a null contrast computes to ~1e-16 of the values, its square far
// below); with two-level factors this is exact whatever the models (any function of the cells
// decomposes into orthogonal contrasts), so the |N| of the non-positive policy or the YF split
// of the thesis models are covered. The model characteristics (dsigma_B, …, e_max) have no
// known truth: truth = kUnknown. Note that a source null in the truth can still be rejected more
// often than alpha when the estimator's bias depends on that factor (e.g. through the flight
// length, which depends on TAV); the pilot-mean analytic power shows that too.
#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "doe/campaign_result.h"
#include "doe/design.h"
#include "doe/null_source_checks.h"
#include "doe/scenario.h"
#include "doe/study_spec.h"

namespace vodoe::doe {

enum class TrueEffect { kUnknown, kNo, kYes };
const char* TrueEffectName(TrueEffect t);  // "unknown" / "no" / "yes"

// One source at one replicate count.
struct PowerPoint {
  int replicates = 0;
  bool in_model = false;   // the source is a term of the r-design's ANOVA model
  std::string note;        // why there is no number (not in the model, no error df, …)
  // Monte Carlo over the campaigns.
  int analysed = 0;        // campaigns whose ANOVA of the response could be computed
  int rejected = 0;        // of those, with p < alpha
  double mc_power = 0.0, mc_low = 0.0, mc_high = 0.0;  // rejected/analysed, Wilson 95 %; NaN if none
  // Analytic (noncentral F) from the pilot's cell means, and from the true cell values.
  double df1 = 0.0, df2 = 0.0;
  double lambda = 0.0, power = 0.0;
  double lambda_true = 0.0, power_true = 0.0;  // NaN when the truth is unknown
  // For a source without a true effect (TrueEffect::kNo): what its rejection rate means — the
  // test's calibration on cell-centred data against the estimator's artefact in the fitted
  // means (doe/null_source_checks.h); computed = false otherwise.
  NullSourceCheck null_check;
};

struct SourcePower {
  std::string source;                  // "tav", "height*yf"
  TrueEffect truth = TrueEffect::kUnknown;
  double true_ss_share = 0.0;          // SS_t / SS_total of the true cell values (NaN if unknown)
  std::vector<PowerPoint> points;      // one per PowerStudyOptions::replicates, ascending
  // Smallest r reaching the target; 0 when none does (within the list for MC, within
  // 1..analytic_max_replicates for the analytic forms).
  int mc_needed = 0;
  int analytic_needed = 0;
  int analytic_true_needed = 0;
};

// The fitted values of a noise-term response against the generator's truth over every completed
// flight of the study whose truth is known: bias and RMSE of fit − truth, and of fit/truth − 1
// over those with truth > 0 (NaN without flights).
struct FitError {
  int flights = 0;
  double bias = 0.0, rmse = 0.0, rel_bias = 0.0, rel_rmse = 0.0;
};

struct ResponsePower {
  std::string response;
  std::size_t index = 0;               // into ResponseNames
  bool truth_known = false;
  // The pilot (the r_max flights): finite values used and missing ones.
  int pilot_values = 0, pilot_missing = 0;
  int pilot_non_positive = 0;          // finite values ≤ 0 (a fitted term at its bound)
  double sigma2 = 0.0;                 // pooled within-cell variance
  double sigma2_df = 0.0;
  double cell_variance_ratio = 0.0;    // largest / smallest within-cell variance
  double lambda_error = 0.0;           // SS_E(cell means)/σ² of the r_max design: lack of fit
  std::vector<double> cell_means;      // per design point of the r_max design
  std::vector<double> cell_variances;  // within-cell variance per design point (NaN below 2 values)
  std::vector<int> cell_counts;        // finite values per design point
  std::vector<double> true_values;     // per design point; empty when the truth is unknown
  FitError fit_error;                  // flights 0 when the truth is unknown
  std::vector<SourcePower> sources;    // union of the sources of every r's model, in model order
  std::string error;                   // non-empty: the pilot could not estimate σ² (why)
};

struct PowerStudy {
  std::string scenario;
  double alpha = 0.05;
  double target = 0.8;
  int campaigns = 0;
  std::vector<int> replicates;         // ascending
  std::vector<std::string> models;     // the ANOVA model of each r ("main", "2way", "full")
  std::vector<double> error_df;        // its error df (0: cannot be tested)
  int pilot_replicates = 0;            // r of the pilot
  std::size_t flights = 0;             // flights simulated
  std::vector<ResponsePower> responses;
  // Per replicate count: the campaigns in which at least one null source (TrueEffect::kNo) of
  // any studied response is significant, among those where every studied response was analysed
  // — the chance that a campaign of that design reports a spurious effect.
  std::vector<RejectionCount> any_null;
  std::map<int, double> mean_duration; // design point → mean simulated duration of its flights, s
};

// The scenario's design with `replicates` per cell (a design blocked by replicate, blocks =
// replicates > 1, stays so). Throws std::invalid_argument naming r when it cannot be built.
// With design.replicates.cells, `replicates` replaces the default count, the rules' counts stay,
// and blocks by replicate follow the largest count of the result.
Design ReplicatedDesign(const Scenario& scenario, int replicates);

// The most runs any cell has under `spec` (design.replicates, or the largest count of the
// design.replicates.cells rules and the default), and whether the scenario's blocks are one per
// replicate of that count (blocks = that count > 1): the designs the power study and the plan
// derive from the scenario keep such blocks, one per replicate of their own largest count.
int LargestCellCount(const Scenario& scenario, const DesignSpec& spec);
bool BlocksByReplicate(const Scenario& scenario);

// The flights of `from` (any number of campaigns of that design) that are also flights of
// `campaigns` campaigns of `to` — the same design point and stream replicate — relabelled as
// flights of `to` (campaign, run, replicate), sorted by (campaign, run).
std::vector<FlightResult> RegroupFlights(const Design& from, const std::vector<FlightResult>& flights, const Design& to,
                                         int campaigns);

// The number of distinct flights RunPowerStudy simulates (for a progress display).
std::size_t PowerStudyFlightCount(const Scenario& scenario, const PowerStudyOptions& options);

// Flies everything and analyses it (AnalyzePowerStudy). `on_flight_done` as in RunFlights.
PowerStudy RunPowerStudy(const Scenario& scenario, const PowerStudyOptions& options,
                         const std::function<void(const FlightResult&)>& on_flight_done);

// The study from flights already flown: flights[i] = the M campaigns of designs[i] =
// ReplicatedDesign(scenario, options.replicates[i]) (sorted replicates), complete. Works on any
// FlightResult vector (synthetic ones in tests). Throws std::invalid_argument when the sizes
// disagree or a response name is unknown.
PowerStudy AnalyzePowerStudy(const Scenario& scenario, const PowerStudyOptions& options,
                             const std::vector<Design>& designs, const std::vector<std::vector<FlightResult>>& flights);

// ---- the parts, for tests and tools

// Wilson score interval of k successes in n trials at normal quantile z; {NaN, NaN} for n = 0.
struct Interval {
  double low = 0.0, high = 0.0;
};
Interval WilsonInterval(int k, int n, double z = 1.959963984540054);

// P(F'(df1, df2, λ) > F_{1−α}(df1, df2)) (Boost.Math non_central_f; λ = 0: alpha). NaN for df2 ≤ 0.
double NoncentralFPower(double df1, double df2, double lambda, double alpha);

// The smallest replicates[i] with power[i] ≥ target (NaN never counts); 0 when none.
int SmallestReplicates(const std::vector<int>& replicates, const std::vector<double>& power, double target);

}  // namespace vodoe::doe
