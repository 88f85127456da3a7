#include "doe/power_study.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <utility>

#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/distributions/non_central_f.hpp>

#include "doe/anova_transforms.h"
#include "doe/campaign_runner.h"
#include "doe/campaign_test.h"
#include "doe/null_source_checks.h"
#include "doe/yaml_reader.h"
#include "estimation/linear_model/response_transform.h"
#include "estimation/linear_model/anova.h"
#include "estimation/linear_model/factorial_data.h"
#include "estimation/linear_model/model_terms.h"

namespace vodoe::doe {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// A source is null in the truth when its share of the true cell values' corrected total sum of
// squares is below this (see the header: round-off leaves ~1e-30 relative).
constexpr double kTrueEffectShare = 1e-10;

// The ANOVA model of one replicate count, with the projections of each cell's indicator (the
// bias of SS computed from estimated cell means, see the header).
struct ModelAt {
  int replicates = 0;
  std::string terms;                           // "main" / "2way" / "full"
  std::optional<estimation::AnovaModel> model;
  std::string error;                           // why there is no model
  std::vector<std::size_t> cell_of_run;        // index into the pilot's cell list
  Eigen::MatrixXd indicator_ss;                // terms × cells: SS_t(1_c)
  Eigen::RowVectorXd indicator_error_ss;       // cells: SS_E(1_c)
};

ModelAt BuildModelAt(const Scenario& scenario, const Design& design, int replicates,
                     const std::map<int, std::size_t>& cell_index) {
  ModelAt m;
  m.replicates = replicates;
  m.terms = ResolveAnovaModel(scenario, design);
  for (const DesignRun& run : design.runs) {
    const auto it = cell_index.find(run.design_point);
    if (it == cell_index.end()) {
      throw std::invalid_argument("Design point " + std::to_string(run.design_point) + " of the design with " +
                                  std::to_string(replicates) + " replicates per cell has no flight in the pilot.");
    }
    m.cell_of_run.push_back(it->second);
  }
  try {
    m.model.emplace(CampaignAnovaModel(scenario, design, m.terms));
  } catch (const std::invalid_argument& e) {
    m.error = "the " + m.terms + " ANOVA model cannot be fitted with " + std::to_string(replicates) +
              " replicate" + (replicates == 1 ? "" : "s") + " per cell: " + e.what();
    return m;
  }
  Eigen::MatrixXd indicators = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(design.runs.size()),
                                                     static_cast<Eigen::Index>(cell_index.size()));
  for (std::size_t i = 0; i < m.cell_of_run.size(); ++i) {
    indicators(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(m.cell_of_run[i])) = 1.0;
  }
  estimation::AnovaBatch batch;
  m.model->AnalyzeMany(indicators, batch, /*p_values=*/false);
  m.indicator_ss = batch.ss;
  m.indicator_error_ss = batch.error_ss;
  return m;
}

Eigen::VectorXd PerRun(const ModelAt& m, const std::vector<double>& per_cell) {
  Eigen::VectorXd y(static_cast<Eigen::Index>(m.cell_of_run.size()));
  for (std::size_t i = 0; i < m.cell_of_run.size(); ++i) y[static_cast<Eigen::Index>(i)] = per_cell[m.cell_of_run[i]];
  return y;
}

// The analytic numbers of every term of one model for one response.
struct AnalyticTerms {
  std::vector<double> lambda, power, lambda_true, power_true, true_ss;
  double true_total_ss = kNaN;
  double lambda_error = kNaN;
};

AnalyticTerms AnalyticAt(const ModelAt& m, const ResponsePower& r, const std::vector<double>& inverse_n, double alpha) {
  AnalyticTerms a;
  const std::size_t terms = m.model->TermNames().size();
  a.lambda.assign(terms, kNaN);
  a.power.assign(terms, kNaN);
  a.lambda_true.assign(terms, kNaN);
  a.power_true.assign(terms, kNaN);
  a.true_ss.assign(terms, kNaN);
  if (!r.error.empty()) return a;
  const double df2 = m.model->ErrorDf();
  const estimation::AnovaTable table = m.model->Analyze(PerRun(m, r.cell_means));
  for (std::size_t t = 0; t < terms; ++t) {
    double bias = 0.0;
    for (std::size_t c = 0; c < inverse_n.size(); ++c) {
      bias += m.indicator_ss(static_cast<Eigen::Index>(t), static_cast<Eigen::Index>(c)) * inverse_n[c];
    }
    const double df1 = m.model->TermDf()[static_cast<Eigen::Index>(t)];
    a.lambda[t] = std::max(0.0, table.sources[t].ss / r.sigma2 - bias);
    a.power[t] = NoncentralFPower(df1, df2, a.lambda[t], alpha);
  }
  double error_bias = 0.0;
  for (std::size_t c = 0; c < inverse_n.size(); ++c) {
    error_bias += m.indicator_error_ss[static_cast<Eigen::Index>(c)] * inverse_n[c];
  }
  a.lambda_error = std::max(0.0, table.error.ss / r.sigma2 - error_bias);
  if (!r.true_values.empty()) {
    const estimation::AnovaTable truth = m.model->Analyze(PerRun(m, r.true_values));
    a.true_total_ss = truth.total.ss;
    for (std::size_t t = 0; t < terms; ++t) {
      const double df1 = m.model->TermDf()[static_cast<Eigen::Index>(t)];
      a.true_ss[t] = truth.sources[t].ss;
      a.lambda_true[t] = truth.sources[t].ss / r.sigma2;
      a.power_true[t] = NoncentralFPower(df1, df2, a.lambda_true[t], alpha);
    }
  }
  return a;
}

