// What a rejection of a null source means: for an ANOVA source that the generator holds at no
// effect, whose Monte Carlo rejection rate is not the nominal α, which of two causes makes it so —
// the F test itself (miscalibrated: it rejects at the wrong rate even where no mean differs) or
// the estimator (an artefact: the *fitted* cell means differ along the factor although the true
// ones do not, so the test correctly finds a difference that is not an effect on the VO noise).
//
//   std::vector<RejectionCount> c = CellCentredRejections(model, cell_of_run, analysed, alpha);
//   FittedContrast a = FittedMeanContrast(model, term, cell_of_run, pilot_cells);
//   NullSourceCheck check = DiagnoseNullSource(analysed, rejected, c[term], a, alpha);
//   check.flagged;  check.cause;  check.explanation;   // "estimator artefact: …"
//
// Calibration (the test). Every campaign's responses on the analysed scale (after the transform)
// are cell-centred: each value minus the mean of its cell pooled over every campaign, so every
// cell keeps its spread and the shape of its distribution but loses its mean; every null
// hypothesis is then true (to within the pooled means' own error, 1/(M·r) of a cell's variance),
// and the share of campaigns whose F test still rejects at α is the test's actual size under the
// data's heteroscedasticity and non-normality. On normal homoscedastic data it is α exactly.
//
// Artefact (the estimator). For a source of one degree of freedom (two-level factors) the
// standard 2^k effect of the pilot's fitted cell means, ē(+) − ē(−) over the cells where the
// term's sign (Yates: low level −, high level +, products for interactions) is + and −, the same
// contrast of the true cell values (0 for a null source), and z = (fit − truth) / SE with
// SE² = Σ_c w_c² s_c² / n_c (w_c = ±2/C, s_c² and n_c the cell's own variance and count: unequal
// variances are not pooled). For a source of more degrees of freedom the Wald statistic
// W = d' (L D L')⁻¹ d of the term's coded columns L over the cells, d = L (m̂ − m), D = diag(s_c²/n_c),
// referred to χ²(df), and z its normal equivalent Φ⁻¹(1 − p/2) (contrast NaN).
//
// Verdict. A null source is flagged when the Wilson 95 % interval of its rejection rate excludes
// α. The cause: "test miscalibrated" when the interval of the cell-centred rate excludes α too,
// "estimator artefact" when |z| exceeds the two-sided normal quantile at α, "both", or
// "unexplained" (neither: with many null sources one interval in twenty excludes α by chance).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "doe/campaign_result.h"
#include "doe/campaign_runner.h"
#include "doe/design.h"
#include "doe/scenario.h"
#include "estimation/linear_model/anova.h"

