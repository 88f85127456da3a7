#include "cli/plan_augment.h"

#include <chrono>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "doe/augment_levels.h"
#include "doe/augment_pilot.h"
#include "doe/design_search.h"
#include "doe/pilot_augmentation.h"
#include "results/atomic_file.h"
#include "results/campaign_store.h"
#include "results/plan_report.h"

namespace vodoe::cli {
namespace {

nlohmann::ordered_json Number(double x) {
  return std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json(nullptr);
}

nlohmann::ordered_json Numbers(const std::vector<double>& v) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (double x : v) a.push_back(Number(x));
  return a;
}

std::string Fixed(double x, int digits) {
  if (!std::isfinite(x)) return "-";
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << x;
  return s.str();
}

nlohmann::ordered_json AugmentJson(const doe::Augmentation& a, const doe::PilotReading& pilot, const AugmentOptions& o) {
  nlohmann::ordered_json targets = nlohmann::ordered_json::array(), fits = nlohmann::ordered_json::array(),
                         candidates = nlohmann::ordered_json::array();
  for (std::size_t t = 0; t < a.targets.size(); ++t) {
    targets.push_back({{"response", a.targets[t].response}, {"source", a.targets[t].source},
                       {"significant_in_pilot", static_cast<bool>(a.pilot_significant[t])}});
  }
  for (const doe::PilotFit& f : a.fits) {
    std::vector<bool> own(f.own_variance.begin(), f.own_variance.end());
    fits.push_back({{"response", f.response}, {"model", f.model}, {"pooled_variance", Number(f.pooled_variance)},
                    {"pooled_df", f.pooled_df}, {"cell_variances", Numbers(f.variances)}, {"cell_df", f.variance_df},
                    {"own_variance", own}});
  }
  for (const doe::AugmentCandidate& c : a.candidates) {
    candidates.push_back({{"name", c.name}, {"kind", c.kind}, {"added", c.added}, {"flights", c.flights},
                          {"level_set", c.level_set < 0 ? nlohmann::ordered_json(nullptr)
                                                        : nlohmann::ordered_json(a.level_sets[static_cast<std::size_t>(c.level_set)].name)},
                          {"flight_minutes", Number(c.minutes)}, {"cost", Number(c.cost)}, {"anova_model", c.model},
                          {"assurance", Number(c.assurance)}, {"assurance_se", Number(c.assurance_se)},
                          {"power_p10", Number(c.power_p10)}, {"target_assurance", Numbers(c.target_assurance)},
                          {"target_size", Numbers(c.target_size)}, {"valid", c.valid}, {"note", c.note}});
  }
  nlohmann::ordered_json level_sets = nlohmann::ordered_json::array(), curvature = nlohmann::ordered_json::object();
  for (std::size_t l = 0; l < a.level_sets.size(); ++l) {
    const doe::AugmentCells& cells = a.level_cells[l];
    level_sets.push_back({{"name", a.level_sets[l].name}, {"factor", cells.factors[a.level_sets[l].factor]},
                          {"levels", cells.level_labels[a.level_sets[l].factor]}, {"cells", cells.levels},
                          {"cell_minutes", Numbers(a.level_cell_minutes[l])}});
  }
  for (std::size_t s = 0; s < a.fits.size(); ++s) curvature[a.fits[s].response] = a.curvature_sd[s];
  return {{"pilot", o.pilot}, {"pilot_flights", a.pilot_flights}, {"left_out", pilot.left_out},
          {"pilot_counts", a.pilot_counts}, {"cell_minutes", Numbers(a.cell_minutes)}, {"draws", a.draws},
          {"campaigns_per_draw", a.campaigns_per_draw}, {"max_added", o.max_added}, {"targets", targets},
          {"pilot_joint", a.pilot_joint}, {"fits", fits}, {"added_runs_yaml", a.added_runs_yaml},
          {"design_yaml", a.design_yaml}, {"level_sets", level_sets}, {"curvature_sd", curvature},
          {"assumption", a.assumption}, {"candidates", candidates}};
}

}  // namespace

