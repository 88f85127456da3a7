// The augmentation of a flown pilot (`vodoe plan SCENARIO --augment PILOT.h5`), as JMP's Augment
// Design does it but with the pilot's uncertainty carried through: which runs to add to a campaign
// already flown so that every named source of every named response becomes significant when the
// pilot's flights and the added ones are analysed together, at the least cost.
//
//   PilotData pilot = PilotFromResults(results, scenario, {"N_x", "N_y"});   // doe/augment_pilot.h
//   Augmentation a = PlanAugmentation(pilot, {{"N_x", "height"}, {"N_y", "light"}}, spec);
//   a.chosen;  a.candidates[a.chosen].added;  a.added_runs_yaml;
//
// Candidates (AugmentationCandidates): over base cell sets — the pilot's cells; the whole 2^k
// when the pilot is a fraction; the fold-over of every factor (each cell with every level
// switched) and of each single factor (that factor switched), when they bring cells the pilot
// did not fly: the combined design then de-aliases what the fraction confounded — r = 1 …
// max_added more flights in every cell of the base, and the one-factor rules "a at the high
// level of F, b at its low level" (a ≠ b in 0 … max_added: more flights where the variance is).
//
// New levels (AugmentSpec::level_sets, studies.plan.augment, doe/augment_levels.h), as JMP's
// Augment Design adds axial points with the model term they estimate: a quantitative factor flown
// at new values too — inside the flown range a middle level (curvature), outside a wider spacing —
// with a = 1 … max_added flights in each new cell (every combination of the other factors'
// levels), alone and with r = 1 … max_added more in every cell the pilot flew (NewLevelCandidates).
// The pilot's two levels say nothing of a level it never flew, so what these candidates' power
// rests on is stated, not predicted: each truth draw is the pilot's fitted model evaluated at the
// new level's coded value (its terms in the factor are linear in it: the straight line through the
// flown levels, doe/augment_cells.h) plus a departure δ ~ N(0, curvature_sd²) per draw and new
// level, shared by that level's cells. curvature_sd 0 (the default) is the assumption that the line
// holds; a prior says how far it may not, and the factor's k − 1 df test — the named source, now
// of a k-level factor — sees δ where its linear part does not. New cells' variances: log-linear
// between the flown neighbours' inside the range, the nearest level's outside; their minutes linear
// in the factor. The combined campaign is analysed as `vodoe run` analyses a k-level factor
// (contr.sum, Type III as the scenario says) and the size check runs on the general factorial
// (doe/allocation_power.h); the candidates on the 2^k cells are unchanged by a level set. The
// verdict of a new-level candidate ends with its assumption (Augmentation::assumption).
//
// The assurance of a candidate. For every draw b = 1 … B of the truth from the pilot
// (doe/pilot_bootstrap.h: per response the cell means and variances), M campaigns of the added
// flights are drawn, y ~ N(μ*_c, σ²*_c), each is analysed together with the pilot's observed
// flights by the campaign ANOVA (`vodoe run`'s: the scenario's model resolved on the combined
// cells, its sums-of-squares type, F tests at alpha), and a campaign succeeds when every named
// (response, source) is significant. The power of draw b is its share of successes, the
// assurance their mean over the draws (O'Hagan, Stevens & Campbell 2005, Pharm. Stat. 4:187,
// "assurance"), with its Monte Carlo standard error sd_b/√B and the 10th percentile of the
// draws' powers (a pessimist's power; each draw's power is itself a share of M campaigns, which
// widens the spread by its binomial noise).
//
// Valid tests only. The campaign ANOVA pools the cells' residuals into one error mean square, so
// with unequal cell variances the F test of an allocation that puts more flights in the quiet
// cells rejects a null effect more often than alpha (Box 1954; the classical result that the F
// test is liberal when the larger groups have the smaller variances): its "power" is partly
// spurious. Every candidate's actual size for each target (the power at a null effect, analytic,
// under the pilot's cell variances) is computed, and a candidate whose size exceeds 1.5 alpha
// (Bradley 1978, Br. J. Math. Stat. Psychol. 31:144, the liberal criterion of robustness) is shown
// but never recommended. Hence more flights where the variance is only pay under this test when
// they keep it valid; the allocation that maximises the power of a valid pooled F test is often
// closer to equal than Neyman's n_c ∝ σ_c (which is optimal for a weighted analysis).
//
// Conditional on the pilot. The pilot's flights enter as what they are — observed values, the
// same in every simulated campaign — and only the added flights are random: the assurance is
// the predictive probability that the campaign the user will actually have (these pilot flights
// plus the new ones) succeeds, the honest quantity for a sequential campaign (Spiegelhalter,
// Freedman & Blackburn 1986, "predictive power"). The unconditional power of the combined design
// (re-drawing the pilot too) answers a different question — a campaign designed from scratch —
// and would, for a pilot that happened to show a large effect, under-state what the added runs
// need to do. The pilot's residuals also stay in the error term, so a pilot with a badly fitting
// model is penalised as the real analysis will penalise it.
//
// Responses are drawn independently (their correlation across the same flight is not modelled).
// Reproducibility: the truth draws are keyed by (seed, response, draw), the curvature draws by
// (seed, response, draw, level set), the added flights by (seed, cell, draw, campaign, response) —
// a 2^k cell keeps its key in every level set —, the first q flights of a cell the same in every
// candidate (common random numbers): the result is the same on any thread count.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "doe/augment_cells.h"
#include "doe/augment_levels.h"
#include "doe/pilot_bootstrap.h"
#include "estimation/linear_model/anova.h"

