#include "doe/plan.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>

#include "doe/campaign_runner.h"
#include "doe/yaml_edit.h"
#include "doe/yaml_reader.h"

namespace vodoe::doe {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kCandidateSource = "<plan candidate>";

// "<plan candidate>:12:5: design.fraction: …" → "design.fraction: …".
std::string StripCandidateLocation(const std::string& message) {
  const std::string prefix = kCandidateSource;
  if (message.rfind(prefix, 0) != 0) return message;
  std::size_t i = prefix.size();
  for (int part = 0; part < 2 && i < message.size() && message[i] == ':'; ++part) {
    std::size_t j = i + 1;
    while (j < message.size() && std::isdigit(static_cast<unsigned char>(message[j]))) ++j;
    if (j == i + 1) break;
    i = j;
  }
  if (message.compare(i, 2, ": ") == 0) i += 2;
  return message.substr(i);
}

// The base scenario's tree without its plan candidates and sweep (a candidate is a campaign).
YAML::Node BaseTree(const Scenario& scenario) {
  YAML::Node root = YAML::Clone(ParseYaml(scenario.text, scenario.source));
  root.remove("sweep");
  if (root["studies"].IsDefined() && root["studies"].IsMap()) {
    YAML::Node studies = root["studies"];
    studies.remove("plan");
    if (studies.size() == 0) root.remove("studies");
  }
  return root;
}

// `blocks_follow_count`: the base scenario blocks by replicate (blocks = its largest cell count),
// so a candidate whose design does not set its own blocks gets one block per replicate of its own
// largest count — `design: {replicates: 2}` over per-cell counts of up to 3 in 3 blocks means 2
// blocks of every cell, not 3 blocks by confounding (refused, or for a power of two silently
// another blocking than the base's).
PlanCandidateSpec BuildCandidate(const YAML::Node& base, const std::string& name, const YAML::Node* factors,
                                 const YAML::Node* design, const YAML::Node* flight, bool blocks_follow_count = false) {
  YAML::Node tree = YAML::Clone(base);
  if (factors) tree["factors"] = YAML::Clone(*factors);
  if (design) {
    if (!tree["design"].IsDefined() || !tree["design"].IsMap()) tree["design"] = YAML::Node(YAML::NodeType::Map);
    YAML::Node d = tree["design"];
    MergeMapping(d, *design);
    if (blocks_follow_count && !(*design)["blocks"].IsDefined() && !(*design)["block_generators"].IsDefined()) {
      d["blocks"] = 1;
      const Scenario unblocked = LoadScenarioText(EmitYaml(tree), kCandidateSource);
      d["blocks"] = std::max(1, LargestCellCount(unblocked, unblocked.design));
    }
  }
  if (flight) {
    if (!tree["flight"].IsDefined() || !tree["flight"].IsMap()) tree["flight"] = YAML::Node(YAML::NodeType::Map);
    YAML::Node f = tree["flight"];
    MergeMapping(f, *flight);
  }
  const std::string base_name = tree["name"].IsDefined() ? tree["name"].Scalar() : "scenario";
  tree["name"] = base_name + "/" + name;
  PlanCandidateSpec c;
  c.name = name;
  c.scenario = LoadScenarioText(EmitYaml(tree), kCandidateSource);
  c.design = BuildScenarioDesign(c.scenario);
  return c;
}

// The candidate's scenario text with design.replicates (and blocks = replicates) left out:
// candidates with the same key share their flights.
std::string GroupKey(const PlanCandidateSpec& c) {
  YAML::Node tree = YAML::Clone(ParseYaml(c.scenario.text, "candidate"));
  tree.remove("name");
  if (tree["design"].IsDefined() && tree["design"].IsMap()) {
    YAML::Node d = tree["design"];
    const bool blocked_by_replicate = c.scenario.design.replicates > 1 && c.scenario.design.blocks == c.scenario.design.replicates;
    // Per-cell counts (a mapping) are part of what the candidate is: only a plain count groups.
    if (!d["replicates"].IsMap()) d.remove("replicates");
    if (blocked_by_replicate) d["blocks"] = "by-replicate";
  }
  return EmitYaml(tree);
}

// Without studies.plan.sources: the main effects with a true effect of at least
// kDefaultNamedShare of the true cell values' variation — the effects a campaign is flown to see;
// a source the truth barely has (the thesis models' small YF terms) would make every candidate fail.
constexpr double kDefaultNamedShare = 0.05;
bool IsDefaultNamed(const SourcePower& sp) {
  return sp.truth == TrueEffect::kYes && sp.source.find('*') == std::string::npos && sp.true_ss_share >= kDefaultNamedShare;
}

std::string Percent(double p) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", p);
  return b;
}

}  // namespace

