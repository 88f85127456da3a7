#include "doe/design_search.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "doe/allocation_power.h"
#include "doe/campaign_runner.h"
#include "doe/design.h"
#include "doe/fractional_factorial.h"
#include "doe/full_factorial_cells.h"
#include "doe/numeric_levels.h"
#include "doe/plan.h"
#include "doe/power_study.h"
#include "doe/yaml_reader.h"
#include "estimation/linear_model/anova.h"

namespace vodoe::doe {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// As doe/power_study.cc: a source is null in the truth below this share of the true cell values'
// corrected total sum of squares; a default target needs at least kDefaultNamedShare.
constexpr double kTrueEffectShare = 1e-10;
constexpr double kDefaultNamedShare = 0.05;
// Rounds of finalists tried when none of a round reaches the target.
constexpr int kMaxRounds = 3;

std::string Fixed(double x, int digits) {
  if (!std::isfinite(x)) return "-";
  char b[48];
  std::snprintf(b, sizeof b, "%.*f", digits, x);
  return b;
}

// SS_t / SS_total of cell values v on the balanced full factorial (one value per cell): the
// term's component of v in cell c is Σ_{U ⊆ t} (−1)^{|t|−|U|} m_U(c), m_U(c) the mean of v over the
// cells at c's levels of the factors of U (the orthogonal decomposition of a complete balanced
// factorial, Montgomery §5.3; on two levels the ±1 contrast: SS_t = cells · contrast²).
double TrueShare(const SearchPilot& pilot, const std::vector<double>& v, const estimation::Term& term) {
  const std::size_t cells = v.size(), order = term.size();
  double mean = 0.0, total = 0.0;
  for (double x : v) mean += x / static_cast<double>(cells);
  for (double x : v) total += (x - mean) * (x - mean);
  std::vector<double> effect(cells, 0.0);
  for (std::size_t mask = 0; mask < (std::size_t{1} << order); ++mask) {
    std::map<std::vector<int>, std::pair<double, int>> margin;  // levels of U → (sum, cells)
    const auto key = [&](std::size_t c) {
      std::vector<int> k;
      for (std::size_t i = 0; i < order; ++i) {
        if ((mask >> i) & 1U) k.push_back(pilot.levels[c][term[i]]);
      }
      return k;
    };
    for (std::size_t c = 0; c < cells; ++c) {
      auto& m = margin[key(c)];
      m.first += v[c];
      ++m.second;
    }
    int in_u = 0;
    for (std::size_t i = 0; i < order; ++i) in_u += static_cast<int>((mask >> i) & 1U);
    const double sign = (static_cast<int>(order) - in_u) % 2 ? -1.0 : 1.0;
    for (std::size_t c = 0; c < cells; ++c) {
      const auto& m = margin[key(c)];
      effect[c] += sign * m.first / m.second;
    }
  }
  double ss = 0.0;
  for (double e : effect) ss += e * e;
  return total > 0.0 ? ss / total : 0.0;
}

estimation::ModelTerms ModelNamed(const std::string& model, std::size_t k) {
  if (model == "main") return estimation::ModelTerms::MainEffects(k);
  if (model == "2way") return estimation::ModelTerms::TwoWay(k);
  return estimation::ModelTerms::Full(k);
}

std::string ModelChoiceName(AnovaModelChoice choice) {
  switch (choice) {
    case AnovaModelChoice::kMain: return "main";
    case AnovaModelChoice::kTwoWay: return "2way";
    case AnovaModelChoice::kFull: return "full";
    case AnovaModelChoice::kAuto: break;
  }
  return "auto";
}

// The index of the term called `source` ("height*tav") in `terms`, or terms.Size().
std::size_t TermIndex(const estimation::ModelTerms& terms, const std::vector<std::string>& names, const std::string& source) {
  for (std::size_t t = 0; t < terms.Size(); ++t) {
    if (terms.Name(t, names) == source) return t;
  }
  return terms.Size();
}

// Index of a full-factorial cell from its levels (standard order: first factor fastest; mixed
// radix over the factors' level counts, on 2^k the bit mask).
int CellIndex(const std::vector<int>& levels, const std::vector<int>& level_counts) {
  int index = 0, stride = 1;
  for (std::size_t f = 0; f < levels.size(); ++f) {
    index += levels[f] * stride;
    stride *= level_counts[f];
  }
  return index;
}

int CellIndex(const std::vector<int>& levels) { return CellIndex(levels, std::vector<int>(levels.size(), 2)); }

std::vector<Factor> PilotFactors(const Scenario& scenario) {
  for (const Factor& f : scenario.factors) {
    if (f.LevelCount() != 2) {
      throw std::invalid_argument("The design search covers two-level factors only; factor '" + f.name + "' has " +
                                  std::to_string(f.LevelCount()) + " levels.");
    }
  }
  return scenario.factors;
}

// The cells of the 2^(k−p) minimum-aberration fraction (full-design indices).
std::vector<int> FractionCells(const std::vector<Factor>& factors, int p) {
  DesignSpec spec;
  spec.type = DesignType::kFractional;
  spec.fraction = p;
  spec.randomize = false;
  const Design d = BuildDesign(factors, spec, 1);
  std::vector<int> cells;
  for (const DesignRun& run : d.runs) {
    std::vector<int> levels;
    for (const FactorSetting& s : run.levels) levels.push_back(s.level_index);
    cells.push_back(CellIndex(levels));
  }
  return cells;
}

// The allocations of one base (the full design or a fraction): equal, one-factor and two-factor rules.
struct Allocation {
  int default_replicates = 1;
  std::vector<CellReplicates> rules;
  std::vector<int> counts;
  std::string name;
};

std::vector<Allocation> Allocations(const SearchPilot& pilot, const std::vector<int>& base, const std::string& base_name,
                                    const DesignSearchSpec& spec) {
  const std::size_t cells = pilot.levels.size(), k = pilot.factors.size();
  std::vector<Allocation> out;
  std::set<std::vector<int>> seen;
  const auto add = [&](Allocation a) {
    if (seen.insert(a.counts).second) out.push_back(std::move(a));
  };
  const auto level_text = [&](std::size_t f, int l) { return pilot.factors[f] + " " + pilot.level_labels[f][static_cast<std::size_t>(l)]; };
  for (int r = 1; r <= spec.max_replicates; ++r) {
    Allocation a{.default_replicates = r, .rules = {}, .counts = std::vector<int>(cells, 0),
                 .name = base_name + ", " + std::to_string(r) + " per cell"};
    for (int c : base) a.counts[static_cast<std::size_t>(c)] = r;
    add(a);
  }
  const std::vector<int> level_counts = FactorLevelCounts(pilot.levels);
  bool two_level = true;
  for (int n : level_counts) two_level = two_level && n == 2;
  for (std::size_t f = 0; f < k; ++f) {
    // Two levels: the rule on level 1 (a at level 1, b at level 0 covers the rule on level 0 too);
    // more: a rule per level.
    for (int level = level_counts[f] == 2 ? 1 : 0; level < level_counts[f]; ++level) {
      for (int high = 1; high <= spec.max_replicates; ++high) {
        for (int low = 1; low <= spec.max_replicates; ++low) {
          if (high == low) continue;
          Allocation a{.default_replicates = low, .rules = {{.levels = {{static_cast<int>(f), level}}, .replicates = high}},
                       .counts = std::vector<int>(cells, 0),
                       .name = base_name + ", " + std::to_string(low) + " per cell, " + std::to_string(high) + " at " +
                               level_text(f, level)};
          for (int c : base) a.counts[static_cast<std::size_t>(c)] = pilot.levels[static_cast<std::size_t>(c)][f] == level ? high : low;
          add(a);
        }
      }
    }
  }
  const int rp = two_level ? spec.pair_max_replicates : 0;  // the level-pair rules are two-level
  for (std::size_t f = 0; f < k; ++f) {
    for (std::size_t g = f + 1; g < k; ++g) {
      for (int code = 0; code < rp * rp * rp * rp; ++code) {
        int n[4], rest = code;  // n[lf + 2 lg]
        for (int& x : n) {
          x = rest % rp + 1;
          rest /= rp;
        }
        Allocation a{.default_replicates = n[0], .rules = {}, .counts = std::vector<int>(cells, 0), .name = ""};
        for (int lg = 0; lg < 2; ++lg) {
          for (int lf = 0; lf < 2; ++lf) {
            if (lf + lg == 0) continue;
            a.rules.push_back({.levels = {{static_cast<int>(f), lf}, {static_cast<int>(g), lg}}, .replicates = n[lf + 2 * lg]});
          }
        }
        for (int c : base) {
          const auto& l = pilot.levels[static_cast<std::size_t>(c)];
          a.counts[static_cast<std::size_t>(c)] = n[l[f] + 2 * l[g]];
        }
        std::ostringstream name;
        name << base_name << ", " << pilot.factors[f] << " x " << pilot.factors[g] << ": ";
        for (int lg = 0; lg < 2; ++lg) {
          for (int lf = 0; lf < 2; ++lf) {
            name << (lf + lg ? ", " : "") << n[lf + 2 * lg] << " at (" << pilot.level_labels[f][static_cast<std::size_t>(lf)]
                 << ", " << pilot.level_labels[g][static_cast<std::size_t>(lg)] << ")";
          }
        }
        a.name = name.str();
        add(a);
      }
    }
  }
  return out;
}

// The model a design's campaign ANOVA uses (ResolveAnovaModel on the cells: auto is 2way when
// estimable with an error df, else main).
std::string ResolveModel(const std::string& choice, const SearchPilot& pilot, const std::vector<int>& counts) {
  if (choice != "auto") return choice;
  return AllocationEstimable(pilot.levels, counts, estimation::ModelTerms::TwoWay(pilot.factors.size())) ? "2way" : "main";
}

// One flight as the search keeps it.
struct SearchFlight {
  double minutes = 0.0;
  std::vector<double> value, truth;  // per response
};
// (the first flight variant flying the cell so, cell, stream replicate): a cell a variant flies as
// an earlier one does is stored once.
using FlightKey = std::tuple<int, int, std::int64_t>;
using FlightStore = std::map<FlightKey, SearchFlight>;

// A verified design's campaign ANOVA: its run sheet mapped to the pool, its model, the terms of
// the targets and of the null sources.
struct VerifiedModel {
  std::size_t variant = 0;                       // the arm its campaigns fly (flight variant or level set)
  std::vector<std::pair<int, int>> cell_and_q;  // per run: full cell, replicate within the cell
  std::optional<estimation::AnovaModel> model;
  std::vector<std::pair<std::size_t, std::size_t>> targets;  // (response, term)
  std::vector<std::pair<std::size_t, std::size_t>> nulls;    // (response, term)
};

// A part of the search space with flights of its own: the scenario's flight, a flight variant or
// a level set. Its pool is the full factorial of its factors with R replicates per cell.
struct SearchArm {
  int variant = 0;                           // into the flight variants
  int level_set = -1;                        // into DesignSearchSpec::level_sets
  Scenario scenario;                         // what its flights fly
  std::vector<Factor> factors;
  Design pool;                               // design_point: the stream key of the cell
  std::vector<std::vector<int>> levels;      // per cell (standard order)
  std::vector<int> level_counts;
  std::vector<std::pair<int, int>> owner;    // per cell: the (arm, cell) whose stored flights it flies
  std::map<int, int> cell_of_point;          // pool design_point → cell
};

// The arm of level set `set` (index `index` among the arms): the scenario with the factor's levels
// replaced and flight.cells entries on that factor moved to the same values (an entry on a value
// the set lacks matches no cell). A cell whose levels the scenario has keeps the scenario's design
// point as its stream key — its flights are the base arm's; a new cell takes 2^k + j, a key no
// base cell has.
SearchArm LevelSetArm(const Scenario& scenario, const SearchLevelSet& set, const DesignSpec& pool_spec, int index,
                      int set_index) {
  const std::vector<Factor>& base = scenario.factors;
  SearchArm a;
  a.level_set = set_index;
  a.factors = base;
  Factor& f = a.factors[set.factor];
  f.values = set.values;
  f.labels = set.labels;
  a.scenario = scenario;
  a.scenario.factors = a.factors;
  const auto to_set = [&](int base_level) {
    const double v = base[set.factor].values[static_cast<std::size_t>(base_level)];
    const auto it = std::find(set.values.begin(), set.values.end(), v);
    return it == set.values.end() ? -2 : static_cast<int>(it - set.values.begin());
  };
  for (CellFlightSettings& c : a.scenario.simulation.cell_flights) {
    for (auto& [factor, level] : c.levels) {
      if (static_cast<std::size_t>(factor) == set.factor) level = to_set(level);
    }
  }
  a.pool = BuildDesign(a.factors, pool_spec, scenario.seed);
  a.levels = FullFactorialCells(a.factors);
  a.level_counts = FactorLevelCounts(a.levels);
  std::vector<int> point(a.levels.size());
  int fresh = 1 << base.size();
  for (std::size_t c = 0; c < a.levels.size(); ++c) {
    std::vector<int> at_base = a.levels[c];
    const double v = set.values[static_cast<std::size_t>(at_base[set.factor])];
    const auto it = std::find(base[set.factor].values.begin(), base[set.factor].values.end(), v);
    if (it != base[set.factor].values.end()) {
      at_base[set.factor] = static_cast<int>(it - base[set.factor].values.begin());
      point[c] = CellIndex(at_base);
      a.owner.emplace_back(0, point[c]);
    } else {
      point[c] = fresh++;
      a.owner.emplace_back(index, static_cast<int>(c));
    }
    a.cell_of_point[point[c]] = static_cast<int>(c);
  }
  for (DesignRun& r : a.pool.runs) r.design_point = point[static_cast<std::size_t>(r.design_point)];
  return a;
}

// studies.plan.search.levels: [{factor: light, levels: [100, 175, 250]}, …].
std::vector<SearchLevelSet> ParseLevelSets(const Scenario& scenario, const YamlReader& search) {
  std::vector<SearchLevelSet> out;
  const std::vector<YamlReader> entries = search.Sequence("levels");
  if (search.Node()["levels"].IsSequence() && entries.empty()) {
    search.Fail("levels", "expected a list of {factor: NAME, levels: [v1, v2, v3]} entries");
  }
  for (const YamlReader& e : entries) {
    if (!e.Node().IsMap()) e.Fail("", "expected {factor: NAME, levels: [v1, v2, v3]}");
    e.AllowKeys({"factor", "levels"});
    const std::size_t f = ParseQuantitativeFactor(e, scenario.factors, "other levels are searched for quantitative factors only "
                                                                       "(the generator needs a value to fly at)");
    const Factor& factor = scenario.factors[f];
    const std::string& name = factor.name;
    if (!e.Has("levels")) e.Fail("", "the required key 'levels' is missing");
    const NumericLevels levels = ParseNumericLevels(e, 2, "expected a list of two or more numbers, e.g. [100, 175, 250]");
    SearchLevelSet set{.factor = f, .values = levels.values, .labels = levels.labels, .name = name};
    for (std::size_t i = 0; i < levels.labels.size(); ++i) set.name += (i ? ", " : " ") + levels.labels[i];
    if (set.values == factor.values) e.Fail("levels", "these are the scenario's own levels of '" + name + "'; give other ones");
    for (const SearchLevelSet& other : out) {
      if (other.factor == f && other.values == set.values) e.Fail("levels", "the level set " + set.name + " is listed twice");
    }
    out.push_back(std::move(set));
  }
  if (!out.empty() && scenario.simulation.error_model.use_noise &&
      scenario.simulation.error_model.noise_source == ErrorModelSection::NoiseSource::kCells) {
    search.Fail("levels", "error_model.noise.source is cells, which sets the noise per design point of the scenario's design: "
                          "a new level has none; use source thesis or models (functions of the factor values)");
  }
  return out;
}

}  // namespace

