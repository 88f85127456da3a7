// The numbers behind the figures and tables of the campaign report (results/report.h): main
// effects over the Monte Carlo campaigns, effect estimates of two-level designs with Lenth's
// pseudo standard error and the normal scores of a Daniel plot, how often each ANOVA source was
// significant, the error of the fitted noise terms against the truth, and the per-term
// components of a fitted Allan deviation. Pure functions of doe::CampaignResults: no files, no
// gnuplot, so each is tested on small campaigns built by hand.
//
//   CampaignResults r = ReadCampaignHdf5("out/results.h5");
//   MainEffects m = ComputeMainEffects(r, 0);                 // N_x at each level of each factor
//   EffectEstimates e = EstimateEffects(r, 0, 0, AnovaTerms(r));  // campaign 1, N_x
//   LenthMargins l = LenthPse(e.Estimates());                 // reference line of the Daniel plot
//   RejectionTable t = RejectionRates(r, 0.05);               // power / type-I error per source
//   std::vector<BiasSummary> b = NoiseTermBias(r);            // fit/truth − 1 per term and axis
//
// Conventions: a "response" is an index into doe::ResponseNames(results.noise_model) and its
// value is doe::ResponseValue (NaN when missing); campaigns are 0-based here and in the
// report's text; centre runs (level_index −1) take no part in main effects or effects.
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "doe/campaign_result.h"
#include "doe/null_source_checks.h"
#include "estimation/allan/noise_terms.h"
#include "estimation/linear_model/model_terms.h"

