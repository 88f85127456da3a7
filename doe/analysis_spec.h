// The analysis a campaign run applies to every simulated flight and to every campaign — the
// `analysis:` section of a scenario: the Allan-variance estimator, τ grid and noise model of the
// per-axis noise-term fit (thesis section 2.1), the subspace identification of the 3 × 3
// innovation model (section 3.1), and the ANOVA of the responses over the runs of a campaign
// (sections 2.2, 2.3, 3.3).
//
//   analysis:
//     noise_model: nkgm          # nk | nkgm | nkgmr | auto
//     taus: octave               # octave | decade | all
//     estimator: overlapping     # overlapping | non_overlapping
//     ident: {method: po-moesp, order: 3, block_rows: 10, feedthrough: false}
//     # or several identifications per flight, every method × input (the first is the primary):
//     # ident: {methods: [po-moesp, moesp], inputs: [vo_position, true_position], …}
//     # a method may be the user's own: a C++ method registered by name
//     # (doe/identification_method_registry.h) or an external command, run per flight and input
//     # (results/external_ident_method.h):
//     # ident: {methods: [po-moesp, {name: mine, command: [python3, my_ident.py, "{in}", "{out}"],
//     #                              order: 3, timeout: 30}]}
//     anova: {model: auto, sstype: 3, alpha: 0.05, transform: none}   # none | log | boxcox
//     # the test of each source (doe/campaign_test.h): f | permutation | tobit | wild; weights none | fit_se
//     # anova: {test: permutation, permutations: 999}   anova: {test: tobit}   anova: {weights: fit_se}
//     # tobit's scale model and reference distribution: scale: main | common | [factor, …], bootstrap: 199 | 0
//     # anova: {test: tobit, scale: [tav], bootstrap: 199}
//     # the heteroscedasticity-consistent Wald test, wild restricted bootstrap:
//     # anova: {test: wild, hc: hc3, auxiliary: rademacher, bootstrap: 999}
//
//   AnalysisSpec a = ParseAnalysisSpec(root.Child("analysis"));   // or {} for the defaults
//   DescribeAnalysis(a);   // "noise_model=nkgm taus=octave … anova.alpha=0.05"
//
// Every key is optional (the defaults are the thesis' choices); unknown keys and bad values are
// ScenarioErrors naming file:line:column and the key.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "estimation/allan/allan_variance.h"
#include "estimation/allan/noise_fit.h"
#include "estimation/linear_model/anova.h"
#include "estimation/linear_model/hc_wald.h"
#include "estimation/linear_model/response_transform.h"
#include "estimation/subspace/subspace_identification.h"