bool HasDesignSearch(const Scenario& scenario) {
  // Each level checked before it is indexed: yaml-cpp throws on a key of a missing node.
  const YAML::Node root = ParseYaml(scenario.text, scenario.source);
  if (!root.IsMap()) return false;
  const YAML::Node studies = root["studies"];
  if (!studies.IsDefined() || !studies.IsMap()) return false;
  const YAML::Node plan = studies["plan"];
  return plan.IsDefined() && plan.IsMap() && plan["search"].IsDefined();
}

DesignSearchSpec ParseDesignSearch(const Scenario& scenario) {
  DesignSearchSpec s;
  if (!HasDesignSearch(scenario)) return s;
  const YAML::Node root = ParseYaml(scenario.text, scenario.source);
  const YAML::Node node = root["studies"]["plan"]["search"];
  if (node.IsNull()) return s;
  const YamlReader r(node, "studies.plan.search", scenario.source);
  if (!node.IsMap()) r.Fail("", "expected a mapping such as {max_replicates: 8, cost: {per_minute: 1}}");
  r.AllowKeys({"max_replicates", "pair_max_replicates", "fractions", "cost", "pilot_flights", "finalists", "batch",
               "max_campaigns", "flight_variants", "levels"});
  const auto positive = [&](const char* key, int& value, int low, int high) {
    value = r.Get<int>(key, value);
    if (value < low || value > high) {
      r.Fail(key, "expected a whole number from " + std::to_string(low) + " to " + std::to_string(high) + ", found " +
                      std::to_string(value));
    }
  };
  positive("max_replicates", s.max_replicates, 1, 64);
  positive("pair_max_replicates", s.pair_max_replicates, 0, 12);
  positive("pilot_flights", s.pilot_flights, 2, 100000);
  positive("finalists", s.finalists, 1, 50);
  positive("batch", s.batch, 1, 100000);
  positive("max_campaigns", s.max_campaigns, 1, 1000000);
  s.fractions = r.Get<bool>("fractions", s.fractions);
  if (r.Has("flight_variants")) s.variants = ParseFlightVariants(scenario);
  if (r.Has("levels")) s.level_sets = ParseLevelSets(scenario, r);
  if (r.Has("cost")) {
    const YamlReader cost = r.Child("cost");
    cost.AllowKeys({"per_flight", "per_minute"});
    s.cost_per_flight = cost.Get<double>("per_flight", 0.0);
    s.cost_per_minute = cost.Get<double>("per_minute", 0.0);
    if (!(s.cost_per_flight >= 0.0) || !(s.cost_per_minute >= 0.0) || s.cost_per_flight + s.cost_per_minute <= 0.0) {
      cost.Fail("", "expected per_flight and per_minute ≥ 0, not both 0 (e.g. {per_flight: 50, per_minute: 2})");
    }
  }
  return s;
}

