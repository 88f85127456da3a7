#include "doe/model_building_study.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>

#include <Eigen/Dense>

#include "doe/flight_setup.h"
#include "doe/noise_term_models.h"

namespace vodoe::doe {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kCoefficients[5] = {"N", "K", "T_B", "Q_B", "R"};
constexpr const char* kIntercept = "(Intercept)";

int CoefficientIndex(const std::string& name) {
  for (int c = 0; c < 5; ++c) {
    if (name == kCoefficients[c]) return c;
  }
  return -1;
}

std::string RuleName(const estimation::TermSelectionRule& rule) {
  if (rule.kind == estimation::TermSelectionRule::Kind::kLargestF) return "top" + std::to_string(rule.count);
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "p<%g", rule.alpha);
  return buffer;
}

// The campaign's flights in run-sheet order when it is complete (every run flown to the end);
// empty otherwise.
std::vector<FlightResult> CompleteCampaign(const CampaignResults& results, int campaign) {
  const std::size_t runs = results.design.runs.size();
  std::vector<FlightResult> flights;
  for (const FlightResult& f : results.flights) {
    if (f.campaign == campaign) flights.push_back(f);
  }
  if (flights.size() != runs) return {};
  std::sort(flights.begin(), flights.end(), [](const FlightResult& a, const FlightResult& b) { return a.run < b.run; });
  for (std::size_t k = 0; k < runs; ++k) {
    if (flights[k].run != static_cast<int>(k + 1) || flights[k].status != "completed") return {};
  }
  return flights;
}

// RMS errors of the least-squares model y ~ x (x with its intercept column) on these rows.
struct CrossValidationErrors {
  double loo = kNaN, kfold = kNaN, in_sample = kNaN, actual = kNaN;
};

CrossValidationErrors CrossValidate(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, const Eigen::VectorXd& y_next,
                                    int folds) {
  CrossValidationErrors e;
  const Eigen::Index n = x.rows(), p = x.cols();
  if (n <= p) return e;
  // More folds than runs hold one run each, which is leave-one-out with empty folds besides:
  // k is the runs then (and a k of a million no longer loops a million times per campaign).
  folds = static_cast<int>(std::min<Eigen::Index>(folds, n));
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(x);
  if (qr.rank() < p) return e;
  const Eigen::VectorXd b = qr.solve(y);
  const Eigen::VectorXd residual = y - x * b;
  e.in_sample = std::sqrt(residual.squaredNorm() / static_cast<double>(n));
  if (y_next.allFinite()) e.actual = std::sqrt((x * b - y_next).squaredNorm() / static_cast<double>(n));
  // PRESS: the leave-one-out residual is e_i / (1 − h_ii), h the hat matrix X (XᵀX)⁻¹ Xᵀ.
  const Eigen::MatrixXd xtx_inv = (x.transpose() * x).inverse();
  double press = 0.0;
  bool loo_defined = true;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double h = x.row(i) * xtx_inv * x.row(i).transpose();
    if (!(1.0 - h > 1e-10)) loo_defined = false;
    const double r = residual[i] / (1.0 - h);
    press += r * r;
  }
  if (loo_defined) e.loo = std::sqrt(press / static_cast<double>(n));
  // k-fold: rows i with i mod k = j held out, the model refitted on the rest.
  double sum = 0.0;
  for (int j = 0; j < folds; ++j) {
    std::vector<Eigen::Index> train, test;
    for (Eigen::Index i = 0; i < n; ++i) (i % folds == j ? test : train).push_back(i);
    if (test.empty()) continue;
    if (static_cast<Eigen::Index>(train.size()) <= p) return e;
    Eigen::MatrixXd xt(static_cast<Eigen::Index>(train.size()), p);
    Eigen::VectorXd yt(static_cast<Eigen::Index>(train.size()));
    for (std::size_t t = 0; t < train.size(); ++t) {
      xt.row(static_cast<Eigen::Index>(t)) = x.row(train[t]);
      yt[static_cast<Eigen::Index>(t)] = y[train[t]];
    }
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> fold_qr(xt);
    if (fold_qr.rank() < p) return e;  // a fold without both levels of a term: k-fold undefined
    const Eigen::VectorXd bt = fold_qr.solve(yt);
    for (Eigen::Index i : test) {
      const double r = y[i] - x.row(i).dot(bt);
      sum += r * r;
    }
  }
  e.kfold = std::sqrt(sum / static_cast<double>(n));
  return e;
}

// Sums over campaigns of one coefficient estimate.
struct Accumulator {
  int n = 0, selected = 0;
  double sum = 0.0, sum_sq_error = 0.0, sum_selected = 0.0;
};

}  // namespace