std::string Plural(int n, const char* word) { return std::to_string(n) + " " + word + (n == 1 ? "" : "s"); }

// A flight is a pure function of (design point, stream replicate), whatever design it is flown in.
using FlightKey = std::pair<int, std::int64_t>;

// The flights of a study as the numbers its analysis reads, in flat arrays: per flight its key,
// duration, completion and the studied responses' values (and their SEs with weights fit_se),
// ≈ 8 bytes a response and 40 bytes of bookkeeping — not the flight's Allan curves and identified
// models, nor a node per flight — so that the study's memory stays within a few MB however many
// campaigns it flies. The truths are kept per design point (the generator's coefficients are a
// function of the cell), with a flight's own only where it differs from its cell's first; the
// reasons of missing values only for flights that have one. Flights are added in any order
// (the runner's callbacks are serialised); Seal() sorts them by key before any lookup, and a
// key added twice keeps its first flight (as std::map::emplace did).
class StudyFlights {
 public:
  StudyFlights(std::size_t responses, bool keep_se) : width_(responses), keep_se_(keep_se) {}

  void Add(const FlightKey& key, const FlightResult& f, estimation::NoiseModelKind model,
           const std::vector<std::size_t>& selected, std::size_t noise_responses) {
    const auto slot = static_cast<std::uint32_t>(keys_.size());
    keys_.push_back(key);
    duration_.push_back(f.duration);
    completed_.push_back(f.status == "completed" ? 1 : 0);
    bool missing = false;
    std::vector<double> truth;
    for (std::size_t j : selected) {
      values_.push_back(ResponseValue(f, model, j));
      missing = missing || !std::isfinite(values_.back());
      if (keep_se_) se_.push_back(ResponseStandardError(f, model, j));
      truth.push_back(j < noise_responses && f.noise[j % kAxes].truth_known ? TrueResponseValue(f, j) : kNaN);
    }
    const auto [cell, fresh] = point_truth_.try_emplace(key.first, truth);
    if (!fresh && !SameNumbers(cell->second, truth)) own_truth_.emplace(slot, std::move(truth));
    if (missing) why_missing_.emplace(slot, std::make_pair(f.status, f.ident.error));
    sealed_ = false;
  }

  // Sorts the flights by key (stable: the first of equal keys is kept). Lookups need it.
  void Seal() {
    order_.resize(keys_.size());
    for (std::uint32_t i = 0; i < order_.size(); ++i) order_[i] = i;
    std::stable_sort(order_.begin(), order_.end(), [&](std::uint32_t a, std::uint32_t b) { return keys_[a] < keys_[b]; });
    order_.erase(std::unique(order_.begin(), order_.end(),
                             [&](std::uint32_t a, std::uint32_t b) { return keys_[a] == keys_[b]; }),
                 order_.end());
    sealed_ = true;
  }

  static constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  // The slot of the flight of `key`, or kNone.
  std::uint32_t Find(const FlightKey& key) const {
    if (!sealed_) throw std::logic_error("StudyFlights::Find before Seal");
    const auto it = std::lower_bound(order_.begin(), order_.end(), key,
                                     [&](std::uint32_t a, const FlightKey& k) { return keys_[a] < k; });
    return it != order_.end() && keys_[*it] == key ? *it : kNone;
  }
  // Every distinct flight's slot, in key order.
  const std::vector<std::uint32_t>& Slots() const { return order_; }
  std::size_t Size() const { return order_.size(); }

  const FlightKey& Key(std::uint32_t slot) const { return keys_[slot]; }
  double Value(std::uint32_t slot, std::size_t s) const { return values_[slot * width_ + s]; }
  double Se(std::uint32_t slot, std::size_t s) const { return keep_se_ ? se_[slot * width_ + s] : kNaN; }
  double Truth(std::uint32_t slot, std::size_t s) const {
    const auto own = own_truth_.find(slot);
    return own != own_truth_.end() ? own->second[s] : point_truth_.at(keys_[slot].first)[s];
  }
  double Duration(std::uint32_t slot) const { return duration_[slot]; }
  bool Completed(std::uint32_t slot) const { return completed_[slot] != 0; }
  // The flight's status and identification error when one of its values is missing (else empty).
  std::pair<std::string, std::string> WhyMissing(std::uint32_t slot) const {
    const auto it = why_missing_.find(slot);
    return it == why_missing_.end() ? std::pair<std::string, std::string>() : it->second;
  }

 private:
  // Equal as stored numbers (NaN equal to NaN): a truth that is the cell's is not kept again.
  static bool SameNumbers(const std::vector<double>& a, const std::vector<double>& b) {
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (!(a[i] == b[i] || (std::isnan(a[i]) && std::isnan(b[i])))) return false;
    }
    return true;
  }
  std::size_t width_;
  bool keep_se_;
  bool sealed_ = false;
  std::vector<FlightKey> keys_;
  std::vector<std::uint32_t> order_;
  std::vector<double> values_, se_, duration_;
  std::vector<std::uint8_t> completed_;
  std::map<int, std::vector<double>> point_truth_;
  std::map<std::uint32_t, std::vector<double>> own_truth_;
  std::map<std::uint32_t, std::pair<std::string, std::string>> why_missing_;
};

// The slot of the flight of `run` in campaign c of a design of stride `stride`, or kNone.
std::uint32_t FindFlight(const StudyFlights& store, std::int64_t stride, int c, const DesignRun& run) {
  return store.Find({run.design_point, static_cast<std::int64_t>(c) * stride + run.replicate});
}