std::vector<SearchTarget> SearchTargets(const SearchPilot& pilot, const std::vector<std::string>& sources) {
  const estimation::ModelTerms two_way = estimation::ModelTerms::TwoWay(pilot.factors.size());
  std::vector<SearchTarget> out;
  for (const std::string& source : sources) {
    if (TermIndex(two_way, pilot.factors, source) == two_way.Size()) {
      throw std::invalid_argument("The named source '" + source + "' is not a main effect or two-factor interaction of " +
                                  "the factors; the design search targets such terms (e.g. height or height*tav).");
    }
  }
  for (std::size_t s = 0; s < pilot.responses.size(); ++s) {
    for (std::size_t t = 0; t < two_way.Size(); ++t) {
      const std::string name = two_way.Name(t, pilot.factors);
      bool named = std::find(sources.begin(), sources.end(), name) != sources.end();
      if (sources.empty()) {
        named = two_way[t].size() == 1 && !pilot.truth[s].empty() &&
                TrueShare(pilot, pilot.truth[s], two_way[t]) >= kDefaultNamedShare;
      }
      if (named) out.push_back({pilot.responses[s], name});
    }
  }
  if (out.empty()) {
    throw std::invalid_argument("The design search has no source to detect: name the sources that matter "
                                "(studies.plan.sources), e.g. [height, light].");
  }
  return out;
}