int RunPlanAugment(const doe::Scenario& scenario, const doe::PlanSpec& plan, const AugmentOptions& options,
                   const std::filesystem::path& dir, OutputFormat format, std::ostream& out) {
  const auto start = std::chrono::steady_clock::now();
  const doe::AnalysisSpec::Anova& anova = scenario.analysis.anova;
  if (anova.transform != estimation::ResponseTransform::kNone || anova.test != doe::AnovaTest::kF ||
      anova.weights != doe::AnovaWeights::kNone) {
    throw std::invalid_argument(scenario.source + ": analysis.anova: the augmentation predicts the power of the F tests of "
                                "the fitted values as they are; set transform: none, test: f and weights: none.");
  }
  if (plan.sources.empty()) {
    throw std::invalid_argument(scenario.source + ": studies.plan.sources: name the sources that must become significant in "
                                "the augmented campaign, e.g. sources: [height, light] (a flown pilot has no known truth to "
                                "choose them from).");
  }
  const doe::AugmentLevels levels = doe::ParseAugmentLevels(scenario, plan.responses);
  const doe::CampaignResults results = results::ReadCampaignHdf5(options.pilot);
  const doe::PilotReading pilot = doe::PilotFromResults(results, scenario, plan.responses, options.pilot);
  std::vector<doe::AugmentTarget> targets;
  for (const std::string& response : plan.responses) {
    for (const std::string& source : plan.sources) targets.push_back({response, source});
  }
  const doe::DesignSearchSpec cost = doe::ParseDesignSearch(scenario);
  doe::AugmentSpec spec;
  spec.draws = options.draws;
  spec.campaigns_per_draw = options.campaigns_per_draw;
  spec.max_added = options.max_added;
  spec.cost_per_flight = cost.cost_per_flight;
  spec.cost_per_minute = cost.cost_per_minute;
  spec.alpha = anova.alpha;
  spec.target = plan.target;
  spec.model_choice = doe::AnovaModelChoiceName(anova.model);
  spec.sstype = static_cast<estimation::SumOfSquares>(anova.sstype);
  spec.seed = scenario.seed;
  spec.threads = options.threads;
  spec.level_sets = levels.sets;
  spec.curvature_sd = levels.curvature_sd;
  const doe::Augmentation a = doe::PlanAugmentation(pilot.data, targets, spec);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  nlohmann::ordered_json j;
  j["scenario"] = doe::DisplayName(scenario);
  j["seed"] = scenario.seed;
  j["alpha"] = spec.alpha;
  j["target"] = spec.target;
  j["seconds"] = seconds;
  j["verdict"] = a.verdict;
  j["chosen"] = a.chosen >= 0 ? nlohmann::ordered_json(a.candidates[static_cast<std::size_t>(a.chosen)].name)
                              : nlohmann::ordered_json(nullptr);
  j["augment"] = AugmentJson(a, pilot, options);
  const std::string json_path = (dir / "plan.json").string();
  const std::string report = results::WritePlanAugmentReport(a, doe::DisplayName(scenario), options.pilot, dir.string());
  j["paths"] = {{"json", json_path}, {"report", report}, {"figure", (dir / "figures" / "plan_augment_assurance.png").string()}};
  results::WriteFileAtomically(json_path, j.dump(2) + "\n", "the plan");
  if (format == OutputFormat::kJson) {
    out << j.dump(2) << "\n";
    return 0;
  }
  out << "vodoe plan --augment: " << doe::DisplayName(scenario) << ", pilot " << options.pilot << " (" << a.pilot_flights
      << " flights" << (pilot.left_out ? ", " + std::to_string(pilot.left_out) + " left out" : std::string()) << "), "
      << a.candidates.size() << " augmentations, " << a.draws << " truth draws x " << a.campaigns_per_draw
      << " campaigns each, in " << Fixed(seconds, 1) << " s; F tests at alpha " << spec.alpha << ", target assurance "
      << spec.target << "\n";
  for (const doe::PilotFit& f : a.fits) {
    out << "  pilot fit of " << f.response << ": " << f.model << ", residual variance " << f.pooled_variance << " on "
        << f.pooled_df << " df\n";
  }
  // The cheapest candidates by cost: every one up to the chosen (or the best) and the next few.
  const int pick = a.chosen >= 0 ? a.chosen : a.best;
  out << "\n  augmentation (cheapest first; * recommended, ! liberal test)      flights  minutes  assurance [p10]\n";
  double best_so_far = -1.0;
  int shown = 0;
  for (std::size_t i = 0; i < a.candidates.size(); ++i) {
    const doe::AugmentCandidate& c = a.candidates[i];
    // The Pareto front of (cost, assurance) among the valid candidates, and the recommended one.
    const bool front = c.valid && std::isfinite(c.assurance) && c.assurance > best_so_far + 1e-12;
    if (front) best_so_far = c.assurance;
    if (!front && static_cast<int>(i) != pick) continue;
    if (++shown > 40 && static_cast<int>(i) != pick) continue;
    out << (static_cast<int>(i) == pick ? "* " : c.valid ? "  " : "! ") << std::left << std::setw(64) << c.name << std::right
        << std::setw(7) << c.flights << std::setw(9) << Fixed(c.minutes, 1) << "  " << Fixed(c.assurance, 2) << " ["
        << Fixed(c.power_p10, 2) << "]\n";
  }
  if (!a.assumption.empty()) out << "\nnew levels: " << a.assumption << "\n";
  out << "\nverdict: " << a.verdict << "\n";
  if (!a.added_runs_yaml.empty()) out << "\n" << a.added_runs_yaml;
  if (!a.design_yaml.empty()) out << "\nthe combined campaign, as a scenario's design section:\n" << a.design_yaml;
  out << "wrote " << json_path << " and " << report << "\n";
  return 0;
}

}  // namespace vodoe::cli
