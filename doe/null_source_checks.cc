#include "doe/noise_term_models.h"
#include "doe/null_source_checks.h"

#include <cmath>
#include <cstdio>
#include <algorithm>
#include <map>
#include <optional>
#include <limits>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/normal.hpp>

#include "doe/campaign_test.h"
#include "doe/power_study.h"
#include "estimation/linear_model/censored_regression.h"
#include "estimation/linear_model/response_transform.h"

namespace vodoe::doe {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Number(const char* format, double x) {
  char b[64];
  std::snprintf(b, sizeof b, format, x);
  return b;
}

// The two-sided normal quantile z_{1−α/2}.
double TwoSidedQuantile(double alpha) {
  return boost::math::quantile(boost::math::complement(boost::math::normal_distribution<double>(), alpha / 2.0));
}

// Per cell, the term's coded columns (cells × df): the model matrix row of a run of the cell.
Eigen::MatrixXd CellColumns(const estimation::AnovaModel& model, std::size_t term,
                            const std::vector<std::size_t>& cell_of_run, std::size_t cells) {
  const estimation::DesignMatrix& dm = model.Design();
  const Eigen::Index start = dm.term_start[term], df = dm.term_columns[term];
  Eigen::MatrixXd l = Eigen::MatrixXd::Constant(static_cast<Eigen::Index>(cells), df, kNaN);
  for (std::size_t i = 0; i < cell_of_run.size(); ++i) {
    l.row(static_cast<Eigen::Index>(cell_of_run[i])) = dm.matrix.block(static_cast<Eigen::Index>(i), start, 1, df);
  }
  return l;
}

}  // namespace

// The generator's value of noise-term response `index` (ResponseNames order: terms outer, axes inner).
double TrueResponseValue(const FlightResult& f, std::size_t index) {
  return NoiseCoefficient(f.noise[index % kAxes].truth, static_cast<int>(index / kAxes));
}


Eigen::MatrixXd AnalysedResponseMatrix(const Scenario& scenario, const Design& design,
                                       const std::vector<FlightResult>& flights, std::size_t response,
                                       const BoxCoxLambdas* lambdas, Eigen::MatrixXd* standard_errors) {
  const estimation::NoiseModelKind noise_model = scenario.analysis.noise_model;
  std::map<int, Eigen::Index> row_of_run;
  for (std::size_t i = 0; i < design.runs.size(); ++i) row_of_run[design.runs[i].run] = static_cast<Eigen::Index>(i);
  const Eigen::Index runs = static_cast<Eigen::Index>(design.runs.size());
  std::map<int, std::pair<Eigen::VectorXd, Eigen::Index>> campaigns;  // values, runs present
  std::map<int, Eigen::VectorXd> errors;
  for (const FlightResult& f : flights) {
    const auto it = row_of_run.find(f.run);
    if (it == row_of_run.end()) continue;
    auto [c, fresh] = campaigns.try_emplace(f.campaign, Eigen::VectorXd::Constant(runs, kNaN), 0);
    c->second.first[it->second] = ResponseValue(f, noise_model, response);
    ++c->second.second;
    if (standard_errors) {
      auto [e, new_e] = errors.try_emplace(f.campaign, Eigen::VectorXd::Constant(runs, kNaN));
      e->second[it->second] = ResponseStandardError(f, noise_model, response);
    }
  }
  const estimation::ResponseTransform transform = scenario.analysis.anova.transform;
  BoxCoxLambdas own;
  if (transform == estimation::ResponseTransform::kBoxCox && lambdas == nullptr) {
    PooledBoxCox pooled(scenario, design);
    for (const FlightResult& f : flights) pooled.Add(f);
    own = pooled.Lambdas();
    lambdas = &own;
  }
  const double lambda = transform == estimation::ResponseTransform::kBoxCox ? lambdas->lambda.at(response) : kNaN;
  std::vector<Eigen::VectorXd> columns, error_columns;
  for (auto& [campaign, entry] : campaigns) {
    if (entry.second < runs) continue;  // incomplete: not a campaign the ANOVA analyses
    if (standard_errors) error_columns.push_back(errors.at(campaign));
    Eigen::VectorXd y = entry.first;
    if (y.allFinite() && transform != estimation::ResponseTransform::kNone) {
      if (estimation::FirstNonPositive(y) >= 0 ||
          (transform == estimation::ResponseTransform::kBoxCox && std::isnan(lambda))) {
        y.setConstant(kNaN);
      } else {
        y = estimation::ApplyTransform(transform, y, lambda);
      }
    }
    columns.push_back(std::move(y));
  }
  Eigen::MatrixXd out(runs, static_cast<Eigen::Index>(columns.size()));
  for (std::size_t k = 0; k < columns.size(); ++k) out.col(static_cast<Eigen::Index>(k)) = columns[k];
  if (standard_errors) {
    standard_errors->resize(runs, static_cast<Eigen::Index>(error_columns.size()));
    for (std::size_t k = 0; k < error_columns.size(); ++k) standard_errors->col(static_cast<Eigen::Index>(k)) = error_columns[k];
  }
  return out;
}