namespace vodoe::results {

// ---- Main effects --------------------------------------------------------------------------

// The mean of one response at each level of one factor: per campaign (the mean over that
// campaign's runs at the level, ignoring missing values) and, over the campaigns that have a
// value there, their mean and sample standard deviation (the error bars of the main-effects plot).
struct FactorLevelMeans {
  std::string factor;                    // factor name
  std::string unit;                      // its unit ("" for qualitative factors)
  std::vector<std::string> levels;       // level labels, in scenario order
  // [level][k]: mean in the k-th campaign of `MainEffects::campaigns`; NaN when no run of that
  // campaign at that level has a value.
  std::vector<std::vector<double>> per_campaign;
  std::vector<double> mean;              // [level] over campaigns with a value (NaN if none)
  std::vector<double> sd;                // [level] sample sd over them (NaN below 2 campaigns)
  std::vector<int> count;                // [level] campaigns with a value
};

struct MainEffects {
  std::string response;
  std::vector<int> campaigns;            // 0-based campaigns present in the flights, ascending
  std::vector<FactorLevelMeans> factors; // in design factor order
};

// Throws std::out_of_range naming the response index when it is not one of ResponseNames.
MainEffects ComputeMainEffects(const doe::CampaignResults& results, std::size_t response);

// ---- Effects of two-level designs, Lenth's PSE, normal scores ------------------------------

// The terms of the campaign ANOVA (results.anova_model over the design's factor names), the
// terms whose effects the report estimates and plots.
estimation::ModelTerms AnovaTerms(const doe::CampaignResults& results);

struct Effect {
  std::string term;        // "height", "height*tav"
  double estimate = 0.0;   // contrast / (n/2) = mean(y | sign +1) − mean(y | sign −1)
};

// The effect estimates of one response in one campaign: each factor's first level (in scenario
// order) is coded −1 and its second +1, a term's sign is the product of its factors' codes
// (Montgomery, Design and Analysis of Experiments, 8th ed., §6.2–6.3), and its effect is
// Σ sign·y / (n/2) over the n non-centre runs.
struct EffectEstimates {
  std::string response;
  int campaign = 0;
  bool ok = false;         // false: not estimable here; `error` says why
  std::string error;
  std::vector<Effect> effects;  // in model order
  std::vector<double> Estimates() const;
};

// Never throws for data problems (a factor with more than two levels, a missing run or value):
// those give ok = false with the reason, so the report can say it; an unknown response index or
// a term naming a factor the design does not have throws std::out_of_range.
EffectEstimates EstimateEffects(const doe::CampaignResults& results, int campaign, std::size_t response,
                                const estimation::ModelTerms& terms);

// Lenth's (1989) robust standard error of m effect estimates c_j (Technometrics 31(4), 469–473):
//   s0 = 1.5 · median |c_j|,   PSE = 1.5 · median{ |c_j| : |c_j| < 2.5 s0 },
//   ME = t_{1−α/2, d} · PSE,   SME = t_{γ, d} · PSE with γ = (1 + (1−α)^{1/m}) / 2, d = m/3
// (the margin of error and the simultaneous margin of error; the t quantiles are Boost.Math's).
struct LenthMargins {
  double s0 = 0.0;
  double pse = 0.0;
  double d = 0.0;          // degrees of freedom m/3
  double me = 0.0;
  double sme = 0.0;
};
// Throws std::invalid_argument for fewer than 2 effects, a non-finite one, or alpha outside (0, 1).
LenthMargins LenthPse(const std::vector<double>& effects, double alpha = 0.05);

// One point of a normal probability (Daniel) plot of effects.
struct DanielPoint {
  std::string term;
  double estimate = 0.0;
  double score = 0.0;      // Blom's normal score Φ^{-1}((i − 3/8)/(m + 1/4)) of its rank i
};
// The points sorted by estimate (ties keep model order); the scores come from
// estimation::NormalProbabilityPlot (Blom positions, Boost.Math's normal quantile). Throws
// std::invalid_argument for an EffectEstimates that is not ok or has fewer than 2 effects.
std::vector<DanielPoint> DanielPlot(const EffectEstimates& effects);

// ---- Rejection rates over the Monte Carlo campaigns ----------------------------------------

// A binomial proportion k/n with its standard error sqrt(p(1−p)/n) and the Wilson score interval
// (Wilson 1927; Agresti & Coull 1998) at `confidence` (z from Boost.Math's normal quantile).
// n = 0 gives NaN everywhere. Throws std::invalid_argument for k outside 0..n or confidence
// outside (0, 1).
struct Proportion {
  int successes = 0;
  int trials = 0;
  double rate = 0.0;
  double se = 0.0;
  double low = 0.0, high = 0.0;
};
Proportion BinomialProportion(int successes, int trials, double confidence = 0.95);

// Whether the truth the generator used varies with an ANOVA source: then a rejection rate is the
// empirical power, otherwise the empirical type-I error. Known only for the noise-term responses
// on flights whose truth is known (doe::AxisNoiseResult::truth_known).
enum class TruthEffect { kUnknown, kNull, kActive };
std::string TruthEffectName(TruthEffect effect);  // "unknown", "null (type-I error)", "active (power)"

struct RejectionRate {
  std::string response;
  std::string source;
  Proportion rejected;     // campaigns with p < alpha out of those whose ANOVA of the response is ok
  int not_analysed = 0;    // campaigns whose ANOVA of the response failed (ResponseAnova::ok false)
  TruthEffect truth = TruthEffect::kUnknown;
  // The source's share of the truth's variation, SS_source / SS_total of the true values (η²):
  // how large an effect the power is the power against. NaN when the truth is unknown.
  double truth_share = std::numeric_limits<double>::quiet_NaN();
  // For a null source: what its rate means (doe/null_source_checks.h), filled by
  // AddNullSourceChecks; computed = false otherwise.
  doe::NullSourceCheck null_check;
};

struct RejectionTable {
  double alpha = 0.05;
  std::vector<std::string> responses;    // rows, in ResponseNames order
  std::vector<std::string> sources;      // columns, in model order (those of the first ok ANOVA)
  std::vector<RejectionRate> cells;      // row-major: cells[r * sources.size() + s]
  const RejectionRate& At(std::size_t response, std::size_t source) const;
};

// Counts over results.anova (one entry per complete campaign). Throws std::invalid_argument for
// alpha outside (0, 1).
RejectionTable RejectionRates(const doe::CampaignResults& results, double alpha, double confidence = 0.95);

// Fills RejectionRate::null_check of every null source of `table` (made by RejectionRates from
// `results`): the F test on the run's cell-centred campaigns and the fitted-mean contrast against
// the truth, from the run's scenario (its text in the results, or `scenario` when given, as a sweep
// variant has it). Leaves the checks empty when the scenario cannot be read back.
void AddNullSourceChecks(const doe::CampaignResults& results, RejectionTable& table,
                         const doe::Scenario* scenario = nullptr);

// The truth's effect for a noise-term response (kUnknown for the characteristics, or when some
// flight of the first complete campaign lacks a known truth): the Type III sums of squares of
// the truth values over that campaign's runs, with the ANOVA model's terms; a source whose sum of
// squares exceeds 1e-12 of the total is active.
std::vector<TruthEffect> TruthEffects(const doe::CampaignResults& results, std::size_t response,
                                      const std::vector<std::string>& sources);
// The shares SS_source / SS_total behind TruthEffects (0 for every source when the truth does not
// vary at all; NaN where TruthEffects says unknown).
std::vector<double> TruthShares(const doe::CampaignResults& results, std::size_t response,
                                const std::vector<std::string>& sources);

// ---- Noise-term fits against the truth -----------------------------------------------------

// The noise terms of a model, in ResponseNames order: "N", "K" (nk), + "T_B", "Q_B" (nkgm), + "R".
std::vector<std::string> NoiseTermNames(estimation::NoiseModelKind model);
// The value of the term called `name` (one of NoiseTermNames) in `terms`; throws
// std::invalid_argument naming it otherwise.
double NoiseTermValue(const estimation::NoiseTerms& terms, const std::string& name);
// The unit of a term of an Allan deviation in m: "m·s^½" (N), "m/s^½" (K), "s" (T_B), "m²/s" (Q_B),
// "m/s" (R).
std::string NoiseTermUnit(const std::string& name);

// The relative error fit/truth − 1 of one term on one axis over the completed flights whose
// truth is known and positive and whose fit is finite (an axis without an Allan deviation, τ
// empty, has no fit).
struct BiasSummary {
  std::string term;        // "N", …
  int axis = 0;            // 0, 1, 2 = x, y, z
  std::vector<double> relative_errors;  // one per flight used, in flight order
  int excluded = 0;        // flights left out (not completed, no fit, truth unknown or ≤ 0)
  double mean = 0.0, sd = 0.0, median = 0.0, rmse = 0.0;  // NaN without flights (sd: below 2)
};
// One per term of the model and axis, term-major (N_x, N_y, N_z, K_x, …).
std::vector<BiasSummary> NoiseTermBias(const doe::CampaignResults& results);

// ---- Allan deviation of a fitted model, term by term ---------------------------------------

// σ(τ) in m of each term of `terms` and of their sum, at each τ (s): N²/τ (eq. 2.7), K²τ/3
// (eq. 2.10), the Gauss–Markov form (eq. 2.17), R²τ²/2, total = ModelAvar; each the square root
// of estimation/allan/noise_terms.h's closed form. A term absent from `terms` is 0.
struct AllanComponents {
  std::vector<double> tau, total, white, random_walk, gauss_markov, rate_ramp;
};
AllanComponents AllanFitComponents(const estimation::NoiseTerms& terms, const std::vector<double>& tau);

// `points` log-spaced values from `low` to `high` (both included). Throws std::invalid_argument
// unless 0 < low < high and points ≥ 2.
std::vector<double> LogSpaced(double low, double high, int points);

// ---- Small helpers shared with the report --------------------------------------------------

// Mean, sample standard deviation (NaN below 2 values), median and root mean square of `values`
// (NaN for none).
struct Moments {
  double mean = 0.0, sd = 0.0, median = 0.0, rms = 0.0;
};
Moments SummarizeValues(std::vector<double> values);

// True for a flight the simulator completed (status "completed", sim::FlightStatusName).
bool FlightCompleted(const doe::FlightResult& flight);
// True for a logged flight analysed by `vodoe analyze` (status "logged", doe/logged_campaign.h):
// it is complete as logged, neither simulated nor failed.
bool FlightLogged(const doe::FlightResult& flight);

}  // namespace vodoe::results