std::string SpuriousRisk(const PlanCandidateResult& c, double alpha) {
  std::string flagged;
  for (const PlanSourceResult& s : c.sources) {
    if (!s.null_check.computed || !s.null_check.flagged) continue;
    flagged += std::string(flagged.empty() ? "" : ", ") + s.response + ": " + s.source + " " + Percent(s.mc_power) + " (" +
               NullSourceCauseName(s.null_check.cause) + ")";
  }
  std::string out;
  if (std::isfinite(c.any_null_rate)) {
    out = " Its spurious-effect risk: P(at least one null source significant) = " + Percent(c.any_null_rate) + " [" +
          Percent(c.any_null_low) + ", " + Percent(c.any_null_high) + "]";
    out += flagged.empty() ? "; every null source is rejected within Monte Carlo error of alpha " + Percent(alpha) + "."
                           : "; null sources rejected more (or less) often than alpha " + Percent(alpha) + ": " + flagged + ".";
  }
  return out;
}

std::vector<PlanCandidateSpec> DefaultPlanCandidates(const Scenario& scenario) {
  const YAML::Node base = BaseTree(scenario);
  std::vector<PlanCandidateSpec> out;
  // Each candidate has r runs in every cell (a plain count replaces per-cell rules); blocks by
  // replicate (of the largest count, with per-cell rules) become one per replicate of r.
  const bool by_replicate = BlocksByReplicate(scenario);
  for (int r : {1, 2, 3}) {
    YAML::Node design(YAML::NodeType::Map);
    design["replicates"] = r;
    if (by_replicate) design["blocks"] = r;
    out.push_back(BuildCandidate(base, std::to_string(r) + " replicate" + (r == 1 ? "" : "s") + " per cell", nullptr,
                                 &design, nullptr));
  }
  YAML::Node design(YAML::NodeType::Map);
  design["replicates"] = 1;
  if (by_replicate) design["blocks"] = 1;
  YAML::Node flight(YAML::NodeType::Map);
  const double laps = 3 * scenario.simulation.flight.trajectory.laps;
  flight["trajectory"]["laps"] = laps;
  char text[32];
  std::snprintf(text, sizeof text, "%g", laps);
  out.push_back(BuildCandidate(base, std::string("1 replicate, ") + text + " laps", nullptr, &design, &flight));
  return out;
}