std::vector<SearchDesign> ScreenDesigns(const SearchPilot& pilot, const std::vector<SearchTarget>& targets,
                                        const DesignSearchSpec& spec, const std::string& model_choice, double alpha) {
  const std::size_t k = pilot.factors.size(), cells = pilot.levels.size();
  const std::vector<int> level_counts = FactorLevelCounts(pilot.levels);
  std::size_t full = 1;
  bool two_level = true;
  for (int n : level_counts) {
    full *= static_cast<std::size_t>(n);
    two_level = two_level && n == 2;
  }
  if (cells != full || pilot.level_labels.size() != k) {
    throw std::invalid_argument("The search pilot must hold the cells of the full factorial of its factors.");
  }
  struct Base {
    int fraction;
    std::vector<int> cells;
    std::string name;
  };
  std::vector<Base> bases;
  std::vector<int> all(cells);
  for (std::size_t c = 0; c < cells; ++c) all[c] = static_cast<int>(c);
  std::string full_name = "2^" + std::to_string(k);
  if (!two_level) {
    full_name.clear();
    for (int n : level_counts) full_name += (full_name.empty() ? "" : "x") + std::to_string(n);
  }
  bases.push_back({0, all, full_name});
  if (spec.fractions && two_level) {
    std::vector<Factor> factors;
    for (std::size_t f = 0; f < k; ++f) {
      factors.push_back({.name = pilot.factors[f], .unit = "", .kind = FactorKind::kQualitative,
                         .values = {kNaN, kNaN}, .labels = pilot.level_labels[f]});
    }
    // Every regular minimum-aberration 2^(k−p) of resolution III or more: k − p ≥ 3 base factors
    // and k ≤ 2^(k−p) − 1 (MinimumAberrationGenerators' domain; below it a main effect would be
    // aliased with another). The resolution is in the name: III aliases main effects with
    // two-factor interactions, IV two-factor interactions with each other, so the model the
    // screening and the verification fit is what the fraction estimates (ResolveModel: 2way when
    // estimable, else main effects).
    const int kk = static_cast<int>(k);
    static const char* const kRoman[] = {"", "I", "II", "III", "IV", "V", "VI", "VII", "VIII", "IX", "X"};
    for (int p = 1; kk - p >= 3 && kk <= (1 << (kk - p)) - 1; ++p) {
      const int resolution = AnalyzeFraction(kk, MinimumAberrationGenerators(kk, p)).resolution;
      if (resolution < 3) break;
      bases.push_back({p, FractionCells(factors, p),
                       "2^(" + std::to_string(k) + "-" + std::to_string(p) + ") res " +
                           (resolution <= 10 ? kRoman[resolution] : std::to_string(resolution))});
    }
  }
  std::vector<std::size_t> response_of(targets.size());
  for (std::size_t i = 0; i < targets.size(); ++i) {
    response_of[i] = static_cast<std::size_t>(
        std::find(pilot.responses.begin(), pilot.responses.end(), targets[i].response) - pilot.responses.begin());
    if (response_of[i] >= pilot.responses.size()) {
      throw std::invalid_argument("The target response '" + targets[i].response + "' is not in the search pilot.");
    }
  }
  std::vector<SearchDesign> out;
  for (const Base& base : bases) {
    for (Allocation& a : Allocations(pilot, base.cells, base.name, spec)) {
      SearchDesign d;
      d.name = a.name;
      d.fraction = base.fraction;
      d.default_replicates = a.default_replicates;
      d.rules = std::move(a.rules);
      d.counts = std::move(a.counts);
      d.model = ResolveModel(model_choice, pilot, d.counts);
      const estimation::ModelTerms terms = ModelNamed(d.model, k);
      if (!AllocationEstimable(pilot.levels, d.counts, terms)) continue;
      for (std::size_t c = 0; c < cells; ++c) {
        d.flights += d.counts[c];
        d.minutes += d.counts[c] * pilot.minutes[c];
      }
      d.cost = spec.cost_per_flight * d.flights + spec.cost_per_minute * d.minutes;
      std::map<std::size_t, std::vector<TermPowerApprox>> by_response;
      d.joint_low = 1.0;
      d.joint_high = 1.0;
      for (std::size_t i = 0; i < targets.size(); ++i) {
        const std::size_t s = response_of[i];
        if (!by_response.count(s)) {
          by_response[s] = AllocationPower({.levels = pilot.levels, .counts = d.counts, .terms = terms,
                                            .means = pilot.means[s], .variances = pilot.variances[s],
                                            .pilot_counts = pilot.counts[s], .alpha = alpha});
        }
        const std::size_t t = TermIndex(terms, pilot.factors, targets[i].source);
        const double p = t < terms.Size() && std::isfinite(by_response[s][t].power) ? by_response[s][t].power : 0.0;
        d.analytic.push_back(p);
        d.joint_low *= p;
        d.joint_high = std::min(d.joint_high, p);
      }
      out.push_back(std::move(d));
    }
  }
  std::stable_sort(out.begin(), out.end(), [](const SearchDesign& a, const SearchDesign& b) {
    return a.cost != b.cost ? a.cost < b.cost : a.flights < b.flights;
  });
  return out;
}

std::vector<SearchDesign> ParetoFront(const std::vector<SearchDesign>& sorted) {
  std::vector<SearchDesign> front;
  double best = -1.0;
  for (const SearchDesign& d : sorted) {
    if (d.joint_low > best + 1e-12) {
      front.push_back(d);
      best = d.joint_low;
    }
  }
  return front;
}

std::string YamlLabel(const std::string& label) {
  char* end = nullptr;
  std::strtod(label.c_str(), &end);
  if (!label.empty() && end != label.c_str() && *end == '\0') return label;
  std::string q = "\"";
  for (char c : label) q += c == '"' ? std::string("\\\"") : std::string(1, c);
  return q + "\"";
}

std::string FactorsSectionYaml(const std::vector<Factor>& factors, const std::string& level_set) {
  std::string y = "factors:                     # level set \"" + level_set + "\"\n";
  for (const Factor& f : factors) {
    y += "  - {name: " + f.name + (f.unit.empty() ? "" : ", unit: " + f.unit) + ", levels: [";
    for (std::size_t l = 0; l < f.labels.size(); ++l) y += (l ? ", " : "") + YamlLabel(f.labels[l]);
    y += "]}\n";
  }
  return y;
}

