#include "doe/pilot_augmentation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include <Eigen/Dense>
#include <boost/math/distributions/fisher_f.hpp>
#include <omp.h>

#include "doe/allocation_power.h"
#include "doe/design_search.h"
#include "doe/sample_quantiles.h"
#include "estimation/linear_model/factorial_data.h"
#include "sim/random_stream.h"

namespace vodoe::doe {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// The stream of the added flights' values (kUser + 41; kUser + 40 is the truth draws').
constexpr auto kAddedFlightStream = static_cast<sim::StreamId>(static_cast<std::uint32_t>(sim::StreamId::kUser) + 41);
// Bradley's (1978) liberal criterion: a test is robust when its size is at most 1.5 alpha.
constexpr double kLiberalSize = 1.5;
// Responses per campaign in the substream (substream = campaign · kMaxResponses + response).
constexpr std::uint32_t kMaxResponses = 64;

std::string Fixed(double x, int digits) {
  if (!std::isfinite(x)) return "-";
  char b[48];
  std::snprintf(b, sizeof b, "%.*f", digits, x);
  return b;
}

std::vector<int> PilotCounts(const PilotData& pilot) {
  std::vector<int> counts(std::size_t{1} << pilot.factors.size(), 0);
  for (int c : pilot.cells) ++counts[static_cast<std::size_t>(c)];
  return counts;
}

// Pilot flights plus `added` per cell of `cells`.
std::vector<int> CombinedCounts(const PilotData& pilot, const AugmentCells& cells, const std::vector<int>& added) {
  if (added.size() != cells.levels.size()) throw std::invalid_argument("AugmentedCampaign: one added count per cell of the design.");
  std::vector<int> combined = added;
  for (int c : pilot.cells) ++combined[static_cast<std::size_t>(cells.pilot_cell[static_cast<std::size_t>(c)])];
  return combined;
}

// The combined campaign's model: the scenario's choice, auto resolved on the combined cells as the
// campaign analysis resolves it (2way when estimable with an error df, else main).
std::string CombinedModel(const std::string& choice, const std::vector<std::vector<int>>& levels, const std::vector<int>& counts) {
  if (choice != "auto") return choice;
  return AllocationEstimable(levels, counts, estimation::ModelTerms::TwoWay(levels.front().size())) ? "2way" : "main";
}

// Mean flight minutes per cell: the pilot's where it flew, elsewhere the main-effects least-squares
// prediction from the flown cells (durations depend on a factor such as TAV additively), or the
// pilot's overall mean when the main effects are not estimable.
std::vector<double> CellMinutes(const PilotData& pilot, const std::vector<int>& counts) {
  const std::size_t cells = counts.size();
  std::vector<double> sum(cells, 0.0), out(cells, kNaN);
  double total = 0.0;
  for (std::size_t i = 0; i < pilot.cells.size(); ++i) {
    sum[static_cast<std::size_t>(pilot.cells[i])] += pilot.minutes[i];
    total += pilot.minutes[i];
  }
  const std::vector<std::vector<int>> levels = FullDesignLevels(pilot.factors.size());
  const estimation::ModelTerms main = estimation::ModelTerms::MainEffects(pilot.factors.size());
  Eigen::VectorXd predicted = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(cells), total / pilot.cells.size());
  if (AllocationEstimable(levels, counts, main)) {
    const Eigen::MatrixXd c = CodedCellRows(levels, main);
    predicted = c * CellLeastSquares(c, counts, sum);
  }
  for (std::size_t i = 0; i < cells; ++i) {
    out[i] = counts[i] > 0 ? sum[i] / counts[i] : std::max(0.0, predicted(static_cast<Eigen::Index>(i)));
  }
  return out;
}

std::string LevelText(const PilotData& pilot, std::size_t f, int level) {
  return pilot.factors[f] + " " + pilot.level_labels[f][static_cast<std::size_t>(level)];
}