namespace vodoe::doe {

struct AugmentTarget {
  std::string response, source;  // a response of the pilot, a source of its ANOVA ("height", "height*tav")
};

struct AugmentSpec {
  int draws = 400;               // B: truth draws of the bootstrap; the assurance's MC error falls as 1/√B
  int campaigns_per_draw = 25;   // M: campaigns of the added flights per draw
  int max_added = 6;             // the most flights added to one cell
  double cost_per_flight = 0.0, cost_per_minute = 1.0;  // cost of an added flight (default: its minutes)
  double alpha = 0.05, target = 0.8;
  std::string model_choice = "auto";   // the campaign ANOVA's analysis.anova.model
  estimation::SumOfSquares sstype = estimation::SumOfSquares::kTypeIII;
  std::uint64_t seed = 1;
  int threads = 0;               // OpenMP threads over candidates; changes no result
  // studies.plan.augment.levels (doe/augment_levels.h): candidates at new levels of a factor too.
  std::vector<AugmentLevelSet> level_sets;
  // Per pilot response: the sd of the departure from the pilot's line at a new level (empty: 0).
  std::vector<double> curvature_sd;
};

struct AugmentCandidate {
  std::string name;                 // "2^4: 1 at tav 0.6, 0 at tav 0.2"
  std::string kind;                 // "replicates", "rule", "fold-over", "new level"
  int level_set = -1;               // into AugmentSpec::level_sets; −1: the pilot's 2^k cells
  std::vector<int> added;           // flights added per cell: of the full 2^k design (standard order), or of
                                    // NewLevelCells of its level set
  int flights = 0;
  double minutes = 0.0, cost = 0.0;
  std::string model;                // the combined campaign's ANOVA model; "" when not estimable
  double assurance = std::numeric_limits<double>::quiet_NaN();
  double assurance_se = std::numeric_limits<double>::quiet_NaN();
  double power_p10 = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> target_assurance;  // per target
  // The actual type-I error of each target's F test in the combined campaign, were its effect
  // null, under the pilot's cell variances (analytic, doe/allocation_power.h: Satterthwaite).
  std::vector<double> target_size;
  bool valid = true;                // every target_size ≤ 1.5 alpha (Bradley 1978's liberal bound)
  std::string note;
};

struct Augmentation {
  std::vector<AugmentTarget> targets;
  std::vector<PilotFit> fits;            // per pilot response
  std::vector<int> pilot_counts;         // pilot flights per cell
  std::vector<double> cell_minutes;      // per cell: the pilot's mean duration (predicted where not flown)
  std::vector<AugmentLevelSet> level_sets;           // the new levels asked for
  std::vector<AugmentCells> level_cells;             // per level set: its cells
  std::vector<std::vector<double>> level_cell_minutes;  // per level set, per cell (linear along the factor)
  std::vector<double> curvature_sd;      // per pilot response
  std::string assumption;                // what the new-level candidates assume ("" without level sets)
  double alpha = 0.05, target = 0.8;
  int draws = 0, campaigns_per_draw = 0;
  int pilot_flights = 0;
  std::vector<bool> pilot_significant;   // per target: significant in the pilot's own ANOVA already
  bool pilot_joint = false;              // every target significant in the pilot: nothing to add
  std::vector<AugmentCandidate> candidates;  // by cost (ties: fewer flights)
  int chosen = -1;                       // the cheapest whose assurance reaches the target; −1: none
  int best = -1;                         // the highest assurance (the fallback when none reaches)
  std::string added_runs_yaml;           // the chosen candidate's added runs
  std::string design_yaml;               // the combined campaign as a design section (when every cell is flown)
  std::string verdict;
};

// The candidates of the space (see the header), unevaluated, deduplicated by their added counts.
std::vector<AugmentCandidate> AugmentationCandidates(const PilotData& pilot, int max_added);

// The candidates at the new levels of `cells` (NewLevelCells of level set `set_index`): a = 1 …
// max_added flights in every new cell, alone and with r = 1 … max_added more in every cell the
// pilot flew; unevaluated.
std::vector<AugmentCandidate> NewLevelCandidates(const PilotData& pilot, const AugmentCells& cells, int set_index, int max_added);

// The combined campaign of the pilot and `added` flights per cell: its ANOVA model built once,
// then campaigns of the added flights simulated from a truth and analysed with the pilot's values.
class AugmentedCampaign {
 public:
  // Throws std::invalid_argument when the combined model is not estimable with an error df, or
  // a target's response is not a pilot response.
  AugmentedCampaign(const PilotData& pilot, const std::vector<int>& added, const std::vector<AugmentTarget>& targets,
                    const AugmentSpec& spec);
  // The same on `cells` (PilotCells or NewLevelCells of the pilot): `added` per cell of them; the
  // truths of Simulate per cell of them too.
  AugmentedCampaign(const PilotData& pilot, const AugmentCells& cells, const std::vector<int>& added,
                    const std::vector<AugmentTarget>& targets, const AugmentSpec& spec);
  const std::string& Model() const { return model_name_; }
  // Whether every target's source is a term of the combined model (a two-factor interaction is not
  // in a main-effects model: it is then never significant).
  bool TargetsInModel() const;