PlanSpec ParsePlan(const Scenario& scenario) {
  PlanSpec spec;
  spec.responses = {"N_x", "N_y"};
  const std::string& source = scenario.source;
  const YAML::Node root = ParseYaml(scenario.text, source);
  const YAML::Node studies = root.IsMap() ? root["studies"] : YAML::Node();
  const bool has_plan = studies.IsDefined() && studies.IsMap() && studies["plan"].IsDefined() && !studies["plan"].IsNull();
  if (!has_plan) {
    spec.candidates = DefaultPlanCandidates(scenario);
    return spec;
  }
  const YamlReader r(studies["plan"], "studies.plan", source);
  if (!studies["plan"].IsMap()) r.Fail("", "expected a mapping with candidates:, responses:, sources:, target:, campaigns:");
  // search: the design search's settings (doe/design_search.h, ParseDesignSearch reads them);
  // augment: the new levels of `vodoe plan --augment` (doe/augment_levels.h, ParseAugmentLevels).
  r.AllowKeys({"campaigns", "target", "responses", "sources", "candidates", "search", "augment"});
  spec.campaigns = r.Get<int>("campaigns", spec.campaigns);
  if (spec.campaigns < 1) r.Fail("campaigns", "expected at least 1 campaign, found " + std::to_string(spec.campaigns));
  spec.target = r.Get<double>("target", spec.target);
  if (!(spec.target > 0.0 && spec.target < 1.0)) {
    r.Fail("target", "expected a power strictly between 0 and 1, found " + r.Node()["target"].Scalar());
  }
  if (r.Has("responses")) {
    spec.responses = r.List<std::string>("responses");
    if (spec.responses.empty()) r.Fail("responses", "expected a non-empty list of responses such as [N_x, N_y]");
    const std::vector<std::string> names = ResponseNames(scenario.analysis.noise_model);
    for (const std::string& name : spec.responses) {
      if (std::find(names.begin(), names.end(), name) == names.end()) {
        std::string list;
        for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
        r.Fail("responses", "'" + name + "' is not a response of the campaign analysis (" + list + ")");
      }
    }
  }
  spec.sources = r.List<std::string>("sources");
  if (!r.Has("candidates")) {
    spec.candidates = DefaultPlanCandidates(scenario);
    return spec;
  }
  spec.candidates_listed = true;
  const std::vector<YamlReader> items = r.Sequence("candidates");
  if (items.empty()) r.Fail("candidates", "expected a list of one or more candidates {name:, design:, flight:, factors:}");
  const YAML::Node base = BaseTree(scenario);
  const bool by_replicate = BlocksByReplicate(scenario);
  std::set<std::string> names;
  for (const YamlReader& c : items) {
    c.AllowKeys({"name", "factors", "design", "flight"});
    const std::string name = c.Require<std::string>("name");
    if (name.empty()) c.Fail("name", "a candidate needs a non-empty name");
    if (!names.insert(name).second) c.Fail("name", "the candidate name '" + name + "' is given twice");
    const YAML::Node node = c.Node();
    const YAML::Node factors = node["factors"], design = node["design"], flight = node["flight"];
    if (factors.IsDefined() && !factors.IsSequence()) c.Fail("factors", "expected a list of factors, as the scenario's factors:");
    if (design.IsDefined() && !design.IsMap()) c.Fail("design", "expected a design section (a mapping)");
    if (flight.IsDefined() && !flight.IsMap()) c.Fail("flight", "expected flight settings (a mapping)");
    try {
      spec.candidates.push_back(BuildCandidate(base, name, factors.IsDefined() ? &factors : nullptr,
                                               design.IsDefined() ? &design : nullptr, flight.IsDefined() ? &flight : nullptr,
                                               by_replicate));
    } catch (const ScenarioError& e) {
      c.Fail("", "the candidate '" + name + "' is not a valid campaign: " + StripCandidateLocation(e.what()));
    }
    spec.candidates.back().scenario.source = source + " (plan candidate " + name + ")";
    // The named responses must exist in each candidate's analysis (it is the scenario's).
  }
  return spec;
}

namespace {

struct Group {
  std::vector<std::size_t> members;  // candidate indices
  std::vector<int> replicates;       // sorted, distinct
};

std::vector<Group> GroupCandidates(const PlanSpec& spec) {
  std::vector<Group> groups;
  std::map<std::string, std::size_t> by_key;
  for (std::size_t i = 0; i < spec.candidates.size(); ++i) {
    const std::string key = GroupKey(spec.candidates[i]);
    const auto [it, fresh] = by_key.emplace(key, groups.size());
    if (fresh) groups.emplace_back();
    Group& g = groups[it->second];
    g.members.push_back(i);
    const int r = spec.candidates[i].scenario.design.replicates;
    if (std::find(g.replicates.begin(), g.replicates.end(), r) == g.replicates.end()) g.replicates.push_back(r);
  }
  for (Group& g : groups) std::sort(g.replicates.begin(), g.replicates.end());
  return groups;
}

PowerStudyOptions GroupOptions(const PlanSpec& spec, const Group& g) {
  PowerStudyOptions o;
  o.replicates = g.replicates;
  o.campaigns = spec.campaigns;
  o.threads = spec.threads;
  o.target = spec.target;
  o.responses = spec.responses;
  return o;
}

}  // namespace