std::string CellLevelsYaml(const AugmentCells& cells, std::size_t cell) {
  std::string s = "{";
  for (std::size_t f = 0; f < cells.factors.size(); ++f) {
    s += (f ? ", " : "") + cells.factors[f] + ": " + YamlLabel(cells.level_labels[f][static_cast<std::size_t>(cells.levels[cell][f])]);
  }
  return s + "}";
}

// The combined campaign (pilot + added) as a design section, when it flies every cell: the most
// common count as the default, the other cells as rules (doe/design_spec.h).
std::string CombinedDesignYaml(const AugmentCells& cells, const std::vector<int>& combined) {
  if (std::any_of(combined.begin(), combined.end(), [](int n) { return n == 0; })) return "";
  std::map<int, int> frequency;
  for (int n : combined) ++frequency[n];
  int common = combined.front();
  for (const auto& [n, times] : frequency) {
    if (times > frequency[common]) common = n;
  }
  SearchPilot names;
  names.factors = cells.factors;
  names.level_labels = cells.level_labels;
  SearchDesign d;
  d.default_replicates = common;
  for (std::size_t c = 0; c < combined.size(); ++c) {
    if (combined[c] == common) continue;
    CellReplicates rule;
    for (std::size_t f = 0; f < cells.factors.size(); ++f) rule.levels.emplace_back(static_cast<int>(f), cells.levels[c][f]);
    rule.replicates = combined[c];
    d.rules.push_back(rule);
  }
  return SearchDesignYaml(names, d);
}

// What a level set's candidates assume, one sentence: where the new levels lie against the flown
// ones and the curvature prior.
std::string NewLevelAssumption(const PilotData& pilot, const AugmentLevelSet& set, const std::vector<double>& curvature_sd) {
  const std::string& factor = pilot.factors[set.factor];
  const std::string& lo = pilot.level_labels[set.factor][0];
  const std::string& hi = pilot.level_labels[set.factor][1];
  const double low = std::min(set.low, set.high), high = std::max(set.low, set.high);
  std::string where;
  for (std::size_t i = 0; i < set.values.size(); ++i) {
    const bool inside = set.values[i] > low && set.values[i] < high;
    where += (i ? "; " : "") + set.labels[i] + (inside ? " between them (a middle level: curvature)" : " beyond them (a wider spacing)");
  }
  std::string prior;
  for (std::size_t s = 0; s < pilot.responses.size(); ++s) {
    char b[48];
    std::snprintf(b, sizeof b, "%g", curvature_sd[s]);
    prior += (s ? ", " : "") + pilot.responses[s] + " " + b;
  }
  return "'" + set.name + "' assumes the pilot's model linear in " + factor + " from its flown levels " + lo + " and " + hi +
         " to " + where + ", with a departure from that line drawn with sd " + prior +
         " (studies.plan.augment.curvature_sd; 0: the line holds); each new cell's variance log-linear between the flown "
         "levels' inside their range, the nearest level's outside.";
}

}  // namespace

