#include "results/report_studies.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "doe/identification_bias.h"
#include "doe/matrix_interpolation_study.h"
#include "doe/model_building_study.h"
#include "doe/noise_model_checks.h"
#include "doe/predictor_cross_validation.h"
#include "doe/scenario.h"
#include "results/html_text.h"
#include "results/report_statistics.h"

namespace vodoe::results {
namespace {

std::string Num(double v) {
  if (std::isnan(v)) return "–";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.4g", v);
  return buffer;
}

// A table cell; its text (names from the results file) is escaped.
std::string Td(const std::string& text, bool left = false) {
  return (left ? "<td class=\"text\">" : "<td>") + HtmlEscape(text) + "</td>";
}

}  // namespace

std::string IdentificationTruthSection(const doe::CampaignResults& results) {
  std::ostringstream h;
  h << "<section id=\"ident-truth\"><h2>Identified models against the true dynamics</h2>\n";
  const std::vector<doe::BiasRow> rows = doe::IdentificationBias(results);
  if (rows.empty()) {
    h << "<p>No flight has a known state-space truth: the identified models are compared with the generator's "
         "dynamics only when the scenario's VO error is the state-space component alone "
         "(<code>error_model.components: [state_space]</code>).</p></section>\n";
    return h.str();
  }
  h << "<p class=\"note\">Every identification (analysis.ident.methods × inputs) of the completed flights against "
       "the generator's (A, B, C, K, Σe) at the flight's TAV, seen from the identification's input, in "
       "state-basis-free terms: |eig A| sorted decreasing, the relative H2 error of the input channel G and of the "
       "noise channel H = (C(zI−A)⁻¹K + I)Σe^½, the largest relative error of G(e^{jω}) up to Nyquist, and the "
       "characteristics against those of the true matrices. Pooled over cells; the per-cell rows are in "
       "<code>vodoe export --table bias</code>. The relative errors have truth 0: their mean is the bias. The "
       "errors are heavy-tailed, so the quantiles of the error (estimate − truth; 5, 25, 50, 75, 95 %, "
       "Hyndman–Fan type 7 as numpy.percentile) stand beside mean, sd and RMSE. Models dropped: flights whose "
       "identified A or predictor A − KC is unstable (left out of every row of the method × input), and flights "
       "that give no value (the flight, its identification or the comparison failed).</p>\n"
    << "<table><tr><th class=\"text\">method</th><th class=\"text\">input</th><th class=\"text\">quantity</th>"
       "<th>flights</th><th>truth</th><th>mean</th><th>bias</th><th>sd</th><th>RMSE</th><th>error 5 %</th>"
       "<th>25 %</th><th>median</th><th>75 %</th><th>95 %</th><th>dropped: unstable</th><th>failed</th></tr>\n";
  std::map<std::pair<std::string, std::string>, double> h2;  // (method, input) -> mean rel_h2_error
  std::map<std::pair<std::string, std::string>, std::pair<int, int>> dropped;  // (method, input) -> (unstable, failed)
  for (const doe::BiasRow& r : rows) {
    if (r.cell >= 0) continue;
    const doe::SampleQuantiles& q = r.error_quantiles;
    h << "<tr>" << Td(r.method, true) << Td(r.input, true) << Td(r.quantity, true) << Td(std::to_string(r.n))
      << Td(Num(r.truth)) << Td(Num(r.mean)) << Td(Num(r.bias)) << Td(Num(r.sd)) << Td(Num(r.rmse)) << Td(Num(q.q05))
      << Td(Num(q.q25)) << Td(Num(q.median)) << Td(Num(q.q75)) << Td(Num(q.q95))
      << Td(std::to_string(r.dropped_unstable)) << Td(std::to_string(r.dropped_failed)) << "</tr>\n";
    if (r.quantity == "rel_h2_error") {
      h2[{r.method, r.input}] = r.mean;
      dropped[{r.method, r.input}] = {r.dropped_unstable, r.dropped_failed};
    }
  }
  h << "</table>\n";
  // Per cell, the models each method × input lost (from its rel_h2_error rows: every quantity of
  // a variant drops the same unstable models).
  bool any_dropped = false;
  for (const auto& [variant, d] : dropped) any_dropped = any_dropped || d.first > 0 || d.second > 0;
  if (any_dropped) {
    h << "<p class=\"note\">Models dropped per design cell (0-based), unstable / failed:</p>\n<table><tr>"
         "<th class=\"text\">method</th><th class=\"text\">input</th><th>cell</th><th>flights used</th>"
         "<th>unstable</th><th>failed</th></tr>\n";
    for (const doe::BiasRow& r : rows) {
      if (r.cell < 0 || r.quantity != "rel_h2_error") continue;
      h << "<tr>" << Td(r.method, true) << Td(r.input, true) << Td(std::to_string(r.cell)) << Td(std::to_string(r.n))
        << Td(std::to_string(r.dropped_unstable)) << Td(std::to_string(r.dropped_failed)) << "</tr>\n";
    }
    h << "</table>\n";
  } else {
    h << "<p class=\"note\">No model was dropped: every flight of known truth gave a stable model.</p>\n";
  }
  if (!h2.empty()) {
    auto best = h2.begin(), worst = h2.begin();
    for (auto it = h2.begin(); it != h2.end(); ++it) {
      if (it->second < best->second) best = it;
      if (it->second > worst->second) worst = it;
    }
    h << "<p><b>Finding.</b> ";
    if (h2.size() == 1) {
      h << HtmlEscape(best->first.first) << " with u = " << HtmlEscape(best->first.second) << " identifies the input channel with a mean "
        << "relative H2 error of " << Num(best->second) << ".";
    } else {
      h << "Closest to the true input channel: " << HtmlEscape(best->first.first) << " with u = "
        << HtmlEscape(best->first.second) << " (mean relative H2 error " << Num(best->second)
        << "); farthest: " << HtmlEscape(worst->first.first) << " with u = " << HtmlEscape(worst->first.second) << " (" << Num(worst->second) << ", " << Num(worst->second / best->second)
        << " times as large).";
      for (const char* method : {"po-moesp", "moesp"}) {
        const auto vo = h2.find({method, "vo_position"}), truth = h2.find({method, "true_position"});
        if (vo != h2.end() && truth != h2.end()) {
          h << " " << method << ": u = VO position " << Num(vo->second) << " against u = true position "
            << Num(truth->second) << (vo->second > truth->second ? " — the VO input, which carries the error, "
                                                                    "biases the model."
                                                                  : ".");
        }
      }
    }
    h << "</p>\n";
  }
  h << "</section>\n";
  return h.str();
}

std::string NoiseModelChecksSection(const doe::CampaignResults& results, double alpha) {
  std::ostringstream h;
  h << "<section id=\"noise-checks\"><h2>Checks of the identified noise models</h2>\n";
  const std::vector<doe::NoiseModelCheckSummary> rows = doe::SummarizeNoiseModelChecks(results, alpha);
  int identified = 0;
  for (const doe::NoiseModelCheckSummary& r : rows) identified += r.identified;
  if (identified == 0) {
    h << "<p>No flight was identified, so there are no noise models to check.</p></section>\n";
    return h.str();
  }
  char a[32];
  std::snprintf(a, sizeof a, "%g", alpha);
  h << "<p class=\"note\">Every identification's K and Σe are fitted by prediction error; the invariant is that Σe "
       "equals the covariance of the model's own one-step residuals on the flight (ratio 1 per axis; consistent "
       "within 5 %). The residuals are then tested at α = " << a << ": for whiteness (Ljung–Box, 20 lags) and for "
       "correlation with the past inputs (the χ² test of the residual regressed on 20 lagged inputs). For a true "
       "model each test rejects on an axis in a share α of the flights, on some axis in about 1 − (1 − α)³. "
       "Per-flight values: <code>/flights/ident/innovation_cov_ratio</code>, <code>ljung_box_p</code>, "
       "<code>input_correlation_p</code> (and in every <code>/flights/ident_variants/*</code>).</p>\n"
    << "<table><tr><th class=\"text\">method</th><th class=\"text\">input</th><th>identified</th>"
       "<th>consistent</th><th>Σe / residual power (median, range)</th><th>whiteness rejected x, y, z (any)</th>"
       "<th>past-input correlation rejected x, y, z (any)</th></tr>\n";
  const doe::NoiseModelCheckSummary* worst = &rows.front();
  for (const doe::NoiseModelCheckSummary& r : rows) {
    h << "<tr>" << Td(r.method, true) << Td(r.input, true) << Td(std::to_string(r.identified) + " of " + std::to_string(r.flights))
      << Td(Num(r.consistent_share)) << Td(Num(r.ratio_median) + " (" + Num(r.ratio_min) + "–" + Num(r.ratio_max) + ")")
      << Td(Num(r.ljung_box_rejection[0]) + ", " + Num(r.ljung_box_rejection[1]) + ", " + Num(r.ljung_box_rejection[2]) +
            " (" + Num(r.ljung_box_rejection_any) + ")")
      << Td(Num(r.input_correlation_rejection[0]) + ", " + Num(r.input_correlation_rejection[1]) + ", " +
            Num(r.input_correlation_rejection[2]) + " (" + Num(r.input_correlation_rejection_any) + ")")
      << "</tr>\n";
    if (r.identified > 0 && !(r.ljung_box_rejection_any + r.input_correlation_rejection_any <=
                              worst->ljung_box_rejection_any + worst->input_correlation_rejection_any)) {
      worst = &r;
    }
  }
  h << "</table>\n<p><b>Finding.</b> ";
  const double expected_any = 1.0 - std::pow(1.0 - alpha, 3);
  bool any_inconsistent = false;
  for (const doe::NoiseModelCheckSummary& r : rows) any_inconsistent = any_inconsistent || r.consistent_share < 1.0;
  h << (any_inconsistent ? "Some noise models are not the covariance of their own residuals (see the consistent column). "
                         : "Every noise model is the covariance of its own residuals. ");
  h << HtmlEscape(worst->method) << (worst->input.empty() ? "" : " with u = " + HtmlEscape(worst->input))
    << " leaves the most structure in its residuals: whiteness rejected on some axis in "
    << Num(worst->ljung_box_rejection_any) << " of the flights and past-input correlation in "
    << Num(worst->input_correlation_rejection_any) << ", against " << Num(expected_any)
    << " for a true model.";
  if (worst->ljung_box_rejection_any > 2.0 * expected_any) {
    h << " Residuals this far from white say that the identified order or model class does not capture the "
         "error's dynamics, or that the closed loop u = p + y biases the method (see the README's table of "
         "methods by input).";
  }
  h << "</p>\n</section>\n";
  return h.str();
}

std::string TransformSection(const doe::CampaignResults& results, double alpha) {
  std::ostringstream h;
  h << "<section id=\"transforms\"><h2>ANOVA under each response transform</h2>\n";
  if (results.anova_transforms.empty() || results.anova.size() < 2) {
    h << "<p>The results hold no ANOVAs under the transforms side by side, or fewer than two campaigns "
         "(they are computed by <code>vodoe run</code> and <code>vodoe merge</code> of two or more campaigns).</p>"
         "</section>\n";
    return h.str();
  }
  std::vector<RejectionTable> tables;
  std::vector<std::string> names;
  for (const doe::TransformedAnova& t : results.anova_transforms) {
    doe::CampaignResults copy;
    copy.design = results.design;
    copy.noise_model = results.noise_model;
    copy.anova_model = results.anova_model;
    copy.flights = results.flights;
    copy.anova = t.anova;
    tables.push_back(RejectionRates(copy, alpha));
    names.push_back(t.transform);
  }
  const RejectionTable& first = tables.front();
  h << "<p class=\"note\">Share of the campaigns in which each source was significant (p &lt; " << Num(alpha)
    << ") with the responses untransformed, log-transformed and Box–Cox-transformed (λ per response by profile "
       "likelihood on the pooled campaigns). Red: the truth does not depend on the source (type-I error, expected "
       "near α); green: it does (power). A response with a value ≤ 0 is not analysed under log or Box–Cox (n/a). "
       "The analysis.anova.transform of this run is <b>"
    << HtmlEscape(results.anova_transform) << "</b>. Every column uses the run's analysis.anova.test where it applies "
       "to its scale: f and permutation under every transform; tobit and fit_se weights (their bound 0 and the fits' "
       "standard errors are on the untransformed scale) under none only, the F test under log and Box–Cox. All rows: "
       "<code>vodoe export --table anova</code>.</p>\n"
    << "<table><tr><th class=\"text\">response</th><th class=\"text\">source</th><th class=\"text\">truth</th>";
  for (const std::string& n : names) h << "<th>" << HtmlEscape(n) << "</th>";
  h << "<th>Box–Cox λ</th></tr>\n";
  // Per transform: Σ |type-I − α| and Σ power, with their counts, for the finding.
  std::vector<double> dev(names.size(), 0.0), power(names.size(), 0.0);
  std::vector<int> dev_n(names.size(), 0), power_n(names.size(), 0);
  for (std::size_t i = 0; i < first.responses.size(); ++i) {
    double lambda = std::nan("");
    for (std::size_t k = 0; k < names.size(); ++k) {
      if (names[k] == "boxcox" && !results.anova_transforms[k].anova.empty()) {
        lambda = results.anova_transforms[k].anova.front().responses[i].lambda;
      }
    }
    for (std::size_t s = 0; s < first.sources.size(); ++s) {
      const RejectionRate& base = first.At(i, s);
      const std::string cls = base.truth == TruthEffect::kActive ? " class=\"power\"" : (base.truth == TruthEffect::kNull ? " class=\"typeI\"" : "");
      h << "<tr>" << Td(first.responses[i], true) << Td(first.sources[s], true) << Td(TruthEffectName(base.truth), true);
      for (std::size_t k = 0; k < tables.size(); ++k) {
        const RejectionTable& t = tables[k];
        const bool same_shape = t.responses.size() == first.responses.size() && t.sources.size() == first.sources.size();
        const RejectionRate* c = same_shape ? &t.At(i, s) : nullptr;
        if (!c || c->rejected.trials == 0) {
          h << "<td" << cls << ">n/a</td>";
          continue;
        }
        h << "<td" << cls << ">" << Num(c->rejected.rate) << "</td>";
        if (base.truth == TruthEffect::kNull) {
          dev[k] += std::abs(c->rejected.rate - alpha);
          ++dev_n[k];
        } else if (base.truth == TruthEffect::kActive) {
          power[k] += c->rejected.rate;
          ++power_n[k];
        }
      }
      h << Td(Num(lambda)) << "</tr>\n";
    }
  }
  h << "</table>\n<p><b>Finding.</b> ";
  for (std::size_t k = 0; k < names.size(); ++k) {
    h << (k ? "; " : "") << HtmlEscape(names[k]) << ": mean |type-I error − α| " << (dev_n[k] ? Num(dev[k] / dev_n[k]) : "–")
      << " over " << dev_n[k] << " null source(s), mean power " << (power_n[k] ? Num(power[k] / power_n[k]) : "–")
      << " over " << power_n[k] << " active";
  }
  h << ". Compare only where both transforms analysed the response (the counts).</p>\n</section>\n";
  return h.str();
}

std::string ModelBuildingSection(const doe::CampaignResults& results) {
  std::ostringstream h;
  h << "<section id=\"model-building\"><h2>The thesis' model building re-run on every campaign</h2>\n";
  doe::Scenario scenario;
  try {
    scenario = doe::LoadScenarioText(results.scenario_text, results.scenario_name);
  } catch (const std::exception&) {
    h << "<p>These results hold no simulation scenario (logged flights): there is no generator to compare the "
         "models with. <code>vodoe fit</code> builds the models of a logged campaign.</p></section>\n";
    return h.str();
  }
  const doe::ModelBuildingStudy study = doe::RunModelBuildingStudy(results, scenario, {});
  if (study.campaigns == 0) {
    h << "<p>No complete campaign (every run flown to the end) with a noise component to model.</p></section>\n";
    return h.str();
  }
  h << "<p class=\"note\">Chapter 4 on each of the " << study.campaigns
    << " campaigns: the ANOVA of the main effects of the campaign's fitted noise terms selects the terms ("
    << HtmlEscape(study.rule) << ")"
    << (study.split_factor.empty() ? std::string() : ", least squares in natural units per level of " + HtmlEscape(study.split_factor))
    << ". Against the generator's models"
    << (study.coefficient_truth_known ? "" : " (not known for this noise source: only the cell predictions are compared)")
    << ": how often each term is selected, and the coefficient's bias and RMSE over the campaigns, an unselected term "
       "counting as 0. All rows and the predictions per cell: <code>vodoe export --table models</code> (its "
       "<code>--select</code> and <code>--split</code> change the rule).";
  if (study.skipped_campaigns > 0) h << " " << study.skipped_campaigns << " incomplete campaign(s) left out.";
  h << "</p>\n<table><tr><th class=\"text\">model</th><th class=\"text\">term</th><th class=\"text\">in the "
       "truth</th><th>truth</th><th>selected</th><th>mean</th><th>bias</th><th>RMSE</th><th>mean when selected</th></tr>\n";
  double true_rate = 0.0, null_rate = 0.0;
  int true_n = 0, null_n = 0;
  for (const doe::TermRecovery& t : study.terms) {
    const std::string model = t.response + (t.split_level.empty() ? "" : ", " + study.split_factor + "=" + t.split_level);
    const std::string in = !study.coefficient_truth_known ? "?" : (t.truth_in_model ? "yes" : "no");
    const std::string cls = !study.coefficient_truth_known || t.term == "(Intercept)" ? ""
                            : (t.truth_in_model ? " class=\"power\"" : " class=\"typeI\"");
    h << "<tr>" << Td(model, true) << Td(t.term, true) << Td(in, true) << Td(Num(t.truth)) << "<td" << cls << ">"
      << Num(t.selected_rate) << "</td>" << Td(Num(t.mean)) << Td(Num(t.bias)) << Td(Num(t.rmse))
      << Td(Num(t.mean_when_selected)) << "</tr>\n";
    if (study.coefficient_truth_known && t.term != "(Intercept)") {
      (t.truth_in_model ? true_rate : null_rate) += t.selected_rate;
      ++(t.truth_in_model ? true_n : null_n);
    }
  }
  h << "</table>\n";
  // The cell predictions, summarised per response: RMSE relative to the true cell value.
  std::map<std::string, std::pair<double, int>> relative;
  for (const doe::CellPrediction& p : study.cells) {
    if (!(std::abs(p.truth) > 0.0) || !std::isfinite(p.rmse)) continue;
    relative[p.response].first += p.rmse / std::abs(p.truth);
    ++relative[p.response].second;
  }
  h << "<p><b>Finding.</b> ";
  if (study.coefficient_truth_known) {
    h << "The terms of the generator's models were selected in " << (true_n ? Num(true_rate / true_n) : "–")
      << " of the campaigns on average (" << true_n << " term(s)); terms it lacks in "
      << (null_n ? Num(null_rate / null_n) : "–") << " (" << null_n << " term(s); the rule's nominal rate is its α). ";
  }
  if (!relative.empty()) {
    h << "Mean RMSE of the re-fitted models' predictions at the design cells, relative to the true cell value: ";
    bool first = true;
    for (const auto& [response, v] : relative) {
      h << (first ? "" : ", ") << HtmlEscape(response) << " " << Num(v.first / v.second);
      first = false;
    }
    h << ".";
  }
  for (const std::string& note : study.notes) h << " " << HtmlEscape(note) << ".";
  h << "</p>\n";
  // Cross-validation: does CV on one campaign estimate the error on the next one?
  double loo_ratio = 0.0, in_ratio = 0.0;
  int ratios = 0;
  if (!study.cross_validation.empty()) {
    h << "<h3>Cross-validation of the re-fitted models</h3>\n<p class=\"note\">Per model, root mean squares over "
         "the campaigns: the leave-one-run-out (PRESS) and k-fold errors, the in-sample residual, and the actual "
         "error of the model's predictions against the fitted terms of the next campaign of the same design. The terms "
         "are selected once on all runs. <code>vodoe export --table cv</code>.</p>\n<table><tr><th class=\"text\">"
         "model</th><th class=\"text\">scheme</th><th>k</th><th>CV RMSE</th><th>in-sample RMSE</th><th>actual "
         "RMSE</th><th>campaigns</th></tr>\n";
    for (const doe::CrossValidation& v : study.cross_validation) {
      const std::string model = v.response + (v.split_level.empty() ? "" : ", " + study.split_factor + "=" + v.split_level);
      h << "<tr>" << Td(model, true) << Td(v.scheme, true) << Td(std::to_string(v.k)) << Td(Num(v.cv_rmse))
        << Td(Num(v.in_sample_rmse)) << Td(Num(v.actual_rmse)) << Td(std::to_string(v.campaigns)) << "</tr>\n";
      if (v.scheme == "loo" && v.actual_rmse > 0.0 && std::isfinite(v.cv_rmse) && std::isfinite(v.in_sample_rmse)) {
        loo_ratio += v.cv_rmse / v.actual_rmse;
        in_ratio += v.in_sample_rmse / v.actual_rmse;
        ++ratios;
      }
    }
    h << "</table>\n";
    if (ratios > 0) {
      h << "<p><b>Finding.</b> Over " << ratios << " models the leave-one-out error is " << Num(loo_ratio / ratios)
        << " times the actual error on an independent campaign, the in-sample error " << Num(in_ratio / ratios)
        << " times it (below 1: optimistic).</p>\n";
    }
  }
  h << "</section>\n";
  return h.str();
}

namespace {

// "0.998, 0.97, 0.47" of a sorted |eig| vector.
std::string List(const std::vector<double>& v) {
  std::string out;
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + Num(v[i]);
  return out.empty() ? "–" : out;
}

std::string Rate(int count, int of) {
  return of ? Num(static_cast<double>(count) / of) + " (" + std::to_string(count) + "/" + std::to_string(of) + ")" : "–";
}

// A note as a sentence: its first letter capitalised.
std::string Sentence(std::string note) {
  if (!note.empty() && note[0] >= 'a' && note[0] <= 'z') note[0] = static_cast<char>(note[0] - 'a' + 'A');
  return note;
}

bool ReadScenario(const doe::CampaignResults& results, doe::Scenario& scenario) {
  try {
    scenario = doe::LoadScenarioText(results.scenario_text, results.scenario_name);
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace

std::string InterpolationSection(const doe::CampaignResults& results) {
  std::ostringstream h;
  h << "<section id=\"interpolation\"><h2>Matrix interpolation in TAV re-run on every campaign</h2>\n";
  doe::Scenario scenario;
  if (!ReadScenario(results, scenario)) {
    h << "<p>These results hold no simulation scenario (logged flights): the interpolation is re-run only on "
         "simulated campaigns.</p></section>\n";
    return h.str();
  }
  const doe::MatrixInterpolationStudy study = doe::RunMatrixInterpolationStudy(results, scenario, {});
  if (study.campaigns == 0) {
    h << "<p>No interpolation";
    for (const std::string& note : study.notes) h << ": " << HtmlEscape(note);
    h << ".</p></section>\n";
    return h.str();
  }
  h << "<p class=\"note\">Per campaign, the identified A, B, C, K (" << HtmlEscape(study.method) << ", u = "
    << HtmlEscape(study.input) << ") of its flights interpolated in " << HtmlEscape(study.tav_factor)
    << " as the thesis did (eq. 4.71–4.74: an entry whose level means differ by more than " << Num(study.threshold)
    << " gets the least-squares line, the others the mean of every flight), evaluated at every TAV level of the design, "
       "over " << study.campaigns << " campaign(s). Two state bases: <i>identified</i>, the matrices as PO-MOESP / MOESP "
       "return them — each flight in the basis of its own data's singular vectors, with arbitrary signs, so the entries "
       "interpolated across flights mix bases (the thesis' procedure) — and <i>output</i>, every model first brought to "
       "the unique basis where C = I (x' = C x), so that only the system is interpolated. "
    << (study.truth_known ? "The truth is the generator's model at each TAV, seen from the identification input. "
                          : "The VO error is not the state-space component alone, so there is no true model to compare with: "
                            "only the stability is reported. ")
    << "All rows: <code>vodoe export --table interpolation</code>.";
  if (study.skipped_campaigns > 0) {
    h << " " << study.skipped_campaigns << " campaign(s) left out (incomplete, or a flight whose identification failed).";
  }
  h << "</p>\n<table><tr><th class=\"text\">basis</th><th>TAV</th><th class=\"text\">fitted on</th><th>campaigns</th>"
       "<th>A − KC stable</th><th>mean ρ(A − KC)</th><th>A stable</th><th>true ρ(A − KC)</th><th class=\"text\">|eig A| "
       "interpolated (mean)</th><th class=\"text\">|eig A| true</th><th>median rel. H2 error</th></tr>\n";
  for (const doe::InterpolationLevel& l : study.levels) {
    h << "<tr>" << Td(l.basis, true) << Td(Num(l.tav)) << Td(l.held_out ? "other levels" : "all levels", true)
      << Td(std::to_string(l.campaigns)) << Td(Rate(l.predictor_stable, l.campaigns)) << Td(Num(l.mean_predictor_radius))
      << Td(Rate(l.a_stable, l.campaigns)) << Td(Num(l.true_predictor_radius)) << Td(List(l.eig_abs_mean), true)
      << Td(List(l.eig_abs_true), true) << Td(Num(l.median_rel_h2_error)) << "</tr>\n";
  }
  h << "</table>\n<p><b>Finding.</b> ";
  for (const char* basis : {"identified", "output"}) {
    std::string rates;
    for (const doe::InterpolationLevel& l : study.levels) {
      if (l.basis != basis || l.held_out) continue;
      rates += (rates.empty() ? "" : ", ") + Num(100.0 * l.predictor_stable_rate) + " % at TAV " + Num(l.tav);
    }
    if (rates.empty()) continue;
    h << "In the " << basis << " basis the interpolated predictor A − KC is stable in " << rates << " of the campaigns";
    std::string held;
    for (const doe::InterpolationLevel& l : study.levels) {
      if (l.basis != basis || !l.held_out) continue;
      held += (held.empty() ? "" : ", ") + Num(100.0 * l.predictor_stable_rate) + " % at TAV " + Num(l.tav);
    }
    if (!held.empty()) h << " (fitted without the level: " << held << ")";
    h << ". ";
  }
  if (study.truth_known) {
    double worst = 0.0;
    std::string where;
    for (const doe::InterpolationLevel& l : study.levels) {
      if (l.held_out || l.eig_abs_rmse.empty()) continue;
      for (std::size_t i = 0; i < l.eig_abs_rmse.size(); ++i) {
        if (l.eig_abs_rmse[i] > worst) {
          worst = l.eig_abs_rmse[i];
          where = l.basis + " basis, TAV " + Num(l.tav) + ", |eig " + std::to_string(i + 1) + "| " + Num(l.eig_abs_true[i]);
        }
      }
    }
    h << "The largest RMSE of an interpolated |eig A| against the truth is " << Num(worst) << " (" << HtmlEscape(where)
      << "). ";
    std::string unstable;
    for (const doe::InterpolationLevel& l : study.levels) {
      if (l.basis == "identified" && !l.held_out && l.true_predictor_radius >= 1.0) {
        unstable += (unstable.empty() ? "" : ", ") + Num(l.tav) + " (ρ = " + Num(l.true_predictor_radius) + ")";
      }
    }
    if (!unstable.empty()) {
      h << "The true model's own A − KC is unstable at TAV " << unstable
        << ": its innovation form is not a predictor there, so a stable interpolated predictor cannot equal it. ";
    }
  }
  h << "A stable rate below 1 means that a Kalman predictor built from the campaign's interpolated model diverges at "
       "that TAV, as the thesis' own does at 0.2 (ρ = 1.009).";
  for (const std::string& note : study.notes) h << " " << HtmlEscape(Sentence(note)) << ".";
  h << "</p>\n</section>\n";
  return h.str();
}

std::string PredictorCrossValidationSection(const doe::CampaignResults& results, int max_campaigns, int threads) {
  std::ostringstream h;
  h << "<section id=\"predictor-cv\"><h2>Cross-validation of the Kalman predictors</h2>\n";
  doe::Scenario scenario;
  if (!ReadScenario(results, scenario)) {
    h << "<p>These results hold no simulation scenario (logged flights): the held-out flights cannot be flown "
         "again.</p></section>\n";
    return h.str();
  }
  doe::PredictorCrossValidation cv;
  try {
    cv = doe::RunPredictorCrossValidation(results, scenario, {.max_campaigns = max_campaigns, .threads = threads, .interpolation = {}});
  } catch (const std::exception& e) {
    h << "<p>The held-out flights could not be flown again: " << HtmlEscape(e.what()) << "</p></section>\n";
    return h.str();
  }
  if (cv.rows.empty()) {
    h << "<p>No cross-validation";
    for (const std::string& note : cv.notes) h << ": " << HtmlEscape(note);
    h << ".</p></section>\n";
    return h.str();
  }
  h << "<p class=\"note\">The steady-state complete predictor (eq. 3.59–3.63) of the model identified on one flight ("
    << HtmlEscape(cv.method) << ", u = " << HtmlEscape(cv.input) << "), run on a held-out flight of the same cell — the "
    << HtmlEscape(cv.held_out_flight) << "'s — against the held-out flight's own predictor on it (in sample): E_abs of "
       "eq. 3.70, ‖y − ŷ‖ over the outputs and |y − ŷ| per axis, mean over the flight, then over the (model, flight) "
       "pairs; every predictor from x(0) = 0. "
    << cv.campaigns << " test campaign(s), " << cv.flights_flown
    << " flights flown again (the series are not stored; each flight is a pure function of its indices)."
    << (cv.tav_basis.empty() ? "" : " <i>tav_level</i>: the campaign's models interpolated in TAV (" + cv.tav_basis +
                                         " basis) without one level, at that level, against the interpolation on "
                                         "every level.")
    << " The true model's predictor, where it is known and stable on every pair, is the floor. <code>vodoe export "
       "--table cv</code> (family <code>predictor</code>).</p>\n<table><tr><th class=\"text\">scheme</th><th "
       "class=\"text\">response</th><th>held out, m</th><th>in sample, m</th><th>ratio</th><th>true predictor, m</th>"
       "<th>pairs</th><th>left out (unstable)</th></tr>\n";
  for (const doe::PredictorValidation& v : cv.rows) {
    h << "<tr>" << Td(v.scheme, true) << Td(v.response, true) << Td(Num(v.held_out)) << Td(Num(v.in_sample))
      << Td(Num(v.held_out / v.in_sample)) << Td(Num(v.truth)) << Td(std::to_string(v.pairs))
      << Td(std::to_string(v.unstable)) << "</tr>\n";
  }
  h << "</table>\n<p><b>Finding.</b> ";
  for (const doe::PredictorValidation& v : cv.rows) {
    if (v.response != "E_abs" || v.pairs == 0) continue;
    if (v.scheme == "flight") {
      h << "A predictor identified on another flight of the same cell predicts a flight with E_abs " << Num(v.held_out)
        << " m against " << Num(v.in_sample) << " m for the flight's own predictor (" << Num(v.held_out / v.in_sample)
        << " times, over " << v.pairs << " pairs in " << v.campaigns << " campaign(s)): the in-sample E_abs the thesis "
        << "reported per flight is " << (v.held_out > v.in_sample ? "optimistic" : "not optimistic") << " by "
        << Num(std::abs(v.held_out / v.in_sample - 1.0) * 100.0) << " %. ";
    } else {
      h << "Interpolated at a TAV level left out of the fit, the predictor's E_abs is " << Num(v.held_out) << " m against "
        << Num(v.in_sample) << " m with every level in the fit (" << Num(v.held_out / v.in_sample) << " times, "
        << v.pairs << " flights); " << v.unstable << " held-out interpolation(s) gave an unstable predictor. ";
    }
    if (std::isfinite(v.truth)) h << "The true predictor reaches " << Num(v.truth) << " m on the same flights. ";
  }
  for (const std::string& note : cv.notes) h << HtmlEscape(Sentence(note)) << ". ";
  h << "</p>\n</section>\n";
  return h.str();
}

}  // namespace vodoe::results