// The pilot of one response (studied response s, ResponseNames index `index`): cell means, pooled
// variance, truth; `pilot` lists every flight of the largest design with its cell.
ResponsePower EstimatePilot(const StudyFlights& store, const std::vector<std::pair<std::size_t, std::uint32_t>>& pilot, std::size_t cells,
                            std::size_t s, std::size_t index, const std::string& name, std::size_t noise_responses,
                            std::vector<double>& inverse_n) {
  ResponsePower r;
  r.response = name;
  r.index = index;
  std::vector<std::vector<double>> values(cells);
  r.truth_known = index < noise_responses && !pilot.empty();
  std::vector<double> truth(cells, kNaN);
  for (const auto& [c, f] : pilot) {
    const double v = store.Value(f, s);
    if (std::isfinite(v)) {
      values[c].push_back(v);
      if (v <= 0.0) ++r.pilot_non_positive;
    } else {
      ++r.pilot_missing;
    }
    if (r.truth_known) {
      const double t = store.Truth(f, s);
      if (std::isnan(t)) {
        r.truth_known = false;
      } else if (std::isnan(truth[c])) {
        truth[c] = t;
      }
    }
  }
  r.cell_means.assign(cells, kNaN);
  r.cell_variances.assign(cells, kNaN);
  r.cell_counts.assign(cells, 0);
  inverse_n.assign(cells, kNaN);
  double pooled = 0.0, df = 0.0, smallest = std::numeric_limits<double>::infinity(), largest = 0.0;
  for (std::size_t c = 0; c < cells; ++c) {
    const std::vector<double>& v = values[c];
    r.pilot_values += static_cast<int>(v.size());
    if (v.empty()) {
      r.error = "the pilot has no value of " + name + " in design point " + std::to_string(c) +
                " (every flight of that cell failed this analysis)";
      continue;
    }
    double mean = 0.0;
    for (double x : v) mean += x;
    mean /= static_cast<double>(v.size());
    double ss = 0.0;
    for (double x : v) ss += (x - mean) * (x - mean);
    r.cell_means[c] = mean;
    r.cell_counts[c] = static_cast<int>(v.size());
    inverse_n[c] = 1.0 / static_cast<double>(v.size());
    pooled += ss;
    df += static_cast<double>(v.size()) - 1.0;
    if (v.size() >= 2) {
      const double var = ss / (static_cast<double>(v.size()) - 1.0);
      r.cell_variances[c] = var;
      smallest = std::min(smallest, var);
      largest = std::max(largest, var);
    }
  }
  r.sigma2_df = df;
  r.sigma2 = df > 0.0 ? pooled / df : kNaN;
  r.cell_variance_ratio = largest > 0.0 && smallest > 0.0 ? largest / smallest : kNaN;
  if (r.error.empty() && df <= 0.0) {
    r.error = "the pilot has one value of " + name + " per cell, so no within-cell variance; fly more campaigns";
  }
  if (r.error.empty() && !(r.sigma2 > 0.0)) {
    r.error = "the pilot's values of " + name + " do not vary within any cell, so the noncentrality is undefined";
  }
  if (r.truth_known) r.true_values = truth;
  return r;
}

// The Monte Carlo ANOVAs of one response at one replicate count, as AnalyzeCampaigns computes
// them (the same model, transform, missing-value and constant-response rules; complete campaigns
// only), kept as p-values only, with the F tests on the cell-centred campaigns.
struct McAnova {
  // terms × campaigns: p < alpha (all the study reads of a p-value: one byte, not eight, a test)
  Eigen::Matrix<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic> rejected;
  std::vector<bool> ok;                 // per campaign: analysed
  std::string first_error;              // why the first campaign not analysed was not
  std::vector<RejectionCount> centred;  // per term (doe/null_source_checks.h)
};