std::size_t PlanFlightCount(const PlanSpec& spec) {
  std::size_t n = 0;
  for (const Group& g : GroupCandidates(spec)) {
    n += PowerStudyFlightCount(spec.candidates[g.members.front()].scenario, GroupOptions(spec, g));
  }
  return n;
}

PlanStudy RunPlanStudy(const Scenario& scenario, const PlanSpec& spec,
                       const std::function<void(const FlightResult&)>& on_flight_done) {
  if (spec.candidates.empty()) throw std::invalid_argument("The plan has no candidates.");
  PlanStudy plan;
  plan.scenario = DisplayName(scenario);
  plan.alpha = scenario.analysis.anova.alpha;
  plan.target = spec.target;
  plan.campaigns = spec.campaigns;
  plan.responses = spec.responses;
  plan.candidates.resize(spec.candidates.size());
  const std::vector<Group> groups = GroupCandidates(spec);
  std::set<std::string> named_seen;
  for (std::size_t gi = 0; gi < groups.size(); ++gi) {
    const Group& g = groups[gi];
    const Scenario& s = spec.candidates[g.members.front()].scenario;
    // The study keeps per flight only the numbers it needs (its memory is flat in the campaigns).
    const PowerStudy study = RunPowerStudy(s, GroupOptions(spec, g), on_flight_done);
    plan.flights_flown += study.flights;
    const std::vector<std::string> names = ResponseNames(s.analysis.noise_model);
    const std::size_t noise_responses = names.size() - 5;
    for (std::size_t m : g.members) {
      const PlanCandidateSpec& c = spec.candidates[m];
      PlanCandidateResult& out = plan.candidates[m];
      out.name = c.name;
      out.group = static_cast<int>(gi);
      out.flights = static_cast<int>(c.design.runs.size());
      out.replicates = c.scenario.design.replicates;
      out.anova_model = ResolveAnovaModel(c.scenario, c.design);
      double seconds = 0.0;
      for (const DesignRun& run : c.design.runs) {
        const auto it = study.mean_duration.find(run.design_point);
        if (it != study.mean_duration.end()) seconds += it->second;
      }
      out.flight_minutes = seconds / 60.0;
      const std::size_t point =
          static_cast<std::size_t>(std::find(study.replicates.begin(), study.replicates.end(), out.replicates) -
                                   study.replicates.begin());
      for (const ResponsePower& rp : study.responses) {
        std::vector<PlanSourceResult> named, null;
        for (const SourcePower& sp : rp.sources) {
          const PowerPoint& p = sp.points[point];
          PlanSourceResult r;
          r.response = rp.response;
          r.source = sp.source;
          r.truth = sp.truth;
          r.in_model = p.in_model;
          r.analysed = p.analysed;
          r.rejected = p.rejected;
          r.mc_power = p.mc_power;
          r.mc_low = p.mc_low;
          r.mc_high = p.mc_high;
          r.mc_se = p.analysed > 0 ? std::sqrt(p.mc_power * (1.0 - p.mc_power) / p.analysed) : kNaN;
          r.analytic_power = p.power;
          r.analytic_power_true = p.power_true;
          r.note = p.note.empty() ? rp.error : p.note;
          r.null_check = p.null_check;
          if (!p.in_model) continue;
          r.true_share = sp.true_ss_share;
          r.named = spec.sources.empty() ? IsDefaultNamed(sp)
                                         : std::find(spec.sources.begin(), spec.sources.end(), sp.source) != spec.sources.end();
          if (r.named) named_seen.insert(sp.source);
          if (r.named) {
            named.push_back(r);
          } else if (sp.truth != TrueEffect::kYes) {
            null.push_back(r);
          }
        }
        out.sources.insert(out.sources.end(), named.begin(), named.end());
        out.sources.insert(out.sources.end(), null.begin(), null.end());
        if (rp.index < noise_responses) {
          out.terms.push_back({.response = rp.response, .flights = rp.fit_error.flights, .bias = rp.fit_error.bias,
                               .rmse = rp.fit_error.rmse, .rel_bias = rp.fit_error.rel_bias, .rel_rmse = rp.fit_error.rel_rmse});
        }
      }
      out.any_null = study.any_null[point];
      const Interval spurious = WilsonInterval(out.any_null.rejected, out.any_null.analysed);
      out.any_null_rate = out.any_null.analysed ? static_cast<double>(out.any_null.rejected) / out.any_null.analysed : kNaN;
      out.any_null_low = spurious.low;
      out.any_null_high = spurious.high;
      // Whether every named source with a true effect reaches the target.
      out.worst_power = kNaN;
      bool any = false;
      out.reaches_target = true;
      for (const PlanSourceResult& r : out.sources) {
        if (!r.named || r.truth == TrueEffect::kNo) continue;
        const double p = std::isfinite(r.mc_power) ? r.mc_power : 0.0;
        if (!any || p < out.worst_power) {
          out.worst_power = p;
          out.worst_source = r.response + ": " + r.source;
        }
        any = true;
        if (p < spec.target) out.reaches_target = false;
      }
      if (!any) out.reaches_target = false;
    }
  }
  for (const std::string& want : spec.sources) {
    if (!named_seen.count(want)) {
      throw std::invalid_argument("The named source '" + want + "' is not a term of any candidate's ANOVA model of " +
                                  "the named responses; name a factor or interaction such as height or height*tav.");
    }
  }
  DecidePlan(plan);
  return plan;
}