std::vector<RejectionCount> CellCentredRejections(const estimation::AnovaModel& model,
                                                  const std::vector<std::size_t>& cell_of_run,
                                                  const Eigen::MatrixXd& responses, double alpha,
                                                  const CampaignTest* test, const Eigen::MatrixXd* standard_errors) {
  const Eigen::Index runs = model.Runs();
  if (responses.rows() != runs || static_cast<Eigen::Index>(cell_of_run.size()) != runs) {
    throw std::invalid_argument("CellCentredRejections was given " + std::to_string(responses.rows()) + " responses and " +
                                std::to_string(cell_of_run.size()) + " cells for a design of " + std::to_string(runs) +
                                " runs.");
  }
  std::size_t cells = 0;
  for (std::size_t c : cell_of_run) cells = std::max(cells, c + 1);
  // The campaigns that can be analysed: every value finite and not all equal (as AnalyzeCampaigns).
  std::vector<Eigen::Index> usable;
  for (Eigen::Index k = 0; k < responses.cols(); ++k) {
    const auto col = responses.col(k);
    if (col.allFinite() && col.maxCoeff() > col.minCoeff()) usable.push_back(k);
  }
  std::vector<RejectionCount> counts(model.TermNames().size());
  if (usable.empty()) return counts;
  const bool tobit = test != nullptr && test->Spec().test == AnovaTest::kTobit;
  const bool weighted = test != nullptr && test->Spec().weights == AnovaWeights::kFitSe && standard_errors != nullptr;
  if (weighted && (standard_errors->rows() != runs || standard_errors->cols() != responses.cols())) {
    throw std::invalid_argument("CellCentredRejections was given standard errors of " + std::to_string(standard_errors->rows()) +
                                " × " + std::to_string(standard_errors->cols()) + " for responses of " +
                                std::to_string(runs) + " × " + std::to_string(responses.cols()) + ".");
  }
  // Each cell's mean pooled over the usable campaigns: the plain mean; for tobit the latent one;
  // with fit_se weights the weighted one (Σ w y / Σ w, the campaign's own weights), which is what
  // the weighted fit estimates — its weights depend on the values, so its null is that of these.
  std::vector<double> mean(cells, 0.0);
  {
    std::vector<std::vector<double>> values(cells), weights(cells);
    for (Eigen::Index k : usable) {
      const Eigen::VectorXd w = weighted ? FitSeWeights(standard_errors->col(k)) : Eigen::VectorXd::Ones(runs);
      for (Eigen::Index i = 0; i < runs; ++i) {
        values[cell_of_run[static_cast<std::size_t>(i)]].push_back(responses(i, k));
        weights[cell_of_run[static_cast<std::size_t>(i)]].push_back(w[i]);
      }
    }
    for (std::size_t c = 0; c < cells; ++c) {
      const Eigen::Map<const Eigen::VectorXd> v(values[c].data(), static_cast<Eigen::Index>(values[c].size()));
      const Eigen::Map<const Eigen::VectorXd> w(weights[c].data(), static_cast<Eigen::Index>(weights[c].size()));
      if (!tobit) {
        mean[c] = weighted ? w.dot(v) / w.sum() : v.mean();
        continue;
      }
      const estimation::CensoredFit fit = estimation::FitLeftCensored(Eigen::MatrixXd::Ones(v.size(), 1), v,
                                                                      Eigen::VectorXd::Zero(v.size()));
      if (!fit.converged) return counts;
      mean[c] = fit.beta[0];
    }
  }
  Eigen::MatrixXd centred(runs, static_cast<Eigen::Index>(usable.size()));
  Eigen::VectorXd limits(runs);
  for (Eigen::Index i = 0; i < runs; ++i) limits[i] = -mean[cell_of_run[static_cast<std::size_t>(i)]];
  for (std::size_t u = 0; u < usable.size(); ++u) {
    for (Eigen::Index i = 0; i < runs; ++i) {
      centred(i, static_cast<Eigen::Index>(u)) = responses(i, usable[u]) + limits[i];
    }
  }
  Eigen::MatrixXd p(static_cast<Eigen::Index>(counts.size()), centred.cols());
  if (test == nullptr || test->Plain()) {
    estimation::AnovaBatch batch;
    model.AnalyzeMany(centred, batch, /*p_values=*/true);
    p = batch.p;
  } else {
    for (std::size_t u = 0; u < usable.size(); ++u) {
      const auto col = static_cast<Eigen::Index>(u);
      const Eigen::VectorXd se = standard_errors ? Eigen::VectorXd(standard_errors->col(usable[u])) : Eigen::VectorXd();
      const CampaignTestResult r = test->Analyze(centred.col(col), se, tobit ? limits : Eigen::VectorXd(),
                                                 {.campaign = static_cast<std::uint32_t>(usable[u]), .variant = 1});
      for (std::size_t t = 0; t < counts.size(); ++t) p(static_cast<Eigen::Index>(t), col) = r.ok ? r.table.sources[t].p : kNaN;
    }
  }
  for (std::size_t t = 0; t < counts.size(); ++t) {
    for (Eigen::Index u = 0; u < centred.cols(); ++u) {
      const double pv = p(static_cast<Eigen::Index>(t), u);
      if (!std::isfinite(pv)) continue;
      ++counts[t].analysed;
      counts[t].rejected += pv < alpha ? 1 : 0;
    }
  }
  return counts;
}