namespace vodoe::doe {

class YamlReader;

// The terms of the campaign ANOVA (estimation/linear_model/model_terms.h).
enum class AnovaModelChoice {
  kAuto,    // "auto": 2way when it leaves error degrees of freedom in the design, else main
  kMain,    // "main": main effects only (the thesis' 1-way ANOVA)
  kTwoWay,  // "2way": main effects and every two-factor interaction (the thesis' 2-way ANOVA)
  kFull,    // "full": every interaction (needs replicates for error degrees of freedom)
};

// The test of every ANOVA source of a campaign (doe/campaign_test.h).
enum class AnovaTest {
  kF,            // "f": the F test of the (weighted) least-squares Type I/II/III ANOVA
  kPermutation,  // "permutation": Freedman–Lane permutation of the reduced model's residuals (Type III)
  kTobit,        // "tobit": left-censored normal model at the bound 0, Type III likelihood ratios
  kWild,         // "wild": HC2/HC3 Wald statistic of each Type III term, wild restricted bootstrap
};
std::string AnovaTestName(AnovaTest test);        // "f" | "permutation" | "tobit" | "wild"

// The distribution of the multipliers v* of test wild (doe/wild_bootstrap_draws.h).
enum class WildAuxiliary {
  kRademacher,  // "rademacher": ±1 with probability 1/2 (Davidson & Flachaire 2008)
  kWebb,        // "webb": ±√(1/2), ±1, ±√(3/2) with probability 1/6 each (Webb 2013)
};
std::string WildAuxiliaryName(WildAuxiliary auxiliary);   // "rademacher" | "webb"

// The scale model of test tobit: log σ_i = z_i'γ (estimation/linear_model/heteroscedastic_censored_regression.h).
enum class TobitScale {
  kCommon,   // "common": one σ (z = 1), the Tobit model of Tobin 1958
  kMain,     // "main": the intercept and every factor's main-effect columns of the ANOVA model
  kFactors,  // a list of factors: the intercept and those factors' main-effect columns
};
AnovaTest ParseAnovaTest(const std::string& name);  // throws std::invalid_argument naming the word

// The weights of the least-squares ANOVA: none (ordinary) or 1/SE² of each flight's fitted term.
enum class AnovaWeights { kNone, kFitSe };
std::string AnovaWeightsName(AnovaWeights weights);        // "none" | "fit_se"
AnovaWeights ParseAnovaWeights(const std::string& name);   // throws std::invalid_argument naming the word

// The input signal u of an identification: the VO position (the thesis' choice, eq. 3.31: it
// contains the VO error, so the input is correlated with the noise) or the true position.
enum class IdentInput { kVoPosition, kTruePosition };
std::string IdentInputName(IdentInput input);        // "vo_position" | "true_position"
IdentInput ParseIdentInput(const std::string& name);  // throws std::invalid_argument naming the word

// One entry of analysis.ident.methods: a built-in subspace method (moesp, po-moesp,
// indirect-po-moesp), a C++ method registered under `name` (doe/identification_method_registry.h),
// or an external command (`command` not empty) that vodoe runs per flight and input.
struct IdentMethodSpec {
  // The method's name: the group /flights/ident_variants/NAME.INPUT and the bias table's method.
  // Letters, digits, '-' and '_' (it names HDF5 groups and files).
  std::string name{};
  // External methods: the program and its arguments, run without a shell; "{in}" (the series
  // file), "{out}" (the JSON answer to write), "{order}" and "{dir}" (the flight's folder) are
  // replaced in every argument. Empty for built-in and registered methods.
  std::vector<std::string> command{};
  // The model order for this method; 0 = auto, -1 = analysis.ident.order.
  int order = -1;
  // s: an external command still running after this long is killed (its process group), and
  // the flight's identification fails. Raise it for slow tools (Octave starts in about 1 s).
  double timeout = 60.0;

  bool external() const { return !command.empty(); }
  bool operator==(const IdentMethodSpec&) const = default;
};

// The built-in method of that name, or nothing ("mine").
std::optional<estimation::SubspaceMethod> BuiltinSubspaceMethod(const std::string& name);

struct AnalysisSpec {
  // The noise terms fitted to each axis' Allan variance; nkgm (N, K, T_B, Q_B) is the thesis'
  // model without the rate ramp. nkgmr adds R, which the thesis fitted too but which is
  // poorly determined by flights of a minute; nk is the cheapest and most robust. auto fits
  // all three per axis and keeps the one of smallest AICc (estimation/allan/noise_fit.h); the
  // campaign's responses are then every term of nkgmr, 0 where the chosen model lacks it.
  estimation::NoiseModelKind noise_model = estimation::NoiseModelKind::kNKGM;
  // The averaging times of the Allan variance: octave (m = 1, 2, 4, …: about log2(N) points,
  // nearly independent) is what the fit's weights assume best; all costs O(N²) per axis.
  estimation::TauGrid taus = estimation::TauGrid::kOctave;
  // overlapping (every start index, best confidence) or non_overlapping (the thesis' eq. 2.2).
  // The modified Allan variance is not offered: the fit uses the closed forms of the plain one.
  estimation::AllanEstimator estimator = estimation::AllanEstimator::kOverlapping;

  struct Ident {
    // po-moesp (the thesis' MOESP-PO, eq. 3.25–3.30) or moesp (biased under coloured noise):
    // the primary method when it is built in (methods.front()); what logged flights
    // (`vodoe analyze`) are identified with. po-moesp when the primary method is the user's.
    estimation::SubspaceMethod method = estimation::SubspaceMethod::kPoMoesp;
    // Every method to identify each flight with (`methods:`, or `method:` alone); each costs
    // one identification per input per flight. The primary identification (FlightResult::ident,
    // the campaign ANOVA of the characteristics, the predictor cross-validation) is
    // (methods.front(), inputs.front()).
    std::vector<IdentMethodSpec> methods = {IdentMethodSpec{.name = "po-moesp"}};
    // The inputs u to identify with: vo_position (the thesis') and/or true_position.
    std::vector<IdentInput> inputs = {IdentInput::kVoPosition};
    // Model order n; 0 (written "auto" or 0) = the largest logarithmic singular-value gap.
    // The thesis' models have n = 3 (section 3.2: input, state and output are 3-vectors).
    int order = 3;
    // Block rows s of the Hankel matrices (> order). Cost grows as s² per sample.
    int block_rows = 10;
    // false: D = 0, the thesis' choice (section 3.2).
    bool feedthrough = false;
  } ident;