void DecidePlan(PlanStudy& plan) {
  plan.chosen = -1;
  for (std::size_t i = 0; i < plan.candidates.size(); ++i) {
    const PlanCandidateResult& c = plan.candidates[i];
    if (!c.reaches_target) continue;
    if (plan.chosen < 0) {
      plan.chosen = static_cast<int>(i);
      continue;
    }
    const PlanCandidateResult& best = plan.candidates[static_cast<std::size_t>(plan.chosen)];
    if (c.flight_minutes < best.flight_minutes || (c.flight_minutes == best.flight_minutes && c.flights < best.flights)) {
      plan.chosen = static_cast<int>(i);
    }
  }
  if (plan.chosen >= 0) {
    const PlanCandidateResult& c = plan.candidates[static_cast<std::size_t>(plan.chosen)];
    char minutes[32];
    std::snprintf(minutes, sizeof minutes, "%.1f", c.flight_minutes);
    plan.verdict = "Fly '" + c.name + "': the cheapest candidate (" + std::to_string(c.flights) + " flights, " + minutes +
                   " flight minutes) whose Monte Carlo power reaches " + Percent(plan.target) +
                   " for every named source (the weakest, " + c.worst_source + ", has " + Percent(c.worst_power) + ")." +
                   SpuriousRisk(c, plan.alpha);
    return;
  }
  // None reaches it: the candidate whose weakest named source comes closest.
  int closest = -1;
  for (std::size_t i = 0; i < plan.candidates.size(); ++i) {
    const PlanCandidateResult& c = plan.candidates[i];
    if (!std::isfinite(c.worst_power)) continue;
    if (closest < 0 || c.worst_power > plan.candidates[static_cast<std::size_t>(closest)].worst_power) closest = static_cast<int>(i);
  }
  if (closest < 0) {
    plan.verdict = "No candidate has a named source with a true effect to detect; name the sources that matter "
                   "(studies.plan.sources) among the terms with a true effect.";
    return;
  }
  const PlanCandidateResult& c = plan.candidates[static_cast<std::size_t>(closest)];
  plan.verdict = "No candidate reaches " + Percent(plan.target) + " for every named source; the closest is '" + c.name +
                 "', where " + c.worst_source + " has power " + Percent(c.worst_power) + ", short by " +
                 Percent(plan.target - c.worst_power) + "." + SpuriousRisk(c, plan.alpha);
}

}  // namespace vodoe::doe