McAnova MonteCarloAnova(const Scenario& scenario, const Design& design, const ModelAt& m, const StudyFlights& store,
                        int campaigns, std::size_t s, std::size_t index, const std::string& name, bool noise_term,
                        double alpha) {
  McAnova out;
  if (!m.model) {
    out.first_error = m.error;
    return out;
  }
  const CampaignTest test(scenario.analysis.anova, *m.model, StrataOf(design), scenario.seed);
  const std::int64_t stride = CampaignReplicateStride(design);
  const Eigen::Index runs = static_cast<Eigen::Index>(design.runs.size());
  // The complete campaigns' raw values (NaN where missing) and the reason of the first missing one.
  std::vector<int> complete;
  std::vector<std::string> error;
  const bool weighted = scenario.analysis.anova.weights == AnovaWeights::kFitSe;
  Eigen::MatrixXd y(runs, campaigns), se;
  if (weighted) se.resize(runs, campaigns);
  for (int c = 0; c < campaigns; ++c) {
    bool all = true;
    std::string why;
    for (Eigen::Index i = 0; i < runs && all; ++i) {
      const DesignRun& run = design.runs[static_cast<std::size_t>(i)];
      const std::uint32_t f = FindFlight(store, stride, c, run);
      if (f == StudyFlights::kNone) {
        all = false;
        break;
      }
      y(i, static_cast<Eigen::Index>(complete.size())) = store.Value(f, s);
      if (weighted) se(i, static_cast<Eigen::Index>(complete.size())) = store.Se(f, s);
      if (!std::isfinite(store.Value(f, s)) && why.empty()) {
        const auto [status, ident_error] = store.WhyMissing(f);
        why = "the response " + name + " is missing for run " + std::to_string(run.run) + " of campaign " +
              std::to_string(c) + (noise_term ? " (" + status + ")" : " (the identification failed: " + ident_error + ")");
      }
    }
    if (!all) continue;  // incomplete: AnalyzeCampaigns skips it
    complete.push_back(c);
    error.push_back(why);
  }
  y.conservativeResize(runs, static_cast<Eigen::Index>(complete.size()));
  if (weighted) se.conservativeResize(runs, static_cast<Eigen::Index>(complete.size()));
  const estimation::ResponseTransform transform = scenario.analysis.anova.transform;
  double lambda = kNaN;
  std::string lambda_error;
  if (transform == estimation::ResponseTransform::kBoxCox) {
    std::vector<Eigen::VectorXd> values;
    for (Eigen::Index k = 0; k < y.cols(); ++k) values.push_back(y.col(k));
    std::vector<int> cells;
    for (const DesignRun& run : design.runs) cells.push_back(run.design_point);
    lambda = PooledBoxCoxLambda(values, cells, m.model->Design().matrix, &lambda_error);
  }
  for (Eigen::Index k = 0; k < y.cols(); ++k) {
    std::string& why = error[static_cast<std::size_t>(k)];
    const std::string campaign = std::to_string(complete[static_cast<std::size_t>(k)]);
    if (why.empty() && transform != estimation::ResponseTransform::kNone) {
      if (transform == estimation::ResponseTransform::kBoxCox && std::isnan(lambda)) {
        why = "no Box-Cox transform of " + name + ": " + lambda_error;
      } else {
        try {
          y.col(k) = estimation::ApplyTransform(transform, y.col(k), lambda);
        } catch (const std::invalid_argument& e) {
          why = "no " + estimation::ResponseTransformName(transform) + " transform of " + name + " in campaign " + campaign +
                ": " + e.what();
        }
      }
    }
    if (why.empty() && y.col(k).maxCoeff() == y.col(k).minCoeff()) {
      why = "the response " + name + " has the same value in every run of campaign " + campaign +
            "; there is no variation to analyse";
    }
    if (!why.empty()) y.col(k).setConstant(kNaN);
  }
  std::vector<Eigen::Index> usable;
  for (Eigen::Index k = 0; k < y.cols(); ++k) {
    if (error[static_cast<std::size_t>(k)].empty()) {
      usable.push_back(k);
    } else if (out.first_error.empty()) {
      out.first_error = error[static_cast<std::size_t>(k)];
    }
  }
  const std::size_t terms = m.model->TermNames().size();
  out.rejected.setZero(static_cast<Eigen::Index>(terms), y.cols());
  out.ok.assign(static_cast<std::size_t>(y.cols()), false);
  if (!usable.empty()) {
    if (test.Plain()) {
      Eigen::MatrixXd analysed(runs, static_cast<Eigen::Index>(usable.size()));
      for (std::size_t u = 0; u < usable.size(); ++u) analysed.col(static_cast<Eigen::Index>(u)) = y.col(usable[u]);
      estimation::AnovaBatch batch;
      m.model->AnalyzeMany(analysed, batch, /*p_values=*/true);
      for (std::size_t u = 0; u < usable.size(); ++u) {
        out.rejected.col(usable[u]) = (batch.p.col(static_cast<Eigen::Index>(u)).array() < alpha).cast<std::uint8_t>();
        out.ok[static_cast<std::size_t>(usable[u])] = true;
      }
    }
    for (std::size_t u = 0; u < usable.size() && !test.Plain(); ++u) {
      // Keyed as AnalyzeCampaigns keys campaign c of this design: the same p as `vodoe run`.
      const Eigen::Index k = usable[u];
      const CampaignTestResult r = test.Analyze(
          y.col(k), weighted ? Eigen::VectorXd(se.col(k)) : Eigen::VectorXd(), {},
          {.response = static_cast<std::uint32_t>(index), .campaign = static_cast<std::uint32_t>(complete[static_cast<std::size_t>(k)])});
      if (!r.ok) {
        if (out.first_error.empty()) {
          out.first_error = "no " + AnovaTestName(test.Spec().test) + " test of " + name + " in campaign " +
                            std::to_string(complete[static_cast<std::size_t>(k)]) + ": " + r.error;
        }
        y.col(k).setConstant(kNaN);  // not analysed: left out of the calibration as well
        continue;
      }
      for (std::size_t t = 0; t < terms; ++t) out.rejected(static_cast<Eigen::Index>(t), k) = r.table.sources[t].p < alpha ? 1 : 0;
      out.ok[static_cast<std::size_t>(k)] = true;
    }
  }
  out.centred = CellCentredRejections(*m.model, m.cell_of_run, y, alpha, &test, weighted ? &se : nullptr);
  return out;
}

// For every null source (TrueEffect::kNo) of response r at every replicate count: the F test's
// rejection rate on the cell-centred campaigns of that count and the pilot's fitted-mean contrast
// against the truth (doe/null_source_checks.h).
void CheckNullSources(const std::vector<ModelAt>& models, const std::vector<std::vector<McAnova>>& mc, std::size_t s,
                      ResponsePower& r, double alpha) {
  if (!r.error.empty()) return;
  CellSummary cells{.means = r.cell_means, .variances = r.cell_variances, .counts = r.cell_counts,
                    .true_values = r.true_values};
  for (std::size_t i = 0; i < models.size(); ++i) {
    const ModelAt& m = models[i];
    if (!m.model) continue;
    const auto& terms = m.model->TermNames();
    for (SourcePower& sp : r.sources) {
      PowerPoint& p = sp.points[i];
      if (sp.truth != TrueEffect::kNo || !p.in_model) continue;
      const auto t = static_cast<std::size_t>(std::find(terms.begin(), terms.end(), sp.source) - terms.begin());
      const FittedContrast artefact = FittedMeanContrast(*m.model, t, m.cell_of_run, cells);
      p.null_check = DiagnoseNullSource(r.response + ": " + sp.source, p.analysed, p.rejected, mc[i][s].centred[t],
                                        artefact, alpha);
    }
  }
}