FittedContrast FittedMeanContrast(const estimation::AnovaModel& model, std::size_t term,
                                  const std::vector<std::size_t>& cell_of_run, const CellSummary& cells) {
  FittedContrast out;
  const std::size_t count = cells.means.size();
  const Eigen::MatrixXd l = CellColumns(model, term, cell_of_run, count);
  out.df = static_cast<int>(l.cols());
  out.contrast = out.true_contrast = out.se = out.z = out.wald_p = kNaN;
  if (cells.true_values.size() != count || cells.variances.size() != count || cells.counts.size() != count) return out;
  Eigen::VectorXd d(static_cast<Eigen::Index>(count)), v(static_cast<Eigen::Index>(count));
  for (std::size_t c = 0; c < count; ++c) {
    if (!l.row(static_cast<Eigen::Index>(c)).allFinite() || !(cells.variances[c] >= 0.0) || cells.counts[c] < 2) return out;
    d[static_cast<Eigen::Index>(c)] = cells.means[c] - cells.true_values[c];
    v[static_cast<Eigen::Index>(c)] = cells.variances[c] / cells.counts[c];
  }
  if (out.df == 1) {
    // Yates' signs: effect coding is +1 at a factor's first level, so the sign of a term of
    // `order` factors is (−1)^order times its column; weights ±1/(half the cells).
    const double order_sign = model.Terms()[term].size() % 2 == 0 ? 1.0 : -1.0;
    const Eigen::VectorXd sign = order_sign * l.col(0);
    const double half = sign.cwiseAbs().sum() / 2.0;
    if (!(half > 0.0)) return out;
    const Eigen::VectorXd w = sign / half;
    Eigen::VectorXd m(static_cast<Eigen::Index>(count)), t(static_cast<Eigen::Index>(count));
    for (std::size_t c = 0; c < count; ++c) {
      m[static_cast<Eigen::Index>(c)] = cells.means[c];
      t[static_cast<Eigen::Index>(c)] = cells.true_values[c];
    }
    out.contrast = w.dot(m);
    out.true_contrast = w.dot(t);
    out.se = std::sqrt(w.cwiseAbs2().dot(v));
    if (!(out.se > 0.0)) return out;
    out.z = (out.contrast - out.true_contrast) / out.se;
    out.wald_p = 2.0 * boost::math::cdf(boost::math::complement(boost::math::normal_distribution<double>(), std::abs(out.z)));
    return out;
  }
  // Wald: d_L = L'd, Var = L' D L.
  const Eigen::VectorXd dl = l.transpose() * d;
  const Eigen::MatrixXd var = l.transpose() * v.asDiagonal() * l;
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(var);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0.0)) return out;
  const double wald = dl.dot(ldlt.solve(dl));
  out.wald_p = boost::math::cdf(boost::math::complement(boost::math::chi_squared_distribution<double>(out.df), wald));
  out.z = out.wald_p > 0.0
              ? boost::math::quantile(boost::math::complement(boost::math::normal_distribution<double>(), out.wald_p / 2.0))
              : std::numeric_limits<double>::infinity();
  return out;
}