std::vector<AugmentCandidate> AugmentationCandidates(const PilotData& pilot, int max_added) {
  const std::size_t k = pilot.factors.size(), cells = std::size_t{1} << k;
  const std::vector<int> counts = PilotCounts(pilot);
  const std::string full = "2^" + std::to_string(k);
  struct Base {
    std::set<std::size_t> cells;
    std::string name, kind;
  };
  std::vector<Base> bases;
  std::set<std::size_t> flown, all;
  for (std::size_t c = 0; c < cells; ++c) {
    all.insert(c);
    if (counts[c] > 0) flown.insert(c);
  }
  const auto add_base = [&](std::set<std::size_t> s, std::string name, std::string kind) {
    for (const Base& b : bases) {
      if (b.cells == s) return;
    }
    bases.push_back({std::move(s), std::move(name), std::move(kind)});
  };
  add_base(flown, flown == all ? full : "the pilot's cells", "replicates");
  add_base(all, full, "replicates");
  const auto fold = [&](std::size_t mask, const std::string& name) {
    std::set<std::size_t> s;
    for (std::size_t c : flown) s.insert(c ^ mask);
    if (!std::includes(flown.begin(), flown.end(), s.begin(), s.end())) add_base(s, name, "fold-over");
  };
  fold(cells - 1, "fold-over of every factor");
  for (std::size_t f = 0; f < k; ++f) fold(std::size_t{1} << f, "fold-over on " + pilot.factors[f]);

  std::vector<AugmentCandidate> out;
  std::set<std::vector<int>> seen;
  const auto add = [&](AugmentCandidate c) {
    if (std::all_of(c.added.begin(), c.added.end(), [](int n) { return n == 0; })) return;
    if (seen.insert(c.added).second) out.push_back(std::move(c));
  };
  for (const Base& base : bases) {
    for (int r = 1; r <= max_added; ++r) {
      AugmentCandidate c;
      c.name = base.name + ": add " + std::to_string(r) + " per cell";
      c.kind = base.kind;
      c.added.assign(cells, 0);
      for (std::size_t cell : base.cells) c.added[cell] = r;
      add(c);
    }
    for (std::size_t f = 0; f < k; ++f) {
      for (int high = 0; high <= max_added; ++high) {
        for (int low = 0; low <= max_added; ++low) {
          if (high == low) continue;
          AugmentCandidate c;
          c.name = base.name + ": add " + std::to_string(high) + " at " + LevelText(pilot, f, 1) + ", " + std::to_string(low) +
                   " at " + LevelText(pilot, f, 0);
          c.kind = base.kind == "fold-over" ? "fold-over" : "rule";
          c.added.assign(cells, 0);
          for (std::size_t cell : base.cells) c.added[cell] = ((cell >> f) & 1U) ? high : low;
          add(c);
        }
      }
    }
  }
  return out;
}

std::vector<AugmentCandidate> NewLevelCandidates(const PilotData& pilot, const AugmentCells& cells, int set_index, int max_added) {
  std::vector<int> flown(cells.levels.size(), 0);
  for (int c : pilot.cells) flown[static_cast<std::size_t>(cells.pilot_cell[static_cast<std::size_t>(c)])] = 1;
  int fresh = 0;
  for (int level : cells.new_level) fresh += level >= 0 ? 1 : 0;
  std::vector<AugmentCandidate> out;
  for (int a = 1; a <= max_added; ++a) {
    for (int r = 0; r <= max_added; ++r) {
      AugmentCandidate c;
      c.name = cells.name + ": add " + std::to_string(a) + " in each of its " + std::to_string(fresh) + " new cells" +
               (r > 0 ? ", " + std::to_string(r) + " more in every pilot cell" : "");
      c.kind = "new level";
      c.level_set = set_index;
      c.added.assign(cells.levels.size(), 0);
      for (std::size_t cell = 0; cell < cells.levels.size(); ++cell) c.added[cell] = cells.new_level[cell] >= 0 ? a : r * flown[cell];
      out.push_back(std::move(c));
    }
  }
  return out;
}

AugmentedCampaign::AugmentedCampaign(const PilotData& pilot, const std::vector<int>& added,
                                     const std::vector<AugmentTarget>& targets, const AugmentSpec& spec)
    : AugmentedCampaign(pilot, PilotCells(pilot), added, targets, spec) {}