// The campaigns of replicate count i in which a null source of some studied response is
// significant, among those in which every studied response was analysed.
RejectionCount AnyNullRejected(const PowerStudy& study, const ModelAt& m, const std::vector<McAnova>& mc,
                               std::size_t i) {
  RejectionCount count;
  if (!m.model) return count;
  const auto& terms = m.model->TermNames();
  std::vector<std::vector<Eigen::Index>> null_terms(study.responses.size());
  bool has_null = false;
  for (std::size_t s = 0; s < study.responses.size(); ++s) {
    for (const SourcePower& sp : study.responses[s].sources) {
      if (sp.truth != TrueEffect::kNo || !sp.points[i].in_model) continue;
      null_terms[s].push_back(static_cast<Eigen::Index>(std::find(terms.begin(), terms.end(), sp.source) - terms.begin()));
      has_null = true;
    }
  }
  if (!has_null || mc.empty()) return count;
  for (std::size_t c = 0; c < mc.front().ok.size(); ++c) {
    bool all = true, rejected = false;
    for (std::size_t s = 0; s < mc.size() && all; ++s) {
      if (c >= mc[s].ok.size() || !mc[s].ok[c]) {
        all = false;
        break;
      }
      for (Eigen::Index t : null_terms[s]) rejected = rejected || mc[s].rejected(t, static_cast<Eigen::Index>(c)) != 0;
    }
    if (!all) continue;
    ++count.analysed;
    count.rejected += rejected ? 1 : 0;
  }
  return count;
}

// analysis.anova.transform log or boxcox on a response that has values ≤ 0 (a noise term the fit
// holds at its bound 0) cannot be applied: every campaign with such a value would go unanalysed
// and its power read as 0. Refused with one line naming the key, the response and the share.
void RefuseInapplicableTransform(const Scenario& scenario, const std::vector<ResponsePower>& responses) {
  const estimation::ResponseTransform transform = scenario.analysis.anova.transform;
  if (transform == estimation::ResponseTransform::kNone) return;
  for (const ResponsePower& r : responses) {
    if (r.pilot_non_positive == 0) continue;
    std::string where = scenario.source;
    try {
      const YAML::Node node = ParseYaml(scenario.text, scenario.source)["analysis"]["anova"]["transform"];
      if (node.IsDefined()) {
        where += ":" + std::to_string(node.Mark().line + 1) + ":" + std::to_string(node.Mark().column + 1);
      }
    } catch (const std::exception&) {
    }
    char share[32];
    std::snprintf(share, sizeof share, "%.1f", 100.0 * r.pilot_non_positive / std::max(1, r.pilot_values));
    throw std::invalid_argument(
        where + ": analysis.anova.transform: " + estimation::ResponseTransformName(transform) + " cannot be applied to " +
        r.response + ": " + std::to_string(r.pilot_non_positive) + " of its " + std::to_string(r.pilot_values) +
        " simulated values (" + share + " %) are 0 or below (a fitted term at its bound 0), so every campaign holding one " +
        "would go unanalysed; use transform: none for this study, or leave " +
        r.response + " out of the responses.");
  }
}

// The indices (into ResponseNames) of the responses to study.
std::vector<std::size_t> SelectedResponses(const Scenario& scenario, const PowerStudyOptions& options) {
  const std::vector<std::string> names = ResponseNames(scenario.analysis.noise_model);
  std::vector<std::size_t> selected;
  if (options.responses.empty()) {
    for (std::size_t j = 0; j < names.size(); ++j) selected.push_back(j);
    return selected;
  }
  for (const std::string& want : options.responses) {
    const auto it = std::find(names.begin(), names.end(), want);
    if (it == names.end()) {
      std::string list;
      for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
      throw std::invalid_argument("The response '" + want + "' is not one of the campaign analysis' responses (" +
                                  list + ").");
    }
    selected.push_back(static_cast<std::size_t>(it - names.begin()));
  }
  return selected;
}

}  // namespace

const char* TrueEffectName(TrueEffect t) {
  switch (t) {
    case TrueEffect::kNo: return "no";
    case TrueEffect::kYes: return "yes";
    case TrueEffect::kUnknown: break;
  }
  return "unknown";
}