  struct Outcome {
    int campaigns = 0, joint = 0;
    std::vector<int> per_target;
  };
  // `campaigns` campaigns of the added flights drawn from `truth` (one per pilot response) with
  // streams keyed by (seed, cell, draw, campaign, response), analysed with the pilot's values.
  Outcome Simulate(const std::vector<TruthDraw>& truth, std::uint64_t seed, std::uint32_t draw, int campaigns) const;

 private:
  const PilotData* pilot_;
  std::vector<int> added_;
  std::vector<std::uint32_t> stream_keys_;             // per cell
  std::vector<std::size_t> responses_;                 // the pilot responses the targets use
  std::vector<std::pair<std::size_t, int>> targets_;   // (index into responses_, term or −1)
  std::vector<double> critical_;                       // per term: F_{1−α}(df_t, df_E)
  std::string model_name_;
  std::unique_ptr<estimation::AnovaModel> model_;
};

// Fits the pilot, draws the truths, evaluates every candidate and recommends. Throws
// std::invalid_argument for a target whose response is not in the pilot or whose source is not a
// main effect or two-factor interaction of the factors, and FitPilot's errors.
Augmentation PlanAugmentation(const PilotData& pilot, const std::vector<AugmentTarget>& targets, const AugmentSpec& spec);

}  // namespace vodoe::doe