std::string SearchDesignYaml(const SearchPilot& pilot, const SearchDesign& d) {
  std::ostringstream y;
  y << "design:\n  type: " << (d.fraction ? "fractional" : "full") << "\n";
  if (d.fraction) y << "  fraction: " << d.fraction << "\n";
  if (d.rules.empty()) {
    y << "  replicates: " << d.default_replicates << "\n";
    return y.str();
  }
  y << "  replicates:\n    default: " << d.default_replicates << "\n    cells:\n";
  for (const CellReplicates& rule : d.rules) {
    y << "      - {levels: {";
    for (std::size_t i = 0; i < rule.levels.size(); ++i) {
      const auto [f, l] = rule.levels[i];
      y << (i ? ", " : "") << pilot.factors[static_cast<std::size_t>(f)] << ": "
        << YamlLabel(pilot.level_labels[static_cast<std::size_t>(f)][static_cast<std::size_t>(l)]);
    }
    y << "}, replicates: " << rule.replicates << "}\n";
  }
  return y.str();
}

std::size_t SearchPilotFlightCount(const Scenario& scenario, const DesignSearchSpec& spec) {
  const int per_cell = (spec.pilot_flights + spec.max_replicates - 1) / spec.max_replicates * spec.max_replicates;
  std::size_t cells = std::size_t{1} << scenario.factors.size();
  for (std::size_t v = 1; v < spec.variants.size(); ++v) {
    for (std::size_t c = 0; c < spec.variants[v].same_as.size(); ++c) cells += spec.variants[v].same_as[c] == static_cast<int>(v) ? 1 : 0;
  }
  for (const SearchLevelSet& set : spec.level_sets) {
    std::size_t others = 1, fresh = 0;
    for (std::size_t f = 0; f < scenario.factors.size(); ++f) {
      if (f != set.factor) others *= static_cast<std::size_t>(scenario.factors[f].LevelCount());
    }
    for (double v : set.values) {
      const auto& base = scenario.factors[set.factor].values;
      fresh += std::find(base.begin(), base.end(), v) == base.end() ? 1 : 0;
    }
    cells += fresh * others;
  }
  return cells * static_cast<std::size_t>(per_cell);
}