  struct Anova {
    AnovaModelChoice model = AnovaModelChoice::kAuto;
    // Type of the sums of squares: 1 (sequential), 2 (hierarchical), 3 (marginal, the thesis').
    int sstype = 3;
    // Significance level of the summaries (significant sources, rejection rates); it changes
    // no stored number.
    double alpha = 0.05;
    // The transform of every response before its ANOVA: none, log, or boxcox (λ per response
    // by profile likelihood on the pooled campaigns, estimation/linear_model/response_transform.h).
    // log and boxcox need positive values: a response with a value ≤ 0 is then not analysed.
    // `vodoe run` also computes the ANOVAs under all three side by side (doe/anova_transforms.h).
    estimation::ResponseTransform transform = estimation::ResponseTransform::kNone;
    // The test of each source: f (the thesis'), permutation (for skewed responses: exact under
    // exchangeable errors; Type III only) or tobit (for responses at their bound 0: a fitted N or
    // K that the Allan fit holds at 0 counts as "0 or below", not as 0; Type III, transform none).
    // What each costs and its type-I error on the thesis: README "Tests for responses at their bound".
    AnovaTest test = AnovaTest::kF;
    // Permutations per campaign and response with test permutation: the p-value's resolution is
    // 1/(permutations + 1) and its Monte Carlo error √(p(1 − p)/permutations); the cost is
    // permutations × sources small projections per campaign and response.
    int permutations = 999;
    // fit_se: weighted least squares with w = 1/SE² of each flight's fitted noise term (a term
    // at its bound has no SE: it gets the campaign's largest SE of that response, the least
    // weight); the model characteristics have no SE and stay unweighted. Test f, transform none.
    AnovaWeights weights = AnovaWeights::kNone;
    // test tobit: the scale model (scale_factors with kFactors), the same in the full and every
    // reduced fit. Fitted N and K spread up to 20× more in some cells than in others (the spread
    // follows the flight duration, so TAV above all): one σ then rejects true nulls (README "Tests
    // for responses at their bound"). Each factor in the scale adds its levels − 1 coefficients
    // that the runs above the bound must determine.
    TobitScale scale = TobitScale::kMain;
    std::vector<std::string> scale_factors;
    // test tobit: parametric bootstrap draws per source under its reduced fit (0: the LR on the
    // F scale against F(df_t, df_E), exact only without censoring and with one σ). The p-value's
    // resolution is 1/(bootstrap + 1); the cost is bootstrap × 2 censored fits per source,
    // campaign and response. Test wild: its draws per source (19 or more; 999 when the key is
    // not given — ParseAnalysisSpec sets it — each draw costs one residual projection, no fit).
    int bootstrap = 199;
    // test wild: the sandwich form of the Wald statistic (estimation/linear_model/hc_wald.h) and the
    // distribution of the wild bootstrap's multipliers. What each pair does on the thesis: README
    // "Tests for responses at their bound".
    estimation::HcType hc = estimation::HcType::kHC3;
    WildAuxiliary auxiliary = WildAuxiliary::kRademacher;
  } anova;

  // Throws std::invalid_argument naming the key, the value and the rule it broke.
  void Validate() const;
};

// Reads an `analysis:` mapping (every key optional) and validates it.
AnalysisSpec ParseAnalysisSpec(const YamlReader& section);

// The canonical one-line description of every key, in file order, e.g.
// "noise_model=nkgm taus=octave estimator=overlapping ident.method=po-moesp ident.order=3
//  ident.block_rows=10 ident.feedthrough=false anova.model=auto anova.sstype=3 anova.alpha=0.05"
// (numbers in their shortest round-trip form): equal text ⇔ equal analysis. A campaign journal
// stores it, so that resuming with a different analysis is refused.
std::string DescribeAnalysis(const AnalysisSpec& spec);

// "octave" / "decade" / "all" (the words of `taus:`), "explicit" for a list.
std::string TauGridName(estimation::TauGrid grid);

// "auto" / "main" / "2way" / "full" and back; the parser throws std::invalid_argument naming
// the word and the choices.
std::string AnovaModelChoiceName(AnovaModelChoice model);
// "common" / "main" / the factors joined by "," (the words of `scale:`).
std::string TobitScaleName(const AnalysisSpec::Anova& anova);
AnovaModelChoice ParseAnovaModelChoice(const std::string& name);

}  // namespace vodoe::doe
