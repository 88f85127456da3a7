// The test that analysis.anova asks for (test: f | permutation | tobit | wild, weights: none | fit_se),
// applied to one campaign's response: the table of every ANOVA source with its F (or the test's
// statistic on the F scale) and p. The campaign ANOVA of `vodoe run` (AnalyzeCampaigns), the Monte
// Carlo of `vodoe power` and `vodoe plan`, and the null-source calibration all go through it, so
// that what the power study measures is the test the campaign will use.
//
//   CampaignTest test(scenario.analysis.anova, model, StrataOf(design), scenario.seed);
//   CampaignTestResult r = test.Analyze(y, se, {}, {.response = j, .campaign = c});
//   r.ok;  r.table.sources[t].p;
//
// What each test is (and its estimation/ file):
//   f            the least-squares Type I/II/III F test (estimation/linear_model/anova.h);
//   f + fit_se   the Type III F test of the weighted fit, w = 1/SE² of each flight's fitted term
//                (estimation/linear_model/weighted_anova.h; the SE rule in FitSeWeights);
//   permutation  Freedman–Lane, within the design's blocks (estimation/linear_model/permutation_anova.h,
//                doe/permutation_draws.h);
//   tobit        the left-censored normal model at 0 with the scale model of analysis.anova.scale
//                (log σ_i on the main effects of the chosen factors), Type III LR referred to a
//                parametric bootstrap under each reduced fit (analysis.anova.bootstrap draws from
//                doe/bootstrap_draws.h) or, with bootstrap 0, to F on the F scale
//                (estimation/linear_model/censored_regression.h, heteroscedastic_censored_regression.h);
//   wild         the HC2/HC3 Wald statistic of each Type III term referred to its wild restricted
//                bootstrap (analysis.anova.hc, auxiliary, bootstrap; estimation/linear_model/
//                wild_bootstrap_anova.h, the multipliers from doe/wild_bootstrap_draws.h); the table's
//                f is W/df_t (the Wald statistic on the F scale). Blocks are not terms of the model
//                (as for f), and the multipliers are drawn per run: the errors are taken to be
//                independent, of any variance.
// The table's ss and ms are the least-squares ones (weighted with fit_se) for every test; f and p
// are the test's. residuals and fitted are those of the unweighted least-squares fit.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "doe/analysis_spec.h"
#include "doe/campaign_result.h"
#include "doe/design.h"
#include "doe/permutation_draws.h"
#include "estimation/linear_model/anova.h"
#include "estimation/linear_model/permutation_anova.h"
#include "estimation/linear_model/wild_bootstrap_anova.h"

namespace vodoe::doe {

struct CampaignTestResult {
  bool ok = false;
  std::string error;                 // why not (a Tobit fit without a maximum, …)
  estimation::AnovaTable table;
  int failed_draws = 0;              // tobit bootstrap draws without a maximum, wild draws without a defined W*,
                                     // over the sources (each counted as ≥ the observed statistic)
};

class CampaignTest {
 public:
  // strata: per run of the model's design, its stratum for the permutations (StrataOf).
  // Throws std::invalid_argument as PermutationAnova (a test other than f on Type I/II sums), and
  // for a tobit scale factor that is not a main effect of the model.
  CampaignTest(const AnalysisSpec::Anova& spec, const estimation::AnovaModel& model, std::vector<int> strata,
               std::uint64_t seed);

  // The ordinary F test without weights: AnovaModel::AnalyzeMany gives the same p in bulk.
  bool Plain() const { return spec_.test == AnovaTest::kF && spec_.weights == AnovaWeights::kNone; }

  // y: one finite value per run. se: per run the standard error of y (NaN where unknown); read
  // only with weights fit_se (may be empty otherwise). limits: the censoring bound per run for
  // tobit (empty: 0 everywhere). key: the permutations' stream (seed and runs filled in here).
  CampaignTestResult Analyze(const Eigen::VectorXd& y, const Eigen::VectorXd& se, const Eigen::VectorXd& limits,
                             PermutationKey key) const;

  const AnalysisSpec::Anova& Spec() const { return spec_; }

 private:
  AnalysisSpec::Anova spec_;
  estimation::AnovaModel model_;
  std::vector<int> strata_;
  std::uint64_t seed_ = 0;
  std::optional<estimation::PermutationAnova> permutation_;
  std::optional<estimation::WildBootstrapAnova> wild_;
  Eigen::MatrixXd scale_design_;  // tobit: z of log σ_i = z_i'γ (empty: one σ)
};

// The scale design of test tobit for `model`: the intercept and the effect-coded columns of the
// main effects that spec.scale chooses (empty for common). Throws std::invalid_argument naming a
// factor of spec.scale_factors that is not a main effect of the model.
Eigen::MatrixXd TobitScaleDesign(const AnalysisSpec::Anova& spec, const estimation::AnovaModel& model);

// The blocks of the design's runs, in run-sheet order: the permutation strata.
std::vector<int> StrataOf(const Design& design);

// The standard error of response `index` (ResponseNames) in one flight: the Allan fit's SE of the
// noise term; NaN for a term at its bound, a failed fit and the model characteristics.
double ResponseStandardError(const FlightResult& flight, estimation::NoiseModelKind model, std::size_t index);

// The weights 1/SE² of one campaign's response. A run without a finite positive SE (its term at
// the bound 0: the fit could not resolve it) gets the campaign's largest SE — the least weight
// any run has, not an infinite one; when no run has an SE, every weight is 1 (ordinary least squares).
Eigen::VectorXd FitSeWeights(const Eigen::VectorXd& se);

}  // namespace vodoe::doe