const char* NullSourceCauseName(NullSourceCause cause) {
  switch (cause) {
    case NullSourceCause::kMiscalibrated: return "test miscalibrated";
    case NullSourceCause::kArtefact: return "estimator artefact";
    case NullSourceCause::kBoth: return "test miscalibrated and estimator artefact";
    case NullSourceCause::kUnexplained: return "unexplained";
    case NullSourceCause::kNone: break;
  }
  return "none";
}

std::string ArtefactCause() {
  // Measured on the thesis (bench/RESULTS.md, Session 10, bench/tav_artefact_scenarios.py).
  return "Its usual cause is another term of the same Allan fit whose truth changes along the source, which the fit "
         "trades against this one near its bound 0 (on the thesis: K along TAV — with K held at its TAV mean the fitted "
         "TAV contrast of N is 0 within Monte Carlo error, z 0.2 and -0.4 for N_x and N_y, while equal flight durations "
         "remove only 13-15 % of it).";
}

NullSourceCheck DiagnoseNullSource(const std::string& source, int analysed, int rejected, const RejectionCount& centred,
                                   const FittedContrast& artefact, double alpha) {
  NullSourceCheck c;
  c.computed = true;
  c.centred = centred;
  c.artefact = artefact;
  c.rate = c.rate_low = c.rate_high = c.calibration = c.calibration_low = c.calibration_high = kNaN;
  if (analysed > 0) {
    c.rate = static_cast<double>(rejected) / analysed;
    const Interval w = WilsonInterval(rejected, analysed);
    c.rate_low = w.low;
    c.rate_high = w.high;
  }
  if (centred.analysed > 0) {
    c.calibration = static_cast<double>(centred.rejected) / centred.analysed;
    const Interval w = WilsonInterval(centred.rejected, centred.analysed);
    c.calibration_low = w.low;
    c.calibration_high = w.high;
  }
  if (analysed == 0) {
    c.explanation = "no campaign was analysed";
    return c;
  }
  c.flagged = c.rate_low > alpha || c.rate_high < alpha;
  const std::string rate = Number("%.3f", c.rate);
  if (!c.flagged) {
    c.explanation = source + " is rejected in " + rate + " of the campaigns, within Monte Carlo error of alpha " +
                    Number("%g", alpha) + ": its rejections are the test's nominal false alarms.";
    return c;
  }
  const bool miscalibrated = centred.analysed > 0 && (c.calibration_low > alpha || c.calibration_high < alpha);
  const bool artefact_found = std::isfinite(artefact.z) && std::abs(artefact.z) > TwoSidedQuantile(alpha) &&
                              c.rate_low > alpha;  // a mean difference can only raise the rate
  c.cause = miscalibrated && artefact_found ? NullSourceCause::kBoth
            : miscalibrated                 ? NullSourceCause::kMiscalibrated
            : artefact_found                ? NullSourceCause::kArtefact
                                            : NullSourceCause::kUnexplained;
  // The count says how many cell-centred campaigns the test could analyse (a Tobit fit may have no
  // maximum in some), so a rate over few campaigns is read as such.
  const std::string calibration = "on cell-centred data (every cell keeps its spread, loses its mean) the test rejects in " +
                                  Number("%.3f", c.calibration) + " [" + Number("%.3f", c.calibration_low) + ", " +
                                  Number("%.3f", c.calibration_high) + "] of the " + std::to_string(centred.analysed) +
                                  " campaigns it could analyse";
  std::string contrast;
  if (std::isfinite(artefact.contrast)) {
    contrast = "the fitted cell means differ along " + source + " by " + Number("%.4g", artefact.contrast) +
               " where the truth differs by " + Number("%.4g", artefact.true_contrast) + " (z = " +
               Number("%.1f", artefact.z) + ")";
  } else {
    contrast = "the fitted cell means differ along " + source + " where the truth does not (Wald p = " +
               Number("%.2g", artefact.wald_p) + ")";
  }
  const std::string head = source + " is rejected in " + rate + " [" + Number("%.3f", c.rate_low) + ", " +
                           Number("%.3f", c.rate_high) + "] of the campaigns for a nominal " + Number("%g", alpha) + ": ";
  switch (c.cause) {
    case NullSourceCause::kMiscalibrated:
      c.explanation = head + "test miscalibrated — " + calibration + ", so the F test itself does not hold its level on these "
                      "responses (unequal cell variances, non-normal errors); the fitted means show no artefact.";
      break;
    case NullSourceCause::kArtefact:
      c.explanation = head + "estimator artefact — " + contrast + ", while " + calibration +
                      ": the test is valid, a significant " + source + " reflects the estimator, not the VO noise. " +
                      ArtefactCause();
      break;
    case NullSourceCause::kBoth:
      c.explanation = head + "both — " + calibration + ", and " + contrast + ".";
      break;
    default:
      c.explanation = head + "unexplained — " + calibration + " and the fitted means show no artefact (|z| " +
                      Number("%.1f", std::abs(artefact.z)) + "); with many null sources one interval in twenty "
                      "excludes alpha by chance" +
                      (c.rate_high < alpha ? ", and a rate below alpha costs power but invents no effect." : ".");
      break;
  }
  return c;
}