AugmentedCampaign::AugmentedCampaign(const PilotData& pilot, const AugmentCells& cells, const std::vector<int>& added,
                                     const std::vector<AugmentTarget>& targets, const AugmentSpec& spec)
    : pilot_(&pilot), added_(added), stream_keys_(cells.stream_keys) {
  const std::size_t k = pilot.factors.size();
  const std::vector<std::vector<int>>& levels = cells.levels;
  const std::vector<int> combined = CombinedCounts(pilot, cells, added);
  model_name_ = CombinedModel(spec.model_choice, levels, combined);
  if (!AllocationEstimable(levels, combined, estimation::ModelTerms::Parse(model_name_, pilot.factors))) {
    throw std::invalid_argument("the combined campaign's " + model_name_ + " ANOVA model is not estimable with an error df");
  }
  // Rows: the pilot's flights, then the added flights cell by cell.
  std::vector<std::vector<std::string>> labels(k);
  const auto add_row = [&](std::size_t cell) {
    for (std::size_t f = 0; f < k; ++f) labels[f].push_back(cells.level_labels[f][static_cast<std::size_t>(levels[cell][f])]);
  };
  for (int c : pilot.cells) add_row(static_cast<std::size_t>(cells.pilot_cell[static_cast<std::size_t>(c)]));
  for (std::size_t c = 0; c < added.size(); ++c) {
    for (int q = 0; q < added[c]; ++q) add_row(c);
  }
  estimation::FactorialData data;
  for (std::size_t f = 0; f < k; ++f) data.AddQualitative(pilot.factors[f], labels[f]);
  model_ = std::make_unique<estimation::AnovaModel>(data, estimation::ModelTerms::Parse(model_name_, pilot.factors), estimation::AnovaOptions{.type = spec.sstype});
  const std::vector<std::string>& names = model_->TermNames();
  for (const AugmentTarget& t : targets) {
    const auto r = std::find(pilot.responses.begin(), pilot.responses.end(), t.response);
    if (r == pilot.responses.end()) throw std::invalid_argument("the target response '" + t.response + "' is not in the pilot");
    const auto s = static_cast<std::size_t>(r - pilot.responses.begin());
    auto used = std::find(responses_.begin(), responses_.end(), s);
    if (used == responses_.end()) used = responses_.insert(responses_.end(), s);
    const auto term = std::find(names.begin(), names.end(), t.source);
    targets_.emplace_back(static_cast<std::size_t>(used - responses_.begin()),
                          term == names.end() ? -1 : static_cast<int>(term - names.begin()));
  }
  for (Eigen::Index t = 0; t < model_->TermDf().size(); ++t) {
    critical_.push_back(boost::math::quantile(
        boost::math::complement(boost::math::fisher_f_distribution<double>(model_->TermDf()(t), model_->ErrorDf()), spec.alpha)));
  }
}

bool AugmentedCampaign::TargetsInModel() const {
  return std::all_of(targets_.begin(), targets_.end(), [](const auto& t) { return t.second >= 0; });
}

AugmentedCampaign::Outcome AugmentedCampaign::Simulate(const std::vector<TruthDraw>& truth, std::uint64_t seed,
                                                       std::uint32_t draw, int campaigns) const {
  const Eigen::Index pilot_rows = static_cast<Eigen::Index>(pilot_->cells.size()), runs = model_->Runs();
  Outcome o;
  o.campaigns = campaigns;
  o.per_target.assign(targets_.size(), 0);
  std::vector<std::vector<bool>> rejected(targets_.size(), std::vector<bool>(static_cast<std::size_t>(campaigns), false));
  Eigen::MatrixXd y(runs, campaigns);
  estimation::AnovaBatch batch;
  for (std::size_t u = 0; u < responses_.size(); ++u) {
    const std::size_t s = responses_[u];
    if (s >= kMaxResponses) throw std::invalid_argument("AugmentedCampaign: at most 64 responses");
    const std::vector<double>& pilot_values = pilot_->values[s];
    for (Eigen::Index i = 0; i < pilot_rows; ++i) y.row(i).setConstant(pilot_values[static_cast<std::size_t>(i)]);
    for (int m = 0; m < campaigns; ++m) {
      Eigen::Index row = pilot_rows;
      for (std::size_t c = 0; c < added_.size(); ++c) {
        if (added_[c] == 0) continue;
        sim::RandomStream rng({.seed = seed, .design_point = stream_keys_[c], .replicate = draw,
                               .stream = kAddedFlightStream,
                               .substream = static_cast<std::uint32_t>(m) * kMaxResponses + static_cast<std::uint32_t>(s)});
        const double mean = truth[s].means[c], sd = std::sqrt(truth[s].variances[c]);
        for (int q = 0; q < added_[c]; ++q) y(row++, m) = mean + sd * rng.Normal();
      }
    }
    model_->AnalyzeMany(y, batch, /*p_values=*/false);
    for (std::size_t i = 0; i < targets_.size(); ++i) {
      const auto [r, term] = targets_[i];
      if (r != u || term < 0) continue;
      for (int m = 0; m < campaigns; ++m) rejected[i][static_cast<std::size_t>(m)] = batch.f(term, m) > critical_[static_cast<std::size_t>(term)];
    }
  }
  for (int m = 0; m < campaigns; ++m) {
    bool joint = true;
    for (std::size_t i = 0; i < targets_.size(); ++i) {
      const bool r = rejected[i][static_cast<std::size_t>(m)];
      o.per_target[i] += r ? 1 : 0;
      joint = joint && r;
    }
    o.joint += joint ? 1 : 0;
  }
  return o;
}