ModelBuildingStudy RunModelBuildingStudy(const CampaignResults& results, const Scenario& scenario,
                                         const ModelBuildingOptions& options) {
  ModelBuildingStudy study;
  study.rule = RuleName(options.rule);
  const ErrorModelSection& em = scenario.simulation.error_model;
  const FlightFactorNames& names = scenario.simulation.factors;
  const Design& design = results.design;
  if (!em.use_noise || design.runs.empty()) return study;

  // The split factor, and how each of its levels maps to the generator's with_yf / without_yf.
  const int yf = [&] {
    for (std::size_t i = 0; i < design.factors.size(); ++i) {
      if (!names.yaw_following.empty() && design.factors[i].name == names.yaw_following) return static_cast<int>(i);
    }
    return -1;
  }();
  std::optional<std::string> split = options.split_by;
  if (!split && yf >= 0 && design.factors[static_cast<std::size_t>(yf)].LevelCount() == 2) split = names.yaw_following;
  if (split && split->empty()) split.reset();
  study.split_factor = split.value_or("");
  const bool split_is_yf = split && yf >= 0 && *split == names.yaw_following;
  const auto level_has_yf = [&](const std::string& label) -> std::optional<bool> {
    if (!split) {
      if (yf >= 0) return std::nullopt;  // one model over flights the generator treats in two ways
      return names.fixed_yaw_following;
    }
    if (!split_is_yf) return yf >= 0 ? std::nullopt : std::optional<bool>(names.fixed_yaw_following);
    const Factor& f = design.factors[static_cast<std::size_t>(yf)];
    if (f.IsQuantitative()) {
      for (std::size_t l = 0; l < f.labels.size(); ++l) {
        if (f.labels[l] == label) return f.values[l] != 0.0;
      }
    }
    return label == names.yaw_following_on;
  };
  study.coefficient_truth_known =
      em.noise_source == ErrorModelSection::NoiseSource::kThesis || em.noise_source == ErrorModelSection::NoiseSource::kModels;

  // The candidate terms: every factor but the split one (the main effects the ANOVA ranks).
  std::vector<std::string> candidates;
  std::optional<std::size_t> split_index;
  for (std::size_t i = 0; i < design.factors.size(); ++i) {
    if (split && design.factors[i].name == *split) {
      split_index = i;
    } else {
      candidates.push_back(design.factors[i].name);
    }
  }
  if (split && !split_index) {
    throw std::invalid_argument("The split factor '" + *split + "' is not a factor of the design.");
  }

  NoiseTermModelOptions fit_options;
  fit_options.split_by = split;
  fit_options.rule = options.rule;
  fit_options.skip_unfittable = true;

  // (response, level) → term → sums; (response, design point) → prediction sums.
  std::map<std::pair<std::string, std::string>, std::map<std::string, Accumulator>> terms;
  std::map<std::pair<std::string, int>, Accumulator> cells;
  std::map<std::pair<std::string, int>, double> cell_truth;
  std::map<std::string, int> unfitted;
  std::vector<std::pair<std::string, std::string>> order;  // (response, level) in first-seen order

  const auto true_model = [&](int c, int axis, const std::string& level) -> const sim::LinearCoefficientModel* {
    const std::optional<bool> with = level_has_yf(level);
    if (!with) return nullptr;
    const sim::CoefficientModels& set = *with ? em.noise_models.with_yf : em.noise_models.without_yf;
    return &set[static_cast<std::size_t>(c)][static_cast<std::size_t>(axis)];
  };

  if (options.folds < 2) throw std::invalid_argument("The k-fold cross-validation needs k >= 2 folds, not " +
                                                       std::to_string(options.folds) + ".");
  std::vector<std::vector<FlightResult>> complete;
  for (int campaign = 0; campaign < results.campaigns; ++campaign) {
    std::vector<FlightResult> flights = CompleteCampaign(results, campaign);
    if (flights.empty()) {
      ++study.skipped_campaigns;
    } else {
      complete.push_back(std::move(flights));
    }
  }
  study.campaigns = static_cast<int>(complete.size());
  // (response, level) → loo / kfold / in-sample / actual sums of squared RMSEs.
  std::map<std::pair<std::string, std::string>, std::array<Accumulator, 4>> cv;
  std::map<std::pair<std::string, std::string>, int> cv_runs;

  for (std::size_t index = 0; index < complete.size(); ++index) {
    CampaignResults one;
    one.design = design;
    one.noise_model = results.noise_model;
    one.flights = complete[index];
    const std::vector<FlightResult>* next = complete.size() > 1 ? &complete[(index + 1) % complete.size()] : nullptr;
    const NoiseTermModels models = FitNoiseTermModels(one, fit_options);
    for (const std::string& u : models.unfitted) ++unfitted[u.substr(0, u.find(':'))];
    for (const CoefficientModelFit& fit : models.fits) {
      const int c = CoefficientIndex(fit.coefficient);
      const std::string response = fit.coefficient + "_" + kAxisNames[static_cast<std::size_t>(fit.axis)];
      const std::pair<std::string, std::string> key{response, fit.split_level};
      if (!terms.count(key)) order.push_back(key);
      std::map<std::string, Accumulator>& acc = terms[key];
      std::map<std::string, double> estimate;
      for (const estimation::Coefficient& coef : fit.model.fit.coefficients) estimate[coef.name] = coef.estimate;
      const sim::LinearCoefficientModel* truth = study.coefficient_truth_known ? true_model(c, fit.axis, fit.split_level) : nullptr;
      std::vector<std::string> rows = {kIntercept};
      rows.insert(rows.end(), candidates.begin(), candidates.end());
      if (truth && truth->present) {
        for (const std::string& t : truth->terms) {
          if (std::find(rows.begin(), rows.end(), t) == rows.end()) rows.push_back(t);
        }
      }
      for (const std::string& t : rows) {
        Accumulator& a = acc[t];
        const auto it = estimate.find(t);
        const double value = it == estimate.end() ? 0.0 : it->second;
        double true_value = kNaN;
        if (truth) {
          true_value = 0.0;
          if (truth->present && t == kIntercept) true_value = truth->coef[0];
          for (std::size_t i = 0; truth->present && i < truth->terms.size(); ++i) {
            if (truth->terms[i] == t) true_value = truth->coef[i + 1];
          }
        }
        ++a.n;
        a.sum += value;
        a.sum_sq_error += (value - true_value) * (value - true_value);
        if (it != estimate.end()) {
          ++a.selected;
          a.sum_selected += value;
        }
      }
      // Cross-validation of this model (its selected terms fixed).
      {
        const std::vector<std::size_t>& model_rows = fit.model.rows;
        const std::vector<std::string>& selected = fit.model.selection.names;
        const Eigen::Index n = static_cast<Eigen::Index>(model_rows.size()), p = static_cast<Eigen::Index>(selected.size()) + 1;
        Eigen::MatrixXd x(n, p);
        Eigen::VectorXd y(n), y_next(n);
        for (Eigen::Index i = 0; i < n; ++i) {
          const std::size_t row = model_rows[static_cast<std::size_t>(i)];
          const std::map<std::string, double> values = FactorValues(design, design.runs[row]);
          x(i, 0) = 1.0;
          for (Eigen::Index j = 1; j < p; ++j) x(i, j) = values.at(selected[static_cast<std::size_t>(j - 1)]);
          y[i] = NoiseCoefficient(one.flights[row].noise[static_cast<std::size_t>(fit.axis)].fit, c);
          y_next[i] = next ? NoiseCoefficient((*next)[row].noise[static_cast<std::size_t>(fit.axis)].fit, c) : kNaN;
        }
        const CrossValidationErrors e = CrossValidate(x, y, y_next, options.folds);
        std::array<Accumulator, 4>& a = cv[key];
        cv_runs[key] = static_cast<int>(n);
        const double values[4] = {e.loo, e.kfold, e.in_sample, e.actual};
        // Only campaigns where every measure is defined, so that the four compare like with like.
        if (std::isfinite(e.loo) && std::isfinite(e.kfold) && std::isfinite(e.in_sample) && std::isfinite(e.actual)) {
          for (int m = 0; m < 4; ++m) {
            ++a[static_cast<std::size_t>(m)].n;
            a[static_cast<std::size_t>(m)].sum_sq_error += values[m] * values[m];
          }
        }
      }
      // Prediction at every cell of this level: intercept + Σ b·x in the coding of the fit.
      for (const DesignRun& run : design.runs) {
        if (run.replicate != 0) continue;
        const std::string level = split_index ? run.levels[*split_index].label : std::string();
        if (level != fit.split_level) continue;
        const std::map<std::string, double> x = FactorValues(design, run);
        double predicted = estimate.count(kIntercept) ? estimate.at(kIntercept) : 0.0;
        for (const auto& [name, b] : estimate) {
          if (name != kIntercept) predicted += b * x.at(name);
        }
        const std::pair<std::string, int> cell_key{response, run.design_point};
        if (!cell_truth.count(cell_key)) {
          double t = kNaN;
          for (const FlightResult& f : one.flights) {
            const AxisNoiseResult& axis = f.noise[static_cast<std::size_t>(fit.axis)];
            if (f.design_point == run.design_point && axis.truth_known) t = NoiseCoefficient(axis.truth, c);
          }
          cell_truth[cell_key] = t;
        }
        Accumulator& a = cells[cell_key];
        ++a.n;
        a.sum += predicted;
        a.sum_sq_error += (predicted - cell_truth[cell_key]) * (predicted - cell_truth[cell_key]);
      }
    }
  }

  const auto rank = [&](const std::string& term) {
    if (term == kIntercept) return -1;
    const auto it = std::find(candidates.begin(), candidates.end(), term);
    return it == candidates.end() ? static_cast<int>(candidates.size()) : static_cast<int>(it - candidates.begin());
  };
  for (const auto& key : order) {
    const sim::LinearCoefficientModel* truth = nullptr;
    const std::string coefficient = key.first.substr(0, key.first.rfind('_'));
    const std::string axis_name = key.first.substr(key.first.rfind('_') + 1);
    int axis = 0;
    for (int a = 0; a < kAxes; ++a) {
      if (axis_name == kAxisNames[static_cast<std::size_t>(a)]) axis = a;
    }
    if (study.coefficient_truth_known) truth = true_model(CoefficientIndex(coefficient), axis, key.second);
    std::vector<TermRecovery> group;
    for (const auto& [term, a] : terms[key]) {
      TermRecovery r;
      r.response = key.first;
      r.split_level = key.second;
      r.term = term;
      r.truth = kNaN;
      if (truth) {
        r.truth = 0.0;
        r.truth_in_model = term == kIntercept ? truth->present : false;
        if (truth->present && term == kIntercept) r.truth = truth->coef[0];
        for (std::size_t i = 0; truth->present && i < truth->terms.size(); ++i) {
          if (truth->terms[i] == term) {
            r.truth = truth->coef[i + 1];
            r.truth_in_model = true;
          }
        }
      }
      r.campaigns = a.n;
      r.selected = a.selected;
      r.selected_rate = a.n ? static_cast<double>(a.selected) / a.n : kNaN;
      r.mean = a.n ? a.sum / a.n : kNaN;
      r.bias = r.mean - r.truth;
      r.rmse = a.n ? std::sqrt(a.sum_sq_error / a.n) : kNaN;
      r.mean_when_selected = a.selected ? a.sum_selected / a.selected : kNaN;
      group.push_back(r);
    }
    // The intercept first, then the candidates in design order, then terms only the truth has.
    std::stable_sort(group.begin(), group.end(),
                     [&](const TermRecovery& a, const TermRecovery& b) { return rank(a.term) < rank(b.term); });
    study.terms.insert(study.terms.end(), group.begin(), group.end());
  }
  for (const auto& [key, a] : cells) {
    CellPrediction p;
    p.response = key.first;
    p.design_point = key.second;
    for (const DesignRun& run : design.runs) {
      if (run.design_point == key.second) {
        p.cell = CellLabel(design, run);
        break;
      }
    }
    p.truth = cell_truth[key];
    p.campaigns = a.n;
    p.mean = a.n ? a.sum / a.n : kNaN;
    p.bias = p.mean - p.truth;
    p.rmse = a.n ? std::sqrt(a.sum_sq_error / a.n) : kNaN;
    study.cells.push_back(p);
  }
  for (const auto& key : order) {
    const auto it = cv.find(key);
    if (it == cv.end()) continue;
    const std::array<Accumulator, 4>& a = it->second;
    const auto rms = [](const Accumulator& acc) { return acc.n ? std::sqrt(acc.sum_sq_error / acc.n) : kNaN; };
    for (const bool loo : {true, false}) {
      CrossValidation v;
      v.response = key.first;
      v.split_level = key.second;
      v.scheme = loo ? "loo" : "kfold";
      v.k = loo ? cv_runs[key] : std::min(options.folds, cv_runs[key]);  // the k CrossValidate used
      v.cv_rmse = rms(a[loo ? 0 : 1]);
      v.in_sample_rmse = rms(a[2]);
      v.actual_rmse = rms(a[3]);
      v.campaigns = a[0].n;
      study.cross_validation.push_back(v);
    }
  }
  for (const auto& [response, count] : unfitted) {
    study.notes.push_back(response + ": no model in " + std::to_string(count) + " of " + std::to_string(study.campaigns) +
                          " campaigns (a constant response, e.g. every flight's term at its bound)");
  }
  return study;
}

}  // namespace vodoe::doe