std::vector<NullSourceCheck> CheckNullSourcesOfRun(const Scenario& scenario, const Design& design,
                                                   const std::vector<FlightResult>& flights, std::size_t response,
                                                   const std::vector<std::string>& sources,
                                                   const std::vector<RejectionCount>& observed, double alpha) {
  std::vector<NullSourceCheck> checks(sources.size());
  const estimation::NoiseModelKind noise_model = scenario.analysis.noise_model;
  const std::size_t noise_responses = ResponseNames(noise_model).size() - 5;
  if (sources.empty() || response >= noise_responses || flights.empty()) return checks;
  std::map<int, std::size_t> cell_index;
  for (const DesignRun& run : design.runs) cell_index.emplace(run.design_point, 0);
  std::size_t next = 0;
  for (auto& [point, index] : cell_index) index = next++;
  std::vector<std::size_t> cell_of_run;
  for (const DesignRun& run : design.runs) cell_of_run.push_back(cell_index.at(run.design_point));
  // The cells' fitted values and truth over every flight of the run.
  const std::size_t cells = cell_index.size();
  std::vector<double> sum(cells, 0.0), sum2(cells, 0.0);
  CellSummary summary;
  summary.counts.assign(cells, 0);
  summary.true_values.assign(cells, kNaN);
  for (const FlightResult& f : flights) {
    const auto it = cell_index.find(f.design_point);
    if (it == cell_index.end()) continue;
    const AxisNoiseResult& axis = f.noise[response % kAxes];
    if (!axis.truth_known) return checks;  // the truth is not the generator's coefficients alone
    const double v = ResponseValue(f, noise_model, response);
    if (!std::isfinite(v)) continue;
    const std::size_t c = it->second;
    sum[c] += v;
    sum2[c] += v * v;
    ++summary.counts[c];
    if (std::isnan(summary.true_values[c])) summary.true_values[c] = TrueResponseValue(f, response);
  }
  summary.means.assign(cells, kNaN);
  summary.variances.assign(cells, kNaN);
  for (std::size_t c = 0; c < cells; ++c) {
    const double n = summary.counts[c];
    if (n < 1) return checks;
    summary.means[c] = sum[c] / n;
    if (n >= 2) summary.variances[c] = std::max(0.0, (sum2[c] - sum[c] * sum[c] / n) / (n - 1.0));
  }
  std::optional<estimation::AnovaModel> model;
  try {
    model.emplace(CampaignAnovaModel(scenario, design, ResolveAnovaModel(scenario, design)));
  } catch (const std::invalid_argument&) {
    return checks;  // the run's own ANOVAs failed the same way; nothing to explain
  }
  Eigen::MatrixXd se;
  const Eigen::MatrixXd analysed = AnalysedResponseMatrix(scenario, design, flights, response, nullptr, &se);
  const CampaignTest test(scenario.analysis.anova, *model, StrataOf(design), scenario.seed);
  const std::vector<RejectionCount> centred = CellCentredRejections(*model, cell_of_run, analysed, alpha, &test, &se);
  const std::vector<std::string>& terms = model->TermNames();
  const std::string name = ResponseNames(noise_model)[response];
  for (std::size_t k = 0; k < sources.size(); ++k) {
    const auto t = static_cast<std::size_t>(std::find(terms.begin(), terms.end(), sources[k]) - terms.begin());
    if (t >= terms.size()) continue;
    const FittedContrast artefact = FittedMeanContrast(*model, t, cell_of_run, summary);
    const RejectionCount seen = k < observed.size() ? observed[k] : RejectionCount{};
    checks[k] = DiagnoseNullSource(name + ": " + sources[k], seen.analysed, seen.rejected, centred[t], artefact, alpha);
  }
  return checks;
}

}  // namespace vodoe::doe