Interval WilsonInterval(int k, int n, double z) {
  if (n <= 0) return {kNaN, kNaN};
  // Wilson (1927): centre (p + z²/2n)/(1 + z²/n), half width z√(p(1−p)/n + z²/4n²)/(1 + z²/n).
  const double nn = static_cast<double>(n), p = static_cast<double>(k) / nn, z2 = z * z;
  const double denominator = 1.0 + z2 / nn;
  const double centre = (p + z2 / (2.0 * nn)) / denominator;
  const double half = z * std::sqrt(p * (1.0 - p) / nn + z2 / (4.0 * nn * nn)) / denominator;
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

double NoncentralFPower(double df1, double df2, double lambda, double alpha) {
  if (!(df1 > 0.0) || !(df2 > 0.0) || !std::isfinite(lambda)) return kNaN;
  const boost::math::fisher_f_distribution<double> central(df1, df2);
  const double critical = boost::math::quantile(boost::math::complement(central, alpha));
  // Boost 1.74's non_central_f complement is wrong at λ = 0 (it returns α − 1); the central F is exact.
  if (lambda <= 0.0) return alpha;
  const boost::math::non_central_f_distribution<double> shifted(df1, df2, lambda);
  return boost::math::cdf(boost::math::complement(shifted, critical));
}

int SmallestReplicates(const std::vector<int>& replicates, const std::vector<double>& power, double target) {
  int best = 0;
  for (std::size_t i = 0; i < replicates.size() && i < power.size(); ++i) {
    if (power[i] >= target && (best == 0 || replicates[i] < best)) best = replicates[i];
  }
  return best;
}

int LargestCellCount(const Scenario& scenario, const DesignSpec& spec) {
  if (spec.cell_replicates.empty()) return spec.replicates;
  DesignSpec unblocked = spec;
  unblocked.blocks = 1;
  unblocked.block_generators.clear();
  int most = 0;
  for (const DesignRun& run : BuildDesign(scenario.factors, unblocked, scenario.seed).runs) {
    most = std::max(most, run.replicate + 1);
  }
  return most;
}

bool BlocksByReplicate(const Scenario& scenario) {
  const int most = LargestCellCount(scenario, scenario.design);
  return most > 1 && scenario.design.blocks == most;
}

Design ReplicatedDesign(const Scenario& scenario, int replicates) {
  DesignSpec spec = scenario.design;
  try {
    // Blocks by replicate follow the count: with design.replicates.cells the rules' counts stay
    // and the default becomes r, so the largest count, and with it the blocks, may change with r.
    const bool by_replicate = BlocksByReplicate(scenario);
    spec.replicates = replicates;
    if (by_replicate) spec.blocks = LargestCellCount(scenario, spec);
    return BuildDesign(scenario.factors, spec, scenario.seed);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("The scenario's design cannot be built with " + Plural(replicates, "replicate") +
                                " per cell: " + e.what());
  }
}

std::vector<FlightResult> RegroupFlights(const Design& from, const std::vector<FlightResult>& flights, const Design& to,
                                         int campaigns) {
  const std::int64_t from_stride = CampaignReplicateStride(from), to_stride = CampaignReplicateStride(to);
  std::map<std::pair<int, std::int64_t>, const FlightResult*> by_key;
  for (const FlightResult& f : flights) {
    by_key[{f.design_point, static_cast<std::int64_t>(f.campaign) * from_stride + f.replicate}] = &f;
  }
  std::vector<FlightResult> out;
  for (int c = 0; c < campaigns; ++c) {
    for (const DesignRun& run : to.runs) {
      const auto it = by_key.find({run.design_point, static_cast<std::int64_t>(c) * to_stride + run.replicate});
      if (it == by_key.end()) continue;
      FlightResult f = *it->second;
      f.campaign = c;
      f.run = run.run;
      f.replicate = run.replicate;
      out.push_back(std::move(f));
    }
  }
  std::sort(out.begin(), out.end(), [](const FlightResult& a, const FlightResult& b) {
    return a.campaign != b.campaign ? a.campaign < b.campaign : a.run < b.run;
  });
  return out;
}

std::size_t PowerStudyFlightCount(const Scenario& scenario, const PowerStudyOptions& options) {
  options.Validate();
  std::set<std::pair<int, std::int64_t>> keys;
  for (int r : std::set<int>(options.replicates.begin(), options.replicates.end())) {
    const Design d = ReplicatedDesign(scenario, r);
    const std::int64_t stride = CampaignReplicateStride(d);
    for (int c = 0; c < options.campaigns; ++c) {
      for (const DesignRun& run : d.runs) keys.insert({run.design_point, c * stride + run.replicate});
    }
  }
  return keys.size();
}

namespace {

// The study from the flights of `store` (every flight of M campaigns of every design).
PowerStudy AnalyzeStore(const Scenario& scenario, const PowerStudyOptions& options, const std::vector<Design>& designs,
                        const StudyFlights& store, const std::vector<std::size_t>& selected) {
  const std::vector<int>& reps = options.replicates;
  const estimation::NoiseModelKind noise_model = scenario.analysis.noise_model;
  const std::vector<std::string> names = ResponseNames(noise_model);
  const std::size_t noise_responses = names.size() - 5;  // the last five are model characteristics

  PowerStudy study;
  study.scenario = scenario.name;
  study.alpha = scenario.analysis.anova.alpha;
  study.target = options.target;
  study.campaigns = options.campaigns;
  study.replicates = reps;
  study.pilot_replicates = reps.back();
  study.flights = store.Size();

  // The pilot: every flight of the largest design; cells in design-point order.
  std::map<int, std::size_t> cell_index;
  for (const DesignRun& run : designs.back().runs) cell_index.emplace(run.design_point, 0);
  std::size_t next = 0;
  for (auto& [point, index] : cell_index) index = next++;
  std::vector<std::pair<std::size_t, std::uint32_t>> pilot;
  {
    const std::int64_t stride = CampaignReplicateStride(designs.back());
    for (int c = 0; c < options.campaigns; ++c) {
      for (const DesignRun& run : designs.back().runs) {
        const std::uint32_t f = FindFlight(store, stride, c, run);
        if (f != StudyFlights::kNone) pilot.emplace_back(cell_index.at(run.design_point), f);
      }
    }
  }
  std::vector<std::vector<double>> inverse_n(selected.size());
  for (std::size_t s = 0; s < selected.size(); ++s) {
    study.responses.push_back(EstimatePilot(store, pilot, cell_index.size(), s, selected[s], names[selected[s]], noise_responses,
                                            inverse_n[s]));
  }
  RefuseInapplicableTransform(scenario, study.responses);

  // The fitted terms against the truth over every flight, and each design point's mean duration.
  std::map<int, std::pair<double, int>> duration;
  for (const std::uint32_t f : store.Slots()) {
    auto& d = duration[store.Key(f).first];
    d.first += store.Duration(f);
    ++d.second;
  }
  for (const auto& [point, d] : duration) study.mean_duration[point] = d.first / d.second;
  for (std::size_t s = 0; s < selected.size(); ++s) {
    FitError& e = study.responses[s].fit_error;
    double sum = 0.0, sum2 = 0.0, rsum = 0.0, rsum2 = 0.0;
    int relative = 0;
    for (const std::uint32_t f : store.Slots()) {
      const double fit = store.Value(f, s), truth = store.Truth(f, s);
      if (!store.Completed(f) || !std::isfinite(fit) || !std::isfinite(truth)) continue;
      ++e.flights;
      sum += fit - truth;
      sum2 += (fit - truth) * (fit - truth);
      if (truth > 0.0) {
        ++relative;
        rsum += fit / truth - 1.0;
        rsum2 += (fit / truth - 1.0) * (fit / truth - 1.0);
      }
    }
    e.bias = e.flights ? sum / e.flights : kNaN;
    e.rmse = e.flights ? std::sqrt(sum2 / e.flights) : kNaN;
    e.rel_bias = relative ? rsum / relative : kNaN;
    e.rel_rmse = relative ? std::sqrt(rsum2 / relative) : kNaN;
  }

  // The models of the listed replicate counts, and the Monte Carlo ANOVAs (p-values only).
  std::vector<ModelAt> models;
  std::vector<std::vector<McAnova>> mc(reps.size());
  for (std::size_t i = 0; i < reps.size(); ++i) {
    models.push_back(BuildModelAt(scenario, designs[i], reps[i], cell_index));
    study.models.push_back(models.back().terms);
    study.error_df.push_back(models.back().model ? models.back().model->ErrorDf() : 0.0);
    for (std::size_t s = 0; s < selected.size(); ++s) {
      mc[i].push_back(MonteCarloAnova(scenario, designs[i], models[i], store, options.campaigns, s, selected[s],
                                      names[selected[s]], selected[s] < noise_responses, study.alpha));
    }
  }

  for (std::size_t s = 0; s < selected.size(); ++s) {
    ResponsePower& r = study.responses[s];
    // The sources: every term of every r's model, in order of first appearance.
    std::vector<std::string> sources;
    for (const ModelAt& m : models) {
      if (!m.model) continue;
      for (const std::string& t : m.model->TermNames()) {
        if (std::find(sources.begin(), sources.end(), t) == sources.end()) sources.push_back(t);
      }
    }
    for (const std::string& name : sources) {
      SourcePower sp;
      sp.source = name;
      sp.true_ss_share = kNaN;
      r.sources.push_back(std::move(sp));
    }
    for (std::size_t i = 0; i < reps.size(); ++i) {
      const ModelAt& m = models[i];
      const AnalyticTerms a = m.model ? AnalyticAt(m, r, inverse_n[s], study.alpha) : AnalyticTerms{};
      if (m.model && i + 1 == reps.size()) r.lambda_error = a.lambda_error;
      for (SourcePower& sp : r.sources) {
        PowerPoint p;
        p.replicates = reps[i];
        p.mc_power = p.mc_low = p.mc_high = kNaN;
        p.lambda = p.power = p.lambda_true = p.power_true = kNaN;
        std::size_t term = 0;
        if (!m.model) {
          p.note = m.error;
        } else {
          const auto& terms = m.model->TermNames();
          term = static_cast<std::size_t>(std::find(terms.begin(), terms.end(), sp.source) - terms.begin());
          p.in_model = term < terms.size();
          if (!p.in_model) p.note = "not a term of the " + m.terms + " model at r = " + std::to_string(reps[i]);
        }
        if (p.in_model) {
          p.df1 = m.model->TermDf()[static_cast<Eigen::Index>(term)];
          p.df2 = m.model->ErrorDf();
          p.lambda = a.lambda[term];
          p.power = a.power[term];
          p.lambda_true = a.lambda_true[term];
          p.power_true = a.power_true[term];
          if (!r.true_values.empty()) {
            // The largest model that has the source decides (the models only grow with r).
            sp.true_ss_share = a.true_total_ss > 0.0 ? a.true_ss[term] / a.true_total_ss : 0.0;
            sp.truth = sp.true_ss_share > kTrueEffectShare ? TrueEffect::kYes : TrueEffect::kNo;
          }
          // Monte Carlo: the analysed campaigns whose p < alpha.
          const McAnova& anova = mc[i][s];
          for (std::size_t c = 0; c < anova.ok.size(); ++c) {
            if (!anova.ok[c]) continue;
            ++p.analysed;
            p.rejected += anova.rejected(static_cast<Eigen::Index>(term), static_cast<Eigen::Index>(c));
          }
          if (p.analysed > 0) {
            p.mc_power = static_cast<double>(p.rejected) / p.analysed;
            const Interval w = WilsonInterval(p.rejected, p.analysed);
            p.mc_low = w.low;
            p.mc_high = w.high;
          } else {
            p.note = anova.first_error.empty() ? "no campaign was analysed" : anova.first_error;
          }
        }
        sp.points.push_back(std::move(p));
      }
    }
    for (SourcePower& sp : r.sources) {
      std::vector<double> power;
      for (const PowerPoint& p : sp.points) power.push_back(p.mc_power);
      sp.mc_needed = SmallestReplicates(reps, power, options.target);
    }
    CheckNullSources(models, mc, s, r, study.alpha);
  }
  for (std::size_t i = 0; i < reps.size(); ++i) study.any_null.push_back(AnyNullRejected(study, models[i], mc[i], i));
  mc.clear();

  // The analytic needed replicates: r = 1, 2, … up to the search limit, stopping once every
  // source of every response has reached the target (both variants) or the limit is reached.
  std::map<int, std::size_t> listed;
  for (std::size_t i = 0; i < reps.size(); ++i) listed[reps[i]] = i;
  const auto all_found = [&study]() {
    for (const ResponsePower& r : study.responses) {
      for (const SourcePower& sp : r.sources) {
        if (sp.analytic_needed == 0 || (!r.true_values.empty() && sp.analytic_true_needed == 0)) return false;
      }
    }
    return true;
  };
  for (int rr = 1; rr <= options.analytic_max_replicates && !all_found(); ++rr) {
    const auto it = listed.find(rr);
    std::optional<ModelAt> built;
    if (it == listed.end()) built = BuildModelAt(scenario, ReplicatedDesign(scenario, rr), rr, cell_index);
    const ModelAt& m = it != listed.end() ? models[it->second] : *built;
    if (!m.model) continue;
    const auto& terms = m.model->TermNames();
    for (std::size_t s = 0; s < study.responses.size(); ++s) {
      ResponsePower& r = study.responses[s];
      if (!r.error.empty()) continue;
      const AnalyticTerms a = AnalyticAt(m, r, inverse_n[s], study.alpha);
      for (SourcePower& sp : r.sources) {
        const auto t = static_cast<std::size_t>(std::find(terms.begin(), terms.end(), sp.source) - terms.begin());
        if (t >= terms.size()) continue;
        if (sp.analytic_needed == 0 && a.power[t] >= options.target) sp.analytic_needed = rr;
        if (sp.analytic_true_needed == 0 && a.power_true[t] >= options.target) sp.analytic_true_needed = rr;
      }
    }
  }
  return study;
}

}  // namespace

PowerStudy RunPowerStudy(const Scenario& scenario, const PowerStudyOptions& options,
                         const std::function<void(const FlightResult&)>& on_flight_done) {
  options.Validate();
  const std::vector<std::size_t> selected = SelectedResponses(scenario, options);  // an unknown name fails now
  PowerStudyOptions sorted = options;
  const std::set<int> unique(options.replicates.begin(), options.replicates.end());
  sorted.replicates.assign(unique.begin(), unique.end());
  std::vector<Design> designs;
  for (int r : sorted.replicates) designs.push_back(ReplicatedDesign(scenario, r));

  CampaignRunOptions run;
  run.campaigns = sorted.campaigns;
  run.threads = sorted.threads;
  // Every flight is kept in the StudyFlights arrays as it finishes (the callbacks are
  // serialised), so the memory is the study's numbers, not the flights.
  const std::size_t noise_responses = ResponseNames(scenario.analysis.noise_model).size() - 5;
  StudyFlights store(selected.size(), scenario.analysis.anova.weights == AnovaWeights::kFitSe);
  const auto keep = [&](std::int64_t stride) {
    return [&, stride](const FlightResult& f) {
      store.Add(FlightKey{f.design_point, static_cast<std::int64_t>(f.campaign) * stride + f.replicate}, f,
                scenario.analysis.noise_model, selected, noise_responses);
      if (on_flight_done) on_flight_done(f);
    };
  };
  // The largest design holds (without centre points) every flight of the smaller ones; what a
  // smaller one lacks (centre points change the strides) is flown for it.
  FlyFlights(scenario, designs.back(), run, {}, keep(CampaignReplicateStride(designs.back())));
  store.Seal();
  for (std::size_t i = 0; i + 1 < designs.size(); ++i) {
    const std::int64_t stride = CampaignReplicateStride(designs[i]);
    std::set<std::pair<int, int>> done;
    for (int c = 0; c < run.campaigns; ++c) {
      for (const DesignRun& r : designs[i].runs) {
        if (FindFlight(store, stride, c, r) != StudyFlights::kNone) done.insert({c, r.run});
      }
    }
    if (done.size() < static_cast<std::size_t>(run.campaigns) * designs[i].runs.size()) {
      FlyFlights(scenario, designs[i], run, done, keep(stride));
      store.Seal();
    }
  }
  return AnalyzeStore(scenario, sorted, designs, store, selected);
}

PowerStudy AnalyzePowerStudy(const Scenario& scenario, const PowerStudyOptions& options,
                             const std::vector<Design>& designs, const std::vector<std::vector<FlightResult>>& flights) {
  options.Validate();
  std::vector<int> reps = options.replicates;
  std::sort(reps.begin(), reps.end());
  if (std::adjacent_find(reps.begin(), reps.end()) != reps.end() || reps != options.replicates) {
    throw std::invalid_argument("AnalyzePowerStudy needs the replicate counts ascending and distinct, as the designs.");
  }
  if (designs.size() != reps.size() || flights.size() != reps.size()) {
    throw std::invalid_argument("AnalyzePowerStudy was given " + std::to_string(designs.size()) + " designs and " +
                                std::to_string(flights.size()) + " flight sets for " + std::to_string(reps.size()) +
                                " replicate counts; it needs one of each per count.");
  }
  const std::vector<std::size_t> selected = SelectedResponses(scenario, options);
  const std::size_t noise_responses = ResponseNames(scenario.analysis.noise_model).size() - 5;
  StudyFlights store(selected.size(), scenario.analysis.anova.weights == AnovaWeights::kFitSe);
  std::size_t given = 0;
  for (std::size_t i = 0; i < designs.size(); ++i) {
    const std::int64_t stride = CampaignReplicateStride(designs[i]);
    for (const FlightResult& f : flights[i]) {
      store.Add(FlightKey{f.design_point, static_cast<std::int64_t>(f.campaign) * stride + f.replicate}, f,
                scenario.analysis.noise_model, selected, noise_responses);
    }
    given += flights[i].size();
  }
  store.Seal();
  PowerStudy study = AnalyzeStore(scenario, options, designs, store, selected);
  study.flights = given;  // as given: a flight shared by several designs counts once per design
  return study;
}

}  // namespace vodoe::doe