Augmentation PlanAugmentation(const PilotData& pilot, const std::vector<AugmentTarget>& targets, const AugmentSpec& spec) {
  const std::size_t k = pilot.factors.size();
  if (targets.empty()) {
    throw std::invalid_argument("Nothing to plan for: name the sources that must become significant (studies.plan.sources) "
                                "and their responses (studies.plan.responses).");
  }
  const estimation::ModelTerms two_way = estimation::ModelTerms::TwoWay(k);
  for (const AugmentTarget& t : targets) {
    bool known = false;
    for (std::size_t i = 0; i < two_way.Size(); ++i) known = known || two_way.Name(i, pilot.factors) == t.source;
    if (!known) {
      throw std::invalid_argument("The named source '" + t.source + "' is not a main effect or two-factor interaction of the " +
                                  "pilot's factors; name sources such as " + pilot.factors.front() + " or " +
                                  pilot.factors.front() + "*" + pilot.factors.back() + ".");
    }
    if (std::find(pilot.responses.begin(), pilot.responses.end(), t.response) == pilot.responses.end()) {
      throw std::invalid_argument("The target response '" + t.response + "' is not a response of the pilot.");
    }
  }
  Augmentation a;
  a.targets = targets;
  a.alpha = spec.alpha;
  a.target = spec.target;
  a.draws = spec.draws;
  a.campaigns_per_draw = spec.campaigns_per_draw;
  a.pilot_flights = static_cast<int>(pilot.cells.size());
  a.pilot_counts = PilotCounts(pilot);
  a.cell_minutes = CellMinutes(pilot, a.pilot_counts);
  for (std::size_t s = 0; s < pilot.responses.size(); ++s) a.fits.push_back(FitPilot(pilot, s, spec.model_choice));
  a.level_sets = spec.level_sets;
  a.curvature_sd = spec.curvature_sd.empty() ? std::vector<double>(pilot.responses.size(), 0.0) : spec.curvature_sd;
  if (a.curvature_sd.size() != pilot.responses.size()) {
    throw std::invalid_argument("PlanAugmentation: one curvature_sd per pilot response, not " + std::to_string(a.curvature_sd.size()) + ".");
  }
  const AugmentCells base_cells = PilotCells(pilot);
  for (const AugmentLevelSet& set : spec.level_sets) {
    a.level_cells.push_back(NewLevelCells(pilot, set));
    std::vector<double> minutes = ExtendLinearly(a.level_cells.back(), a.cell_minutes);
    for (double& m : minutes) m = std::max(0.0, m);
    a.level_cell_minutes.push_back(std::move(minutes));
    a.assumption += (a.assumption.empty() ? "" : " ") + NewLevelAssumption(pilot, set, a.curvature_sd);
  }

  // The pilot alone, analysed now (its values are fixed: no draw is needed).
  {
    const std::vector<int> none(a.pilot_counts.size(), 0);
    try {
      const AugmentedCampaign now(pilot, none, targets, spec);
      std::vector<TruthDraw> unused(pilot.responses.size());
      const AugmentedCampaign::Outcome o = now.Simulate(unused, spec.seed, 0, 1);
      for (int r : o.per_target) a.pilot_significant.push_back(r == 1);
      a.pilot_joint = o.joint == 1;
    } catch (const std::invalid_argument&) {
      a.pilot_significant.assign(targets.size(), false);  // the pilot's own campaign model has no error df
    }
  }

  // The truth draws, shared by every candidate.
  std::vector<std::vector<TruthDraw>> truth(static_cast<std::size_t>(spec.draws));
  for (int b = 0; b < spec.draws; ++b) {
    for (std::size_t s = 0; s < pilot.responses.size(); ++s) {
      truth[static_cast<std::size_t>(b)].push_back(
          DrawPilotTruth(a.fits[s], spec.seed, static_cast<std::uint32_t>(s), static_cast<std::uint32_t>(b)));
    }
  }
  // The same draws extended to each level set's cells ([set][draw][response]).
  std::vector<std::vector<std::vector<TruthDraw>>> level_truth(spec.level_sets.size(), truth);
  for (std::size_t l = 0; l < spec.level_sets.size(); ++l) {
    for (int b = 0; b < spec.draws; ++b) {
      for (std::size_t s = 0; s < pilot.responses.size(); ++s) {
        TruthDraw& t = level_truth[l][static_cast<std::size_t>(b)][s];
        t = ExtendTruthDraw(a.level_cells[l], t, a.curvature_sd[s], spec.seed, static_cast<std::uint32_t>(s),
                            static_cast<std::uint32_t>(b), static_cast<std::uint32_t>(l));
      }
    }
  }
  const auto cells_of = [&](const AugmentCandidate& c) -> const AugmentCells& {
    return c.level_set < 0 ? base_cells : a.level_cells[static_cast<std::size_t>(c.level_set)];
  };

  a.candidates = AugmentationCandidates(pilot, spec.max_added);
  for (std::size_t l = 0; l < a.level_cells.size(); ++l) {
    for (AugmentCandidate& c : NewLevelCandidates(pilot, a.level_cells[l], static_cast<int>(l), spec.max_added)) {
      a.candidates.push_back(std::move(c));
    }
  }
  for (AugmentCandidate& c : a.candidates) {
    const std::vector<double>& minutes = c.level_set < 0 ? a.cell_minutes : a.level_cell_minutes[static_cast<std::size_t>(c.level_set)];
    for (std::size_t cell = 0; cell < c.added.size(); ++cell) {
      c.flights += c.added[cell];
      c.minutes += c.added[cell] * minutes[cell];
    }
    c.cost = spec.cost_per_flight * c.flights + spec.cost_per_minute * c.minutes;
  }
  std::stable_sort(a.candidates.begin(), a.candidates.end(), [](const AugmentCandidate& x, const AugmentCandidate& y) {
    return x.cost != y.cost ? x.cost < y.cost : x.flights < y.flights;
  });
  const int threads = spec.threads > 0 ? spec.threads : omp_get_max_threads();
  const auto n = static_cast<std::ptrdiff_t>(a.candidates.size());
#pragma omp parallel for schedule(dynamic) num_threads(threads)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    AugmentCandidate& c = a.candidates[static_cast<std::size_t>(i)];
    const AugmentCells& cells = cells_of(c);
    const std::vector<std::vector<TruthDraw>>& draws = c.level_set < 0 ? truth : level_truth[static_cast<std::size_t>(c.level_set)];
    try {
      const AugmentedCampaign campaign(pilot, cells, c.added, targets, spec);
      c.model = campaign.Model();
      if (!campaign.TargetsInModel()) c.note = "a named interaction is not a term of the combined " + c.model + " model";
      std::vector<double> power(static_cast<std::size_t>(spec.draws));
      c.target_assurance.assign(targets.size(), 0.0);
      for (int b = 0; b < spec.draws; ++b) {
        const AugmentedCampaign::Outcome o =
            campaign.Simulate(draws[static_cast<std::size_t>(b)], spec.seed, static_cast<std::uint32_t>(b), spec.campaigns_per_draw);
        power[static_cast<std::size_t>(b)] = static_cast<double>(o.joint) / o.campaigns;
        for (std::size_t t = 0; t < targets.size(); ++t) c.target_assurance[t] += static_cast<double>(o.per_target[t]) / o.campaigns;
      }
      // The size of each target's test at the pilot's cell variances.
      const std::vector<int> combined = CombinedCounts(pilot, cells, c.added);
      const estimation::ModelTerms terms = estimation::ModelTerms::Parse(c.model, pilot.factors);
      for (const AugmentTarget& t : targets) {
        const std::size_t s = static_cast<std::size_t>(std::find(pilot.responses.begin(), pilot.responses.end(), t.response) -
                                                       pilot.responses.begin());
        const std::vector<TermPowerApprox> size =
            AllocationPower({.levels = cells.levels, .counts = combined, .terms = terms,
                             .means = std::vector<double>(combined.size(), 0.0), .variances = ExtendVariances(cells, a.fits[s].variances),
                             .pilot_counts = {}, .alpha = spec.alpha});
        double p = kNaN;
        for (std::size_t term = 0; term < terms.Size(); ++term) {
          if (terms.Name(term, pilot.factors) == t.source) p = size[term].power;
        }
        c.target_size.push_back(p);
        if (std::isfinite(p) && p > kLiberalSize * spec.alpha) c.valid = false;
      }
      if (!c.valid) {
        c.note = "liberal: a null effect would be significant in more than " + Fixed(kLiberalSize * spec.alpha, 3) +
                 " of campaigns (more flights in the quieter cells)";
      }
      // Sums divided once, so that B draws of power 1 give exactly 1.
      for (double& t : c.target_assurance) t /= spec.draws;
      double mean = 0.0, ss = 0.0;
      for (double p : power) mean += p;
      mean /= spec.draws;
      for (double p : power) ss += (p - mean) * (p - mean);
      c.assurance = mean;
      c.assurance_se = spec.draws > 1 ? std::sqrt(ss / (spec.draws - 1) / spec.draws) : kNaN;
      c.power_p10 = SampleQuantile(power, 0.10);
    } catch (const std::invalid_argument& e) {
      c.model.clear();
      c.note = e.what();
    }
  }

  for (std::size_t i = 0; i < a.candidates.size(); ++i) {
    const AugmentCandidate& c = a.candidates[i];
    if (!std::isfinite(c.assurance)) continue;
    // The cheapest that reaches the target; of candidates of the same cost, the surest.
    if (!c.valid) continue;
    if (c.assurance >= spec.target &&
        (a.chosen < 0 || (c.cost == a.candidates[static_cast<std::size_t>(a.chosen)].cost &&
                          c.assurance > a.candidates[static_cast<std::size_t>(a.chosen)].assurance))) {
      a.chosen = static_cast<int>(i);
    }
    if (a.best < 0 || c.assurance > a.candidates[static_cast<std::size_t>(a.best)].assurance + 1e-12) a.best = static_cast<int>(i);
  }
  std::string names;
  for (const AugmentTarget& t : targets) names += (names.empty() ? "" : ", ") + t.response + ": " + t.source;
  std::string pilot_state;
  for (std::size_t t = 0; t < targets.size(); ++t) {
    pilot_state += (t ? ", " : "") + targets[t].response + ": " + targets[t].source + (a.pilot_significant[t] ? " yes" : " no");
  }
  const std::string pilot_line = "The pilot (" + std::to_string(a.pilot_flights) + " flights) alone, significant at alpha " +
                                 Fixed(spec.alpha, 2) + ": " + pilot_state +
                                 (a.pilot_joint ? " — every named source is significant already: no run needs adding; "
                                                  "the assurance below is the chance that it stays so if you fly more. "
                                                : ". ");
  // A target the pilot's model does not hold (an interaction aliased in a fraction, or left out
  // of a main-effects fit) is null in every draw: its assurance is that of a null effect.
  std::string unseen;
  for (const AugmentTarget& t : targets) {
    const PilotFit& fit = a.fits[static_cast<std::size_t>(
        std::find(pilot.responses.begin(), pilot.responses.end(), t.response) - pilot.responses.begin())];
    bool held = false;
    for (std::size_t i = 0; i < fit.terms.Size(); ++i) held = held || fit.terms.Name(i, pilot.factors) == t.source;
    if (!held) unseen += (unseen.empty() ? "" : ", ") + t.response + ": " + t.source + " (" + fit.model + " fit)";
  }
  const std::string unseen_line =
      unseen.empty() ? "" : " The pilot's model could not hold " + unseen + ": the draws take it as null, so its assurance "
                            "is that of a null effect — the pilot cannot predict it; fly a fold-over or replicates first.";
  const int pick = a.chosen >= 0 ? a.chosen : a.best;
  if (pick < 0) {
    a.verdict = pilot_line + "No candidate augmentation could be analysed (see the candidates' notes)." + unseen_line;
    return a;
  }
  const AugmentCandidate& c = a.candidates[static_cast<std::size_t>(pick)];
  std::ostringstream runs;
  runs << "added_runs:   # fly these, then analyse them together with the pilot's flights\n";
  const AugmentCells& cells = cells_of(c);
  for (std::size_t cell = 0; cell < c.added.size(); ++cell) {
    if (c.added[cell] > 0) runs << "  - {levels: " << CellLevelsYaml(cells, cell) << ", flights: " << c.added[cell] << "}\n";
  }
  a.added_runs_yaml = runs.str();
  a.design_yaml = CombinedDesignYaml(cells, CombinedCounts(pilot, cells, c.added));
  if (c.level_set >= 0 && !a.design_yaml.empty()) {
    const AugmentLevelSet& set = a.level_sets[static_cast<std::size_t>(c.level_set)];
    a.design_yaml = FactorsSectionYaml(set.factors, set.name) + a.design_yaml;
  }
  const std::string assurance = Fixed(c.assurance, 2) + " (MC s.e. " + Fixed(c.assurance_se, 3) + "; 10th percentile of the "
                                "draws' power " + Fixed(c.power_p10, 2) + ")";
  if (a.chosen >= 0) {
    a.verdict = pilot_line + "Add '" + c.name + "' (" + std::to_string(c.flights) + " flights, " + Fixed(c.minutes, 1) +
                " flight minutes, cost " + Fixed(c.cost, 1) + "): the cheapest augmentation whose assurance — the probability, " +
                "over what the pilot says of the truth, that " + names + " are all significant in the combined campaign — " +
                "reaches " + Fixed(spec.target, 2) + ": " + assurance + ".";
  } else {
    a.verdict = pilot_line + "No augmentation of at most " + std::to_string(spec.max_added) + " flights per cell with valid tests reaches an " +
                "assurance of " + Fixed(spec.target, 2) + " for " + names + "; the best, '" + c.name + "' (" +
                std::to_string(c.flights) + " flights), reaches " + assurance + ", short by " +
                Fixed(spec.target - c.assurance, 2) + " (allow more flights per cell: --max-added).";
  }
  if (c.level_set >= 0) a.verdict += " " + NewLevelAssumption(pilot, a.level_sets[static_cast<std::size_t>(c.level_set)], a.curvature_sd);
  a.verdict += unseen_line;
  return a;
}

}  // namespace vodoe::doe