DesignSearch RunDesignSearch(const Scenario& scenario, const PlanSpec& plan, const DesignSearchSpec& spec,
                             const std::function<void(const FlightResult&)>& on_flight_done) {
  const std::vector<Factor> factors = PilotFactors(scenario);
  if (scenario.analysis.anova.transform != estimation::ResponseTransform::kNone) {
    throw std::invalid_argument(scenario.source + ": analysis.anova.transform: the design search analyses the fitted "
                                "values as they are; set transform: none for the search.");
  }
  const std::size_t k = factors.size(), cells = std::size_t{1} << k;
  const std::vector<std::string> names = ResponseNames(scenario.analysis.noise_model);
  const std::size_t noise_responses = names.size() - 5;
  std::vector<std::size_t> selected;
  for (const std::string& want : plan.responses) {
    const auto it = std::find(names.begin(), names.end(), want);
    if (it == names.end()) throw std::invalid_argument("The response '" + want + "' is not one of the campaign analysis' responses.");
    selected.push_back(static_cast<std::size_t>(it - names.begin()));
  }

  // The pool: the full design with R replicates per cell, stream replicate c·R + q of campaign c.
  const int R = spec.max_replicates;
  const int pilot_campaigns = (spec.pilot_flights + R - 1) / R;
  DesignSpec pool_spec;
  pool_spec.replicates = R;
  pool_spec.randomize = false;
  const Design pool = BuildDesign(factors, pool_spec, scenario.seed);
  // The flight variants: the scenario's only, or variant 0 and studies.plan.search.flight_variants.
  const std::vector<FlightVariant> variants =
      spec.variants.empty()
          ? std::vector<FlightVariant>{{.name = "", .yaml = "", .scenario = scenario, .same_as = std::vector<int>(cells, 0)}}
          : spec.variants;
  // The arms: one per flight variant (the 2^k pool), then one per level set (its own full factorial).
  std::vector<SearchArm> arms;
  for (std::size_t v = 0; v < variants.size(); ++v) {
    if (variants[v].same_as.size() != cells) throw std::logic_error("design search: a flight variant's cells do not match the design");
    SearchArm arm;
    arm.variant = static_cast<int>(v);
    arm.scenario = variants[v].scenario;
    arm.factors = factors;
    arm.pool = pool;
    arm.levels = FullFactorialCells(factors);
    arm.level_counts = std::vector<int>(k, 2);
    for (std::size_t c = 0; c < cells; ++c) {
      arm.owner.emplace_back(variants[v].same_as[c], static_cast<int>(c));
      arm.cell_of_point[static_cast<int>(c)] = static_cast<int>(c);
    }
    arms.push_back(std::move(arm));
  }
  for (std::size_t i = 0; i < spec.level_sets.size(); ++i) {
    arms.push_back(LevelSetArm(scenario, spec.level_sets[i], pool_spec, static_cast<int>(arms.size()), static_cast<int>(i)));
  }
  const auto key_of = [&](std::size_t arm, int cell, std::int64_t stream) {
    const auto [owner, owner_cell] = arms[arm].owner[static_cast<std::size_t>(cell)];
    return FlightKey{owner, owner_cell, stream};
  };
  FlightStore store;
  CampaignRunOptions run;
  run.threads = spec.threads;
  std::size_t flying = 0;  // the arm being flown
  const auto keep = [&](const FlightResult& f) {
    SearchFlight s;
    s.minutes = f.duration / 60.0;
    for (std::size_t j : selected) {
      s.value.push_back(ResponseValue(f, scenario.analysis.noise_model, j));
      s.truth.push_back(j < noise_responses && f.noise[j % kAxes].truth_known ? TrueResponseValue(f, j) : kNaN);
    }
    const int cell = arms[flying].cell_of_point.at(f.design_point);
    store[key_of(flying, cell, static_cast<std::int64_t>(f.campaign) * R + f.replicate)] = std::move(s);
    if (on_flight_done) on_flight_done(f);
  };
  // Flies, under an arm's settings, its pool's units of campaigns [0, campaigns) that `wanted`
  // accepts (campaign, cell, replicate) and are not flown yet (by that arm or one flying the cell the same).
  const auto fly = [&](std::size_t arm, int campaigns, const std::function<bool(int campaign, int cell, int replicate)>& wanted) {
    std::set<std::pair<int, int>> skip;
    std::size_t todo = 0;
    for (int c = 0; c < campaigns; ++c) {
      for (const DesignRun& r : arms[arm].pool.runs) {
        const int cell = arms[arm].cell_of_point.at(r.design_point);
        if (!wanted(c, cell, r.replicate) || store.count(key_of(arm, cell, static_cast<std::int64_t>(c) * R + r.replicate))) {
          skip.insert({c, r.run});
        } else {
          ++todo;
        }
      }
    }
    if (todo == 0) return;
    run.campaigns = campaigns;
    flying = arm;
    FlyFlights(arms[arm].scenario, arms[arm].pool, run, skip, keep);
  };

  DesignSearch out;
  out.scenario = DisplayName(scenario);
  out.alpha = scenario.analysis.anova.alpha;
  out.target = plan.target;
  out.pilot_flights = pilot_campaigns * R;
  // Every arm's pilot; a cell an arm flies as an earlier one does reuses its flights.
  for (std::size_t a = 0; a < arms.size(); ++a) fly(a, pilot_campaigns, [](int, int, int) { return true; });

  // An arm's pilot cell summaries: its pilot flights per cell, in stream-replicate order.
  const auto pilot_of = [&](std::size_t arm) {
    const SearchArm& am = arms[arm];
    const std::string where =
        am.level_set >= 0 ? " (level set '" + spec.level_sets[static_cast<std::size_t>(am.level_set)].name + "')"
        : spec.variants.empty() ? ""
                                : " (flight variant '" + variants[static_cast<std::size_t>(am.variant)].name + "')";
    const std::size_t n_cells = am.levels.size();
    SearchPilot pilot;
    for (const Factor& f : am.factors) {
      pilot.factors.push_back(f.name);
      pilot.level_labels.push_back(f.labels);
    }
    pilot.levels = am.levels;
    pilot.responses = plan.responses;
    pilot.minutes.assign(n_cells, 0.0);
    pilot.means.assign(selected.size(), std::vector<double>(n_cells, 0.0));
    pilot.variances.assign(selected.size(), std::vector<double>(n_cells, 0.0));
    pilot.counts.assign(selected.size(), std::vector<int>(n_cells, 0));
    pilot.truth.assign(selected.size(), std::vector<double>(n_cells, kNaN));
    std::vector<int> flown(n_cells, 0);
    std::vector<std::vector<std::vector<double>>> values(selected.size(), std::vector<std::vector<double>>(n_cells));
    for (std::size_t c = 0; c < n_cells; ++c) {
      for (std::int64_t rho = 0; rho < static_cast<std::int64_t>(pilot_campaigns) * R; ++rho) {
        const auto it = store.find(key_of(arm, static_cast<int>(c), rho));
        if (it == store.end()) continue;
        const SearchFlight& f = it->second;
        pilot.minutes[c] += f.minutes;
        ++flown[c];
        for (std::size_t s = 0; s < selected.size(); ++s) {
          if (std::isfinite(f.value[s])) values[s][c].push_back(f.value[s]);
          if (std::isnan(pilot.truth[s][c])) pilot.truth[s][c] = f.truth[s];
        }
      }
    }
    for (std::size_t c = 0; c < n_cells; ++c) pilot.minutes[c] /= std::max(1, flown[c]);
    for (std::size_t s = 0; s < selected.size(); ++s) {
      bool truth_known = true;
      for (std::size_t c = 0; c < n_cells; ++c) {
        const std::vector<double>& v = values[s][c];
        if (v.size() < 2) {
          throw std::invalid_argument("The search pilot has fewer than two values of " + plan.responses[s] + " in cell " +
                                      std::to_string(c) + where + " (its fits failed); raise studies.plan.search.pilot_flights.");
        }
        double mean = 0.0, ss = 0.0;
        for (double x : v) mean += x / static_cast<double>(v.size());
        for (double x : v) ss += (x - mean) * (x - mean);
        pilot.means[s][c] = mean;
        pilot.variances[s][c] = ss / static_cast<double>(v.size() - 1);
        pilot.counts[s][c] = static_cast<int>(v.size());
        if (!(pilot.variances[s][c] > 0.0)) {
          throw std::invalid_argument("The search pilot's values of " + plan.responses[s] + " do not vary in cell " +
                                      std::to_string(c) + where + "; the power of a test on it is undefined.");
        }
        truth_known = truth_known && std::isfinite(pilot.truth[s][c]);
      }
      if (!truth_known) pilot.truth[s].clear();
    }
    return pilot;
  };
  std::vector<SearchPilot> pilots;
  for (std::size_t a = 0; a < arms.size(); ++a) pilots.push_back(pilot_of(a));
  out.pilot = pilots[0];
  if (!spec.variants.empty()) out.variant_pilots.assign(pilots.begin(), pilots.begin() + static_cast<std::ptrdiff_t>(variants.size()));
  out.level_pilots.assign(pilots.begin() + static_cast<std::ptrdiff_t>(variants.size()), pilots.end());
  const SearchPilot& pilot = pilots[0];

  // Every arm's space, screened on its own pilot, by cost (ties: fewer flights) over all.
  out.targets = SearchTargets(pilot, plan.sources);
  std::vector<SearchDesign> screened;
  for (std::size_t a = 0; a < arms.size(); ++a) {
    for (SearchDesign& d : ScreenDesigns(pilots[a], out.targets, spec, ModelChoiceName(scenario.analysis.anova.model), out.alpha)) {
      d.variant = arms[a].variant;
      d.level_set = arms[a].level_set;
      if (!spec.variants.empty()) {
        d.variant_name = variants[static_cast<std::size_t>(d.variant)].name;
        d.name += ", flight: " + d.variant_name;
      }
      if (d.level_set >= 0) {
        d.levels_name = spec.level_sets[static_cast<std::size_t>(d.level_set)].name;
        d.name += ", levels: " + d.levels_name;
      }
      screened.push_back(std::move(d));
    }
  }
  std::stable_sort(screened.begin(), screened.end(), [](const SearchDesign& a, const SearchDesign& b) {
    return a.cost != b.cost ? a.cost < b.cost : a.flights < b.flights;
  });
  out.screened = screened.size();
  out.front = ParetoFront(screened);
  if (!spec.variants.empty()) out.variant_outcomes = SummariseFlightVariants(variants, screened, plan.target);
  // The finalists of each round: an anchor, the next design (by cost) whose lower bound reaches the
  // target — likely to pass — and, of the designs cheaper than it whose upper bound reaches the
  // target, those with the highest lower bound (the best cheaper gambles). Without an anchor: the
  // cheapest designs whose upper bound reaches it.
  // The anchor's lower bound must clear the target by what max_campaigns can resolve (the Wilson
  // half width at the target, with a fifth more for the analytic error), or it ends undecided.
  const double anchor_power =
      std::min(0.999, plan.target + 1.2 * 1.959963984540054 * std::sqrt(plan.target * (1.0 - plan.target) / spec.max_campaigns));
  std::set<const SearchDesign*> tried;
  const auto round_of = [&]() {
    std::vector<const SearchDesign*> group;
    const SearchDesign* anchor = nullptr;
    for (const SearchDesign& d : screened) {
      if (d.joint_low >= anchor_power && !tried.count(&d)) {
        anchor = &d;
        break;
      }
    }
    if (anchor == nullptr) {
      for (const SearchDesign& d : screened) {
        if (d.joint_high >= plan.target && !tried.count(&d) && static_cast<int>(group.size()) < spec.finalists) group.push_back(&d);
      }
      return group;
    }
    std::vector<const SearchDesign*> cheaper;
    for (const SearchDesign& d : screened) {
      if (&d == anchor) break;
      if (d.joint_high >= plan.target && !tried.count(&d)) cheaper.push_back(&d);
    }
    std::stable_sort(cheaper.begin(), cheaper.end(), [](const SearchDesign* a, const SearchDesign* b) { return a->joint_low > b->joint_low; });
    for (const SearchDesign* d : cheaper) {
      if (static_cast<int>(group.size()) + 1 >= spec.finalists) break;
      group.push_back(d);
    }
    group.push_back(anchor);
    std::stable_sort(group.begin(), group.end(), [](const SearchDesign* a, const SearchDesign* b) { return a->cost < b->cost; });
    return group;
  };
  bool any_finalist = false;
  // The arm a design flies: its flight variant, or (after the variants) its level set.
  const auto arm_of = [&](const SearchDesign& d) {
    return d.level_set >= 0 ? variants.size() + static_cast<std::size_t>(d.level_set) : static_cast<std::size_t>(d.variant);
  };

  // The verification models: the design built on its arm's factors, analysed as `vodoe run` does.
  const auto verified_model = [&](const SearchDesign& d, SearchVerification& v) {
    DesignSpec ds;
    ds.type = d.fraction ? DesignType::kFractional : DesignType::kFull;
    ds.fraction = d.fraction;
    ds.replicates = d.default_replicates;
    ds.cell_replicates = d.rules;
    const SearchArm& am = arms[arm_of(d)];
    const Design design = BuildDesign(am.factors, ds, scenario.seed);
    VerifiedModel m;
    m.variant = arm_of(d);
    for (const DesignRun& r : design.runs) {
      std::vector<int> levels;
      for (const FactorSetting& s : r.levels) levels.push_back(s.level_index);
      m.cell_and_q.emplace_back(CellIndex(levels, am.level_counts), r.replicate);
    }
    m.model.emplace(CampaignAnovaModel(am.scenario, design, d.model));
    const estimation::ModelTerms& terms = m.model->Terms();
    for (const SearchTarget& t : out.targets) {
      const std::size_t s = static_cast<std::size_t>(std::find(plan.responses.begin(), plan.responses.end(), t.response) -
                                                      plan.responses.begin());
      m.targets.emplace_back(s, TermIndex(terms, pilot.factors, t.source));
    }
    for (std::size_t s = 0; s < selected.size(); ++s) {
      const SearchPilot& own = pilots[arm_of(d)];
      if (own.truth[s].empty()) continue;
      for (std::size_t t = 0; t < terms.Size(); ++t) {
        if (TrueShare(own, own.truth[s], terms[t]) > kTrueEffectShare) continue;
        m.nulls.emplace_back(s, t);
        v.null_sources.push_back({plan.responses[s], terms.Name(t, pilot.factors)});
      }
    }
    v.targets.assign(m.targets.size(), {});
    v.nulls.assign(m.nulls.size(), {});
    return m;
  };
  // Campaigns [from, to) of one design: analysed when every response of every run is finite and varies.
  const auto analyse = [&](const VerifiedModel& m, SearchVerification& v, int from, int to) {
    const Eigen::Index runs = static_cast<Eigen::Index>(m.cell_and_q.size());
    std::vector<Eigen::MatrixXd> y(selected.size(), Eigen::MatrixXd(runs, to - from));
    std::vector<int> usable;
    for (int j = from; j < to; ++j) {
      bool ok = true;
      for (Eigen::Index i = 0; i < runs && ok; ++i) {
        const auto [cell, q] = m.cell_and_q[static_cast<std::size_t>(i)];
        const auto it = store.find(key_of(m.variant, cell, static_cast<std::int64_t>(pilot_campaigns + j) * R + q));
        if (it == store.end()) throw std::logic_error("design search: a verification flight was not flown");
        for (std::size_t s = 0; s < selected.size(); ++s) {
          y[s](i, static_cast<Eigen::Index>(usable.size())) = it->second.value[s];
          ok = ok && std::isfinite(it->second.value[s]);
        }
      }
      for (std::size_t s = 0; s < selected.size() && ok; ++s) {
        const auto col = y[s].col(static_cast<Eigen::Index>(usable.size()));
        ok = col.maxCoeff() > col.minCoeff();
      }
      if (ok) usable.push_back(j);
    }
    if (usable.empty()) return;
    std::vector<Eigen::MatrixXd> p(selected.size());
    for (std::size_t s = 0; s < selected.size(); ++s) {
      estimation::AnovaBatch batch;
      m.model->AnalyzeMany(y[s].leftCols(static_cast<Eigen::Index>(usable.size())), batch, /*p_values=*/true);
      p[s] = batch.p;
    }
    const std::size_t terms = m.model->Terms().Size();
    for (std::size_t u = 0; u < usable.size(); ++u) {
      const auto col = static_cast<Eigen::Index>(u);
      bool joint = true, any_null = false;
      for (std::size_t i = 0; i < m.targets.size(); ++i) {
        const auto [s, t] = m.targets[i];
        const bool rejected = t < terms && p[s](static_cast<Eigen::Index>(t), col) < out.alpha;
        ++v.targets[i].analysed;
        v.targets[i].rejected += rejected ? 1 : 0;
        joint = joint && rejected;
      }
      for (std::size_t i = 0; i < m.nulls.size(); ++i) {
        const auto [s, t] = m.nulls[i];
        const bool rejected = p[s](static_cast<Eigen::Index>(t), col) < out.alpha;
        ++v.nulls[i].analysed;
        v.nulls[i].rejected += rejected ? 1 : 0;
        any_null = any_null || rejected;
      }
      ++v.analysed;
      v.joint += joint ? 1 : 0;
      if (!m.nulls.empty()) {
        ++v.any_null.analysed;
        v.any_null.rejected += any_null ? 1 : 0;
      }
    }
  };

  // Sequential verification, round after round of the cheapest finalists.
  for (int round = 0; round < kMaxRounds; ++round) {
    const std::vector<const SearchDesign*> picked = round_of();
    if (picked.empty()) break;
    any_finalist = true;
    std::vector<SearchVerification> group(picked.size());
    std::vector<VerifiedModel> models;
    for (std::size_t i = 0; i < group.size(); ++i) {
      tried.insert(picked[i]);
      group[i].design = *picked[i];
      models.push_back(verified_model(group[i].design, group[i]));
    }
    int done = 0;
    while (true) {
      double reached_cost = std::numeric_limits<double>::infinity();
      for (const SearchVerification& v : group) {
        if (v.decision == "reaches") reached_cost = std::min(reached_cost, v.design.cost);
      }
      std::vector<std::size_t> active;
      for (std::size_t i = 0; i < group.size(); ++i) {
        if (!group[i].decision.empty()) continue;
        if (group[i].design.cost >= reached_cost) {
          group[i].decision = "stopped";  // a cheaper design already reaches the target
        } else {
          active.push_back(i);
        }
      }
      if (active.empty()) break;
      if (done >= spec.max_campaigns) {
        for (std::size_t i : active) group[i].decision = "undecided";
        break;
      }
      const int next = std::min(spec.max_campaigns, done + spec.batch);
      // Each active finalist's flights under its own arm (need[arm][cell]).
      std::vector<std::vector<int>> need(arms.size());
      for (std::size_t a = 0; a < arms.size(); ++a) need[a].assign(arms[a].levels.size(), 0);
      for (std::size_t i : active) {
        std::vector<int>& n = need[arm_of(group[i].design)];
        for (std::size_t c = 0; c < n.size(); ++c) n[c] = std::max(n[c], group[i].design.counts[c]);
      }
      for (std::size_t a = 0; a < arms.size(); ++a) {
        fly(a, pilot_campaigns + next, [&](int c, int cell, int replicate) {
          return c >= pilot_campaigns + done && replicate < need[a][static_cast<std::size_t>(cell)];
        });
      }
      for (std::size_t i : active) {
        SearchVerification& v = group[i];
        analyse(models[i], v, done, next);
        const Interval w = WilsonInterval(v.joint, v.analysed);
        if (v.analysed > 0 && w.low >= plan.target) v.decision = "reaches";
        if (v.analysed > 0 && w.high < plan.target) v.decision = "fails";
      }
      done = next;
    }
    bool reached = false;
    for (SearchVerification& v : group) {
      const Interval w = WilsonInterval(v.joint, v.analysed);
      v.joint_rate = v.analysed ? static_cast<double>(v.joint) / v.analysed : kNaN;
      v.joint_low = w.low;
      v.joint_high = w.high;
      const Interval a = WilsonInterval(v.any_null.rejected, v.any_null.analysed);
      v.any_null_rate = v.any_null.analysed ? static_cast<double>(v.any_null.rejected) / v.any_null.analysed : kNaN;
      v.any_null_low = a.low;
      v.any_null_high = a.high;
      reached = reached || v.decision == "reaches";
      out.finalists.push_back(std::move(v));
    }
    if (reached) break;
  }
  out.flights_flown = store.size();

  // The verdict.
  for (std::size_t i = 0; i < out.finalists.size(); ++i) {
    const SearchVerification& v = out.finalists[i];
    if (v.decision != "reaches") continue;
    if (out.chosen < 0 || v.design.cost < out.finalists[static_cast<std::size_t>(out.chosen)].design.cost) {
      out.chosen = static_cast<int>(i);
    }
  }
  std::string targets;
  for (const SearchTarget& t : out.targets) targets += (targets.empty() ? "" : ", ") + t.response + ": " + t.source;
  if (out.chosen < 0) {
    out.verdict = "The search found no design whose joint power for " + targets + " reaches " + Fixed(plan.target, 2) +
                  (!any_finalist ? ": no design of the space reaches it analytically (raise studies.plan.search.max_replicates)."
                                     : ": the Monte Carlo of the " + std::to_string(out.finalists.size()) +
                                           " cheapest finalists did not clear it (see the finalists).");
    return out;
  }
  const SearchVerification& c = out.finalists[static_cast<std::size_t>(out.chosen)];
  out.design_yaml = SearchDesignYaml(pilots[arm_of(c.design)], c.design) + variants[static_cast<std::size_t>(c.design.variant)].yaml;
  if (c.design.level_set >= 0) {
    out.design_yaml = FactorsSectionYaml(arms[arm_of(c.design)].factors, spec.level_sets[static_cast<std::size_t>(c.design.level_set)].name) +
                      out.design_yaml;
  }
  std::string nulls;
  for (std::size_t i = 0; i < c.null_sources.size(); ++i) {
    const RejectionCount& n = c.nulls[i];
    if (n.analysed == 0) continue;
    const double rate = static_cast<double>(n.rejected) / n.analysed;
    const Interval w = WilsonInterval(n.rejected, n.analysed);
    if (w.low <= out.alpha && w.high >= out.alpha) continue;
    nulls += (nulls.empty() ? "" : ", ") + c.null_sources[i].response + ": " + c.null_sources[i].source + " " + Fixed(rate, 2);
  }
  out.verdict = "Fly '" + c.design.name + "' (" + std::to_string(c.design.flights) + " flights, " +
                Fixed(c.design.minutes, 1) + " flight minutes): the cheapest design the search verified whose joint power (" +
                targets + " all significant in one campaign) reaches " + Fixed(plan.target, 2) + ": " +
                Fixed(c.joint_rate, 2) + " [" + Fixed(c.joint_low, 2) + ", " + Fixed(c.joint_high, 2) + "] over " +
                std::to_string(c.analysed) + " Monte Carlo campaigns. Its spurious-effect risk: P(at least one null source " +
                "significant) = " + Fixed(c.any_null_rate, 2) + " [" + Fixed(c.any_null_low, 2) + ", " +
                Fixed(c.any_null_high, 2) + "]" +
                (nulls.empty() ? "; every null source within Monte Carlo error of alpha."
                               : "; null sources rejected more (or less) often than alpha " + Fixed(out.alpha, 2) + ": " + nulls + ".");
  return out;
}

}  // namespace vodoe::doe
