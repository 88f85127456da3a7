#include "doe/noise_term_models.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

#include "doe/analysis_spec.h"
#include "doe/fitted_scenario_text.h"
#include "estimation/linear_model/factorial_data.h"
#include "estimation/linear_model/model_terms.h"
#include "sim/vo_error/noise_coefficients.h"

namespace vodoe::doe {
namespace {

constexpr const char* kCoefficients[5] = {"N", "K", "T_B", "Q_B", "R"};


int CoefficientCount(estimation::NoiseModelKind model) {
  switch (model) {
    case estimation::NoiseModelKind::kNK: return 2;
    case estimation::NoiseModelKind::kNKGM: return 4;
    case estimation::NoiseModelKind::kNKGMR:
    case estimation::NoiseModelKind::kAuto: return 5;
  }
  return 5;
}

}  // namespace

double NoiseCoefficient(const estimation::NoiseTerms& t, int c) {
  switch (c) {
    case 0: return t.n;
    case 1: return t.k;
    case 2: return t.t_b;
    case 3: return t.q_b;
    default: return t.r;
  }
}

NoiseTermModels FitNoiseTermModels(const CampaignResults& results, const NoiseTermModelOptions& options) {
  estimation::ValidateRule(options.rule);
  const Design& design = results.design;
  const std::size_t flights = results.flights.size();
  if (flights != design.runs.size()) {
    throw std::invalid_argument("The campaign has " + std::to_string(flights) + " flights but " +
                                std::to_string(design.runs.size()) + " runs; the noise-term models need one flight per run.");
  }
  NoiseTermModels out;
  std::optional<std::size_t> split;
  if (options.split_by) {
    for (std::size_t i = 0; i < design.factors.size(); ++i) {
      if (design.factors[i].name == *options.split_by) split = i;
    }
    if (!split) {
      std::string known;
      for (const Factor& f : design.factors) known += (known.empty() ? "" : ", ") + f.name;
      throw std::invalid_argument("The split factor '" + *options.split_by + "' is not a factor of the campaign (" + known + ").");
    }
    if (design.factors[*split].LevelCount() != 2) {
      throw std::invalid_argument("The split factor '" + *options.split_by + "' has " +
                                  std::to_string(design.factors[*split].LevelCount()) +
                                  " levels; the scenario's with_yf / without_yf models need exactly two.");
    }
    out.split_factor = *options.split_by;
    out.split_levels = design.factors[*split].labels;
  }
  // Regressors: every factor but the split one, in natural units (a qualitative factor as its
  // level index, the simulator's coding); the split factor last, as text.
  estimation::FactorialData data;
  std::size_t regressors = 0;
  for (std::size_t i = 0; i < design.factors.size(); ++i) {
    if (split && i == *split) continue;
    Eigen::VectorXd v(static_cast<Eigen::Index>(flights));
    for (std::size_t k = 0; k < flights; ++k) {
      const FactorSetting& s = design.runs[k].levels[i];
      v[static_cast<Eigen::Index>(k)] = design.factors[i].IsQuantitative() ? s.value : static_cast<double>(s.level_index);
    }
    data.AddQualitativeNumeric(design.factors[i].name, v);
    ++regressors;
  }
  if (split) {
    std::vector<std::string> labels;
    for (std::size_t k = 0; k < flights; ++k) labels.push_back(design.runs[k].levels[*split].label);
    data.AddQualitative(out.split_factor, labels);
  }
  const estimation::ModelTerms terms = estimation::ModelTerms::MainEffects(regressors);

  for (int c = 0; c < CoefficientCount(results.noise_model); ++c) {
    for (int a = 0; a < kAxes; ++a) {
      Eigen::VectorXd y(static_cast<Eigen::Index>(flights));
      for (std::size_t k = 0; k < flights; ++k) {
        y[static_cast<Eigen::Index>(k)] = NoiseCoefficient(results.flights[k].noise[static_cast<std::size_t>(a)].fit, c);
      }
      const std::string response = std::string(kCoefficients[c]) + "_" + kAxisNames[static_cast<std::size_t>(a)];
      std::vector<estimation::SelectedModel> fits;
      try {
        fits = estimation::SelectAndFit(data, y, terms, options.rule,
                                        split ? std::optional<std::string>(out.split_factor) : std::nullopt);
      } catch (const std::invalid_argument& e) {
        if (!options.skip_unfittable) throw std::invalid_argument("The model of " + response + " cannot be fitted: " + e.what());
        out.unfitted.push_back(response + ": " + e.what());
        continue;
      }
      for (estimation::SelectedModel& m : fits) {
        CoefficientModelFit f;
        f.coefficient = kCoefficients[c];
        f.axis = a;
        f.split_level = m.split_level;
        f.with_yf = split && m.split_level == out.split_levels[1];
        sim::LinearCoefficientModel lin;
        lin.present = true;
        lin.terms = m.selection.names;
        for (const estimation::Coefficient& coef : m.fit.coefficients) lin.coef.push_back(coef.estimate);
        sim::CoefficientModels& set = f.with_yf ? out.models.with_yf : out.models.without_yf;
        set[static_cast<std::size_t>(c)][static_cast<std::size_t>(a)] = lin;
        if (!split) out.models.with_yf[static_cast<std::size_t>(c)][static_cast<std::size_t>(a)] = lin;
        f.model = std::move(m);
        out.fits.push_back(std::move(f));
      }
    }
  }
  return out;
}

std::string FittedScenarioYaml(const Manifest& manifest, const LoggedCampaign& campaign, const NoiseTermModels& models) {
  const CampaignResults& results = campaign.results;
  const Design& design = results.design;
  std::ostringstream y;
  y << "# Written by `vodoe fit` from the logged campaign '" << manifest.name << "' (" << manifest.source << ", "
    << results.flights.size() << " flights): the per-factor models of the noise terms fitted to its flights\n"
       "# (ANOVA-driven terms, least squares in natural units";
  if (!models.split_factor.empty()) y << ", split by " << models.split_factor;
  y << "), so that `vodoe run` simulates campaigns with the same noise.\n";
  y << "name: " << YamlQuoted(manifest.name + "-fitted") << "\n";
  y << "description: " << YamlQuoted("noise-term models fitted by vodoe fit to the logged campaign " + manifest.name) << "\n";
  y << "seed: 1\n";
  y << FactorsYaml(manifest);
  // Replicates: flights per cell of the full factorial (the largest count when unbalanced).
  std::map<int, int> per_cell;
  for (const DesignRun& run : design.runs) ++per_cell[run.design_point];
  int replicates = 1, fewest = 1 << 30;
  for (const auto& [cell, count] : per_cell) {
    replicates = std::max(replicates, count);
    fewest = std::min(fewest, count);
  }
  if (static_cast<int>(per_cell.size()) < design.design_points || fewest != replicates) {
    y << "# The logged campaign was unbalanced (" << per_cell.size() << " of " << design.design_points
      << " cells flown, " << (per_cell.size() < static_cast<std::size_t>(design.design_points) ? 0 : fewest) << " to "
      << replicates << " flights per cell): the design below is the full factorial with the largest count.\n";
  }
  y << "design: {type: full, replicates: " << replicates << ", randomize: true}\n";
  // The flight: the logs' VO rate; the height, TAV and yaw-following factors by name when the
  // campaign has them (the trajectory of the thesis otherwise).
  std::vector<double> rates;
  for (const IngestedFlight& f : campaign.flights) rates.push_back(f.rate_hz);
  std::sort(rates.begin(), rates.end());
  const double rate = rates.empty() ? 15.0 : rates[rates.size() / 2];
  auto has = [&](const std::string& name, bool numeric) {
    for (const Factor& f : manifest.factors) {
      if (f.name == name && (!numeric || f.IsQuantitative())) return true;
    }
    return false;
  };
  y << "flight:\n  factors: {";
  std::string sep;
  if (has("height", true)) {
    y << "height: height";
    sep = ", ";
  } else {
    y << "height: \"\"";
    sep = ", ";
  }
  y << sep << (has("tav", true) ? "tav: tav" : "tav: \"\"");
  if (!models.split_factor.empty()) {
    y << ", yaw_following: " << YamlQuoted(models.split_factor) << ", yaw_following_on: " << YamlQuoted(models.split_levels[1]);
  } else {
    y << ", yaw_following: \"\"";
  }
  y << "}\n  vo: {rate: " << YamlNumber(rate) << "}\n";
  y << "error_model:\n  components: [noise]\n  noise:\n    source: models\n    non_positive_policy: thesis\n"
       "    models:\n";
  auto write_set = [&](const char* key, const sim::CoefficientModels& set) {
    y << "      " << key << ":\n";
    for (int c = 0; c < 5; ++c) {
      bool any = false;
      for (int a = 0; a < kAxes; ++a) any = any || set[static_cast<std::size_t>(c)][static_cast<std::size_t>(a)].present;
      if (!any) continue;
      y << "        " << kCoefficients[c] << ":\n";
      for (int a = 0; a < kAxes; ++a) {
        const sim::LinearCoefficientModel& m = set[static_cast<std::size_t>(c)][static_cast<std::size_t>(a)];
        if (!m.present) continue;
        y << "          " << kAxisNames[static_cast<std::size_t>(a)] << ": {terms: [";
        for (std::size_t i = 0; i < m.terms.size(); ++i) y << (i ? ", " : "") << YamlQuoted(m.terms[i]);
        y << "], coef: [";
        for (std::size_t i = 0; i < m.coef.size(); ++i) y << (i ? ", " : "") << YamlNumber(m.coef[i]);
        y << "]}\n";
      }
    }
  };
  write_set("without_yf", models.models.without_yf);
  if (!models.split_factor.empty()) write_set("with_yf", models.models.with_yf);
  y << AnalysisYaml(manifest.analysis);
  return y.str();
}

}  // namespace vodoe::doe