namespace vodoe::doe {

class CampaignTest;

// Response `response` (of ResponseNames) of every complete campaign of `flights` on the scale the
// campaign ANOVA analyses (analysis.anova.transform applied, Box–Cox with `lambdas`, or pooled
// over `flights` when null): runs (run-sheet order) × complete campaigns (increasing). A campaign
// with a missing value, or a value the transform cannot take, is a column of NaN. With
// `standard_errors`, the same matrix of each value's ResponseStandardError (doe/campaign_test.h).
Eigen::MatrixXd AnalysedResponseMatrix(const Scenario& scenario, const Design& design,
                                       const std::vector<FlightResult>& flights, std::size_t response,
                                       const BoxCoxLambdas* lambdas = nullptr,
                                       Eigen::MatrixXd* standard_errors = nullptr);

// The generator's value of noise-term response `index` (ResponseNames order: terms outer, axes
// inner) in one flight: the coefficient the fitted term estimates.
double TrueResponseValue(const FlightResult& f, std::size_t index);

struct RejectionCount {
  int analysed = 0;   // campaigns whose ANOVA could be computed
  int rejected = 0;   // of those, with p < alpha
};

// The tests of every term of `model` (in TermNames order) on the cell-centred campaigns:
// responses is runs × campaigns (the analysed scale; a column holding a NaN is a campaign that
// could not be analysed and is skipped, as is a column constant after centring), cell_of_run[i]
// the cell (0 … C−1) of run i. With `test` (doe/campaign_test.h; null: the F test) each centred
// campaign is analysed by that test (column k keyed as campaign k of the calibration's own
// permutation streams), with `standard_errors` (runs × campaigns, as responses) for fit_se
// weights. For tobit the centring is on the latent scale: each cell's mean is the censored-normal
// ML mean of its values pooled over the campaigns (estimation/linear_model/censored_regression.h),
// subtracted from the values and from the bound 0 alike, so a censored value stays censored at
// its shifted bound and every latent cell mean is 0 — the null of the Tobit test. A cell whose
// latent mean has no estimate (too few values above the bound) leaves the calibration empty.
// With fit_se weights the centring is by the weighted cell mean (each campaign's FitSeWeights):
// the weights of a fitted term depend on its value, so the weighted fit estimates other cell
// means than the plain ones, and its null is that they are equal.
// Throws std::invalid_argument when the sizes disagree.
std::vector<RejectionCount> CellCentredRejections(const estimation::AnovaModel& model,
                                                  const std::vector<std::size_t>& cell_of_run,
                                                  const Eigen::MatrixXd& responses, double alpha,
                                                  const CampaignTest* test = nullptr,
                                                  const Eigen::MatrixXd* standard_errors = nullptr);

// The pilot's per-cell summary of one response: every value of each cell over the campaigns.
struct CellSummary {
  std::vector<double> means, variances;  // per cell (variance with n − 1; NaN with fewer than 2)
  std::vector<int> counts;
  std::vector<double> true_values;       // per cell; empty when the truth is unknown
};

struct FittedContrast {
  int df = 0;
  double contrast = 0.0;        // the 2^k effect of the fitted cell means (df 1; NaN otherwise)
  double true_contrast = 0.0;   // the same of the true cell values (NaN when unknown or df > 1)
  double se = 0.0;              // standard error of contrast (df 1)
  double z = 0.0;               // (contrast − true_contrast) / se; df > 1: the Wald test's normal equivalent
  double wald_p = 0.0;          // two-sided p of "the fitted means have no contrast beyond the truth's"
};

// The contrast of term `term` of `model` (see the header) over the cells; all NaN when the truth
// is unknown (an artefact is a difference from the truth) or a cell has no variance.
FittedContrast FittedMeanContrast(const estimation::AnovaModel& model, std::size_t term,
                                  const std::vector<std::size_t>& cell_of_run, const CellSummary& cells);

enum class NullSourceCause { kNone, kMiscalibrated, kArtefact, kBoth, kUnexplained };
// "none" | "test miscalibrated" | "estimator artefact" | "test miscalibrated and estimator artefact" | "unexplained"
const char* NullSourceCauseName(NullSourceCause cause);

struct NullSourceCheck {
  bool computed = false;            // the source is null in the truth and the checks ran
  double rate = 0.0, rate_low = 0.0, rate_high = 0.0;           // observed rejection rate, Wilson 95 %
  RejectionCount centred;                                       // the F test on cell-centred data
  double calibration = 0.0, calibration_low = 0.0, calibration_high = 0.0;  // its rate, Wilson 95 %
  FittedContrast artefact;
  bool flagged = false;             // the observed rate's interval excludes alpha
  NullSourceCause cause = NullSourceCause::kNone;
  std::string explanation;          // one sentence: what the rejection rate means
};

// What usually makes an estimator artefact, and what it is on the thesis (measured, bench/RESULTS.md
// Session 10): the sentence that ends an artefact's explanation and the pages' notes on it.
std::string ArtefactCause();

// The verdict of one null source (see the header). `source` names it in the explanation.
NullSourceCheck DiagnoseNullSource(const std::string& source, int analysed, int rejected, const RejectionCount& centred,
                                   const FittedContrast& artefact, double alpha);

// The checks of the null sources `sources` of response `response` (of ResponseNames) over the
// complete campaigns of one campaign run — the report of `vodoe run`, a variant of `vodoe sweep`:
// observed[k] the campaigns analysed and rejected for sources[k] (the run's own ANOVAs), the
// calibration on the run's cell-centred campaigns with the run's ANOVA model, the artefact from
// every flight of each cell against the generator's truth. One check per source; computed = false
// for a source the model lacks or when the response's truth is not known in every flight.
std::vector<NullSourceCheck> CheckNullSourcesOfRun(const Scenario& scenario, const Design& design,
                                                   const std::vector<FlightResult>& flights, std::size_t response,
                                                   const std::vector<std::string>& sources,
                                                   const std::vector<RejectionCount>& observed, double alpha);

}  // namespace vodoe::doe
