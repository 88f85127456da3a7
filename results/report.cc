#include "results/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <map>
#include <sstream>
#include <stdexcept>

#include "doe/scenario.h"
#include "estimation/allan/noise_fit.h"
#include "results/atomic_file.h"
#include "results/base64.h"
#include "results/gnuplot_figure.h"
#include "results/html_text.h"
#include "results/report_figures.h"
#include "results/report_pooled.h"
#include "results/report_statistics.h"
#include "results/report_studies.h"

namespace vodoe::results {

namespace {

namespace fs = std::filesystem;

// Failed flights listed one by one, at most; the rest are counted.
constexpr std::size_t kMaxFailedRows = 200;

std::string Escape(const std::string& text) { return HtmlEscape(text, Apostrophe::kEscape); }

std::string Num(double v, int digits = 4) {
  if (std::isnan(v)) return "–";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, v);
  return buffer;
}

// "Type III" etc. from the scenario stored in the results (analysis.anova.sstype); the runner
// computed the ANOVAs with it. Empty when the stored text cannot be read back.
std::string SumOfSquaresLabel(const doe::CampaignResults& r) {
  if (r.scenario_text.empty()) return "";
  try {
    const int type = doe::LoadScenarioText(r.scenario_text, "the scenario stored in the results").analysis.anova.sstype;
    return type == 1 ? "Type I" : (type == 2 ? "Type II" : "Type III");
  } catch (const std::exception&) {
    return "";
  }
}

std::string Cell(const std::string& text, const std::string& cls = "") {
  return cls.empty() ? "<td>" + text + "</td>" : "<td class=\"" + cls + "\">" + text + "</td>";
}

constexpr const char* kStyle = R"css(
body { font-family: "DejaVu Sans", Helvetica, Arial, sans-serif; margin: 2em auto; max-width: 1400px;
       padding: 0 1.5em; color: #222; line-height: 1.45; }
h1 { font-size: 1.7em; margin-bottom: 0.2em; }
h2 { border-bottom: 2px solid #1f77b4; padding-bottom: 0.15em; margin-top: 2em; }
h3 { margin: 1.2em 0 0.4em; font-size: 1.05em; }
nav a { margin-right: 1em; }
.meta { color: #666; }
table { border-collapse: collapse; margin: 0.5em 0 1em; font-size: 0.9em; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.55em; text-align: right; }
th { background: #eef3f8; }
td.text, th.text { text-align: left; }
table.kv td:first-child { text-align: left; font-weight: bold; background: #f7f7f7; }
table.kv td { text-align: left; }
tr.sig td { background: #fff3cd; font-weight: bold; }
td.power { background: #e3f1e3; }
td.typeI { background: #fbe5e5; }
.grid { display: flex; flex-wrap: wrap; gap: 0 1.5em; }
figure { margin: 1.5em 0; }
figure img { max-width: 100%; border: 1px solid #ddd; }
figcaption { font-size: 0.9em; color: #444; max-width: 1100px; }
.missing { background: #fbe5e5; border-left: 4px solid #d62728; padding: 0.5em 1em; }
.note { color: #555; font-size: 0.9em; }
pre { background: #f7f7f7; padding: 0.8em; overflow-x: auto; font-size: 0.85em; }
small { color: #555; }
)css";

int CountDistinctCampaigns(const doe::CampaignResults& r) {
  std::set<int> c;
  for (const auto& f : r.flights) c.insert(f.campaign);
  return static_cast<int>(c.size());
}

// A results file of `vodoe analyze`: every flight a logged one (status "logged"), no generator.
bool IsLoggedCampaign(const doe::CampaignResults& r) {
  if (r.flights.empty()) return false;
  for (const auto& f : r.flights) {
    if (!FlightLogged(f)) return false;
  }
  return true;
}

// The flights of a logged campaign without a design (no factor with two levels: trials of one
// condition, or one flight) have no ANOVA; the report then has no ANOVA section.
bool HasNoDesign(const doe::CampaignResults& r) {
  for (const auto& factor : r.design.factors) {
    if (factor.LevelCount() >= 2) return false;
  }
  return true;
}

void ProvenanceSection(std::ostringstream& h, const doe::CampaignResults& r) {
  int completed = 0, logged = 0, identified = 0;
  for (const auto& f : r.flights) {
    completed += FlightCompleted(f) ? 1 : 0;
    logged += FlightLogged(f) ? 1 : 0;
    identified += f.ident.ok ? 1 : 0;
  }
  const bool logged_campaign = IsLoggedCampaign(r);
  h << "<section id=\"scenario\"><h2>Scenario and provenance</h2>\n<table class=\"kv\">\n";
  auto row = [&h](const std::string& key, const std::string& value) {
    h << "<tr><td>" << Escape(key) << "</td><td>" << value << "</td></tr>\n";
  };
  row("scenario", Escape(r.scenario_name.empty() ? "(unnamed)" : r.scenario_name));
  if (logged_campaign) {
    row("source", "logged flights (vodoe analyze of the manifest below): no simulation, no random stream");
    row("campaign", HasNoDesign(r) ? std::string("one condition without a design (no factor with two levels): "
                                                 "per-flight analyses and pooled statistics, no ANOVA")
                                   : "one logged campaign, " + std::to_string(r.anova.size()) + " ANOVA");
  } else {
    row("seed", std::to_string(r.seed));
    row("Monte Carlo campaigns", std::to_string(r.campaigns) + " asked, " + std::to_string(CountDistinctCampaigns(r)) +
                                     " with flights in this file, " + std::to_string(r.anova.size()) + " analysed");
  }
  std::string counts;
  if (completed > 0 || logged == 0) counts = std::to_string(completed) + " completed, ";
  if (logged > 0) counts += std::to_string(logged) + " logged, ";
  row("flights", std::to_string(r.flights.size()) + " (" + counts + std::to_string(identified) +
                     " with an identified model)");
  row("noise model fitted", Escape(estimation::NoiseModelName(r.noise_model)) + " (terms " +
                                [&] {
                                  std::string t;
                                  for (const auto& n : NoiseTermNames(r.noise_model)) t += (t.empty() ? "" : ", ") + n;
                                  return Escape(t);
                                }() + ")");
  {
    // The goodness of the noise-term fits (estimation/allan/noise_fit.h): how many axis fits the
    // model does not describe, with the worst one, and the terms at their bounds.
    int fitted = 0, misfits = 0, bounded = 0;
    const doe::FlightResult* worst = nullptr;
    int worst_axis = 0;
    std::map<std::string, int> chosen;
    for (const auto& f : r.flights) {
      for (int a = 0; a < doe::kAxes; ++a) {
        const doe::AxisNoiseResult& x = f.noise[static_cast<std::size_t>(a)];
        if (x.tau.empty()) continue;
        ++fitted;
        bounded += x.at_bound != 0 ? 1 : 0;
        ++chosen[estimation::NoiseModelName(x.model)];
        if (!x.misfit) continue;
        ++misfits;
        if (worst == nullptr || x.reduced_chi2 > worst->noise[static_cast<std::size_t>(worst_axis)].reduced_chi2) {
          worst = &f;
          worst_axis = a;
        }
      }
    }
    std::string quality = std::to_string(fitted) + " axis fits; " + std::to_string(misfits) +
                          " where the model does not describe the data (reduced χ² above its 99.9 % point, or the curve outside an estimate's 99.9 % interval)";
    if (worst != nullptr) {
      const doe::AxisNoiseResult& x = worst->noise[static_cast<std::size_t>(worst_axis)];
      quality = "<strong>warning:</strong> " + Escape(quality) + "; worst: campaign " + std::to_string(worst->campaign) +
                ", run " + std::to_string(worst->run) + ", axis " + doe::kAxisNames[static_cast<std::size_t>(worst_axis)] + ": " +
                Escape(x.reduced_chi2 > x.misfit_threshold
                           ? estimation::NoiseFitWarning(x.model, x.reduced_chi2, x.misfit_threshold)
                           : estimation::NoiseModelName(x.model) +
                                 " leaves the pointwise 99.9 % envelope of the data (the fitted curve is outside an "
                                 "estimate's interval at some τ)");
    } else {
      quality = Escape(quality);
    }
    quality += "; " + std::to_string(bounded) + " with a term at its bound (shown as 0 (bound))";
    if (r.noise_model == estimation::NoiseModelKind::kAuto) {
      std::string choice;
      for (const auto& [name, count] : chosen) choice += (choice.empty() ? "" : ", ") + name + " " + std::to_string(count);
      quality += "; models chosen by AICc: " + Escape(choice);
    }
    row("noise-term fits", quality);
    // Smooth errors (issue 21): the local log-log slope of the Allan deviation over the first
    // octaves of τ, median over the fitted axes. White noise falls with slope −½; a VIO estimate
    // smoothed by its filter rises (+½ … +1), which N, K, Gauss–Markov and R do not describe.
    std::vector<double> slopes;
    double tau_low = 0.0, tau_high = 0.0;
    int n_bound = 0;
    for (const auto& f : r.flights) {
      for (const doe::AxisNoiseResult& x : f.noise) {
        if (x.tau.size() < 3 || !(x.adev[0] > 0.0) || !(x.adev[2] > 0.0)) continue;
        slopes.push_back(std::log(x.adev[2] / x.adev[0]) / std::log(x.tau[2] / x.tau[0]));
        tau_low = x.tau[0];
        tau_high = x.tau[2];
        n_bound += (x.at_bound & estimation::kBoundN) != 0 ? 1 : 0;
      }
    }
    if (!slopes.empty()) {
      std::sort(slopes.begin(), slopes.end());
      const double slope = slopes[slopes.size() / 2];
      char text[512];
      if (slope > 0.0) {
        std::snprintf(text, sizeof text,
                      "smooth: the Allan deviation rises with slope %+.2f at τ %.3g–%.3g s (median over %zu axes; white "
                      "noise falls with slope −½), as a filtered estimate's error does; N is at its bound on %d of them. "
                      "The noise terms cannot follow such an error: vodoe fit's spectral model can, and vodoe check "
                      "measures how well",
                      slope, tau_low, tau_high, slopes.size(), n_bound);
      } else {
        std::snprintf(text, sizeof text,
                      "not smooth: the Allan deviation falls with slope %+.2f at τ %.3g–%.3g s (median over %zu axes; "
                      "white noise: −½)",
                      slope, tau_low, tau_high, slopes.size());
      }
      row("error at short τ", Escape(text));
    }
  }
  const std::string sstype = SumOfSquaresLabel(r);
  row("ANOVA model", Escape(r.anova_model.empty() ? "2way" : r.anova_model) +
                         (sstype.empty() ? "" : ", " + sstype + " sums of squares"));
  row("flight reuse", r.flight_reuse == "cell"
                          ? std::string("cell: the replicates of a design point share one flight path per ") +
                                (r.flight_reuse_block > 0 ? std::to_string(r.flight_reuse_block) + " stream replicates"
                                                          : std::string("run")) +
                                ", each with its own VO error (noise-term results as if every flight were flown; "
                                "identification conditional on the shared paths)"
                          : std::string("none: every flight flown"));
  row("shard", std::to_string(r.shard_index + 1) + " of " + std::to_string(r.shard_count));
  row("vodoe version", Escape(r.vodoe_version.empty() ? "unknown" : r.vodoe_version));
  std::string factors;
  for (const auto& f : r.design.factors) {
    std::string levels;
    for (const auto& l : f.labels) levels += (levels.empty() ? "" : ", ") + l;
    factors += (factors.empty() ? "" : "<br>") + Escape(f.name) + (f.unit.empty() ? "" : " [" + Escape(f.unit) + "]") +
               ": " + Escape(levels) + (f.IsQuantitative() ? "" : " (qualitative)");
  }
  row("factors", factors.empty() ? "none" : factors);
  std::string design = std::to_string(r.design.runs.size()) + " runs, " + std::to_string(r.design.design_points) +
                       " design points";
  if (r.design.fraction) {
    std::string g;
    for (const auto& t : r.design.fraction->generator_text) g += (g.empty() ? "" : "; ") + t;
    design += "; fraction 2^(" + std::to_string(r.design.fraction->k) + "−" + std::to_string(r.design.fraction->p) +
              "), generators " + Escape(g) + ", resolution " + std::to_string(r.design.fraction->resolution);
  }
  if (!r.design.block_words.empty()) {
    std::string b;
    for (const auto& w : r.design.block_words) b += (b.empty() ? "" : ", ") + w;
    design += "; confounded with blocks: " + Escape(b);
  }
  row("design", design);
  h << "</table>\n";
  if (!r.scenario_text.empty()) {
    h << "<details><summary>Scenario file</summary><pre>" << Escape(r.scenario_text) << "</pre></details>\n";
  }
  h << "<h3>Run sheet</h3>\n<table><tr><th>run</th><th>std order</th><th>run order</th><th>block</th>";
  for (const auto& f : r.design.factors) {
    h << "<th class=\"text\">" << Escape(f.name) << (f.unit.empty() ? "" : " [" + Escape(f.unit) + "]") << "</th>";
  }
  h << "</tr>\n";
  for (const auto& run : r.design.runs) {
    h << "<tr>" << Cell(std::to_string(run.run)) << Cell(std::to_string(run.std_order)) << Cell(std::to_string(run.order))
      << Cell(std::to_string(run.block));
    for (const auto& l : run.levels) h << Cell(Escape(l.label), "text");
    h << "</tr>\n";
  }
  h << "</table></section>\n";
}

// The src of a figure's <img>: its PNG beside the page, or the PNG itself as a data: URI.
std::string FigureSource(const fs::path& figures_dir, const ReportFigure& f, bool embed) {
  if (!embed) return "figures/" + Escape(f.name) + ".png";
  const fs::path png = figures_dir / (f.name + ".png");
  std::ifstream in(png, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (!in || bytes.str().empty()) {
    throw std::runtime_error("Cannot read the figure '" + png.string() + "' gnuplot drew, to embed it in the report.");
  }
  return "data:image/png;base64," + Base64Encode(bytes.str());
}

void FiguresSection(std::ostringstream& h, const std::vector<ReportFigure>& figures, const fs::path& figures_dir,
                    bool embed) {
  h << "<section id=\"figures\"><h2>Figures</h2>\n";
  bool any_missing = false;
  for (const auto& f : figures) any_missing = any_missing || !f.drawn;
  if (any_missing) {
    h << "<div class=\"missing\"><p>Figures not drawn:</p><ul>\n";
    for (const auto& f : figures) {
      if (!f.drawn) h << "<li><b>" << Escape(f.name) << ".png</b> (" << Escape(f.title) << "): " << Escape(f.missing) << "</li>\n";
    }
    h << "</ul></div>\n";
  }
  int number = 0;
  for (const auto& f : figures) {
    if (!f.drawn) continue;
    ++number;
    h << "<figure id=\"fig-" << Escape(f.name) << "\"><img src=\"" << FigureSource(figures_dir, f, embed) << "\" alt=\""
      << Escape(f.alt) << "\"><figcaption><b>Figure " << number << ". " << Escape(f.title) << ".</b> "
      << Escape(f.caption) << "</figcaption></figure>\n";
  }
  h << "</section>\n";
}

void AnovaSection(std::ostringstream& h, const doe::CampaignResults& r, double alpha) {
  h << "<section id=\"anova\"><h2>ANOVA of campaign 0</h2>\n";
  if (r.anova.empty()) {
    h << "<p>No campaign has all its flights in this file, so no ANOVA was computed (a shard of a larger run: "
         "merge the shards first).</p></section>\n";
    return;
  }
  const doe::CampaignAnova& a = r.anova.front();
  const std::string sstype = SumOfSquaresLabel(r);
  h << "<p class=\"note\">Campaign " << a.campaign << ": " << (sstype.empty() ? "" : sstype + " ")
    << "ANOVA of each response over the "
    << r.design.runs.size() << " runs with the " << Escape(r.anova_model.empty() ? "2way" : r.anova_model)
    << " model. Rows with p &lt; " << Num(alpha) << " are marked (*).</p>\n<div class=\"grid\">\n";
  for (const auto& resp : a.responses) {
    h << "<div><h3>" << Escape(resp.response) << "</h3>\n";
    if (!resp.ok) {
      h << "<p class=\"note\">not analysed: " << Escape(resp.error) << "</p></div>\n";
      continue;
    }
    h << "<table><tr><th class=\"text\">source</th><th>df</th><th>SS</th><th>MS</th><th>F</th><th>p</th></tr>\n";
    for (const auto& s : resp.sources) {
      const bool sig = s.p < alpha;
      h << (sig ? "<tr class=\"sig\">" : "<tr>") << Cell(Escape(s.name) + (sig ? " *" : ""), "text") << Cell(Num(s.df))
        << Cell(Num(s.ss)) << Cell(Num(s.ms)) << Cell(Num(s.f, 3)) << Cell(Num(s.p, 3)) << "</tr>\n";
    }
    h << "<tr>" << Cell("error", "text") << Cell(Num(resp.residual.df)) << Cell(Num(resp.residual.ss))
      << Cell(Num(resp.residual.ms)) << Cell("") << Cell("") << "</tr>\n</table></div>\n";
  }
  h << "</div></section>\n";
}

void RejectionSection(std::ostringstream& h, const doe::CampaignResults& r, double alpha) {
  h << "<section id=\"rejection\"><h2>Rejection rates over the campaigns</h2>\n";
  if (r.anova.size() < 2) {
    h << "<p>" << r.anova.size()
      << " analysed campaign(s): rejection rates need two or more Monte Carlo campaigns (vodoe run --campaigns N).</p>"
         "</section>\n";
    return;
  }
  RejectionTable t = RejectionRates(r, alpha);
  AddNullSourceChecks(r, t);
  h << "<p class=\"note\">Share of the " << r.anova.size() << " campaigns in which the source was significant (p &lt; "
    << Num(alpha) << "), with its 95 % Wilson interval. Green: the true coefficients depend on the source, so the "
       "share is the empirical power, against an effect that makes up η² of the true values' variation; red: they "
       "do not, so it is the empirical type-I error (expected near α); "
       "white: the truth is not known for this response.</p>\n<table><tr><th class=\"text\">response</th>";
  for (const auto& s : t.sources) h << "<th>" << Escape(s) << "</th>";
  h << "</tr>\n";
  for (std::size_t i = 0; i < t.responses.size(); ++i) {
    h << "<tr>" << Cell(Escape(t.responses[i]), "text");
    for (std::size_t s = 0; s < t.sources.size(); ++s) {
      const RejectionRate& c = t.At(i, s);
      const std::string cls =
          c.truth == TruthEffect::kActive ? "power" : (c.truth == TruthEffect::kNull ? "typeI" : "");
      std::string text = c.rejected.trials == 0
                             ? "n/a"
                             : Num(c.rejected.rate, 3) + "<br><small>[" + Num(c.rejected.low, 2) + ", " +
                                   Num(c.rejected.high, 2) + "]</small>";
      if (c.truth == TruthEffect::kActive) text += "<br><small>truth η² " + Num(100.0 * c.truth_share, 2) + " %</small>";
      if (c.not_analysed > 0) text += "<br><small>" + std::to_string(c.not_analysed) + " not analysed</small>";
      if (c.null_check.computed && c.null_check.flagged) {
        text += "<br><small><b>" + Escape(doe::NullSourceCauseName(c.null_check.cause)) + "</b></small>";
      }
      h << Cell(text, cls);
    }
    h << "</tr>\n";
  }
  h << "</table>\n";
  // What a rejection of a flagged null source means, one sentence each.
  std::string flagged;
  for (const RejectionRate& c : t.cells) {
    if (c.null_check.computed && c.null_check.flagged) flagged += "<li>" + Escape(c.null_check.explanation) + "</li>\n";
  }
  if (!flagged.empty()) {
    h << "<p class=\"note\">Null sources whose type-I error's interval excludes α, and why: <i>test miscalibrated</i> "
         "when the F test also rejects off α on cell-centred data (each cell keeps its spread, loses its mean); "
         "<i>estimator artefact</i> when the fitted cell means differ along the source although the true ones do "
         "not.</p>\n<ul class=\"flags\">\n"
      << flagged << "</ul>\n";
  }
  h << "</section>\n";
}

void BiasSection(std::ostringstream& h, const doe::CampaignResults& r) {
  h << "<section id=\"bias\"><h2>Noise-term fits against the truth</h2>\n";
  const std::vector<BiasSummary> bias = NoiseTermBias(r);
  bool any = false;
  for (const auto& b : bias) any = any || !b.relative_errors.empty();
  if (!any) {
    h << "<p>No completed flight has a known, positive true coefficient: the truth is known only when the "
         "scenario's VO error is the noise model alone.</p></section>\n";
    return;
  }
  h << "<p class=\"note\">Relative error e = fit/truth − 1 of each fitted term over the completed flights whose truth "
       "is known and positive (excluded: the other flights).</p>\n<table><tr><th class=\"text\">term</th>"
       "<th class=\"text\">axis</th><th>flights</th><th>excluded</th><th>mean e</th><th>sd e</th><th>median e</th>"
       "<th>RMSE</th></tr>\n";
  for (const auto& b : bias) {
    h << "<tr>" << Cell(Escape(b.term), "text") << Cell(doe::kAxisNames[static_cast<std::size_t>(b.axis)], "text")
      << Cell(std::to_string(b.relative_errors.size())) << Cell(std::to_string(b.excluded)) << Cell(Num(b.mean))
      << Cell(Num(b.sd)) << Cell(Num(b.median)) << Cell(Num(b.rmse)) << "</tr>\n";
  }
  h << "</table></section>\n";
}

void CharacteristicsSection(std::ostringstream& h, const doe::CampaignResults& r) {
  h << "<section id=\"characteristics\"><h2>Identified models</h2>\n";
  std::vector<double> dsigma, g1, g2, g3, emax, order;
  for (const auto& f : r.flights) {
    if (!f.ident.ok) continue;
    dsigma.push_back(f.ident.dsigma_B);
    g1.push_back(f.ident.sigma_G_max[0]);
    g2.push_back(f.ident.sigma_G_max[1]);
    g3.push_back(f.ident.sigma_G_max[2]);
    emax.push_back(f.ident.e_max);
    order.push_back(f.ident.order);
  }
  if (dsigma.empty()) {
    h << "<p>No flight has an identified model.</p></section>\n";
    return;
  }
  h << "<p class=\"note\">Over the " << dsigma.size() << " flights with an identified PO-MOESP innovation model.</p>\n"
    << "<table><tr><th class=\"text\">characteristic</th><th>mean</th><th>sd</th><th>median</th><th>min</th>"
       "<th>max</th></tr>\n";
  auto row = [&h](const std::string& name, const std::vector<double>& v) {
    const Moments m = SummarizeValues(v);
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    h << "<tr>" << Cell(Escape(name), "text") << Cell(Num(m.mean)) << Cell(Num(m.sd)) << Cell(Num(m.median))
      << Cell(Num(*lo)) << Cell(Num(*hi)) << "</tr>\n";
  };
  row("model order", order);
  row("dsigma_B", dsigma);
  row("sigma_G1_max", g1);
  row("sigma_G2_max", g2);
  row("sigma_G3_max", g3);
  row("e_max [m]", emax);
  h << "</table></section>\n";
}

// Logged flights (`vodoe analyze`): the ATE statistics and RPE per flight, and the ingest notes.
void TrajectorySection(std::ostringstream& h, const doe::CampaignResults& r) {
  std::vector<const doe::FlightResult*> logged;
  for (const auto& f : r.flights) {
    if (f.trajectory.computed || !f.notes.empty()) logged.push_back(&f);
  }
  if (logged.empty()) return;  // a simulated campaign: no trajectory error
  h << "<section id=\"trajectory\"><h2>Trajectory error of the logged flights</h2>\n"
    << "<p class=\"note\">ATE: ‖VO − MOCAP‖ after the manifest's alignment, in m, with evo's APE statistics "
       "(std with ddof = 0). RPE: over sub-trajectories of length L along the MOCAP path, as "
       "rpg_trajectory_evaluation computes it: mean translation error (m and % of L) and mean rotation error (deg), "
       "with the number of sub-trajectories. Rotation APE: evo's angle of (R_a R_vo)ᵀ R_mocap per pair, in deg. "
       "Sim(3) scale: the scale of a similarity alignment on the same pairs (evo's scale correction; < 1: the VO "
       "overestimates distances). Interpolated: the share of the analysed series lying between VO samples "
       "(resampling across missing frames).</p>\n"
    << "<table><tr><th class=\"text\">flight</th><th>pairs</th><th>ATE rmse</th><th>mean</th><th>median</th><th>std</th>"
       "<th>max</th><th>rot APE rmse [deg]</th><th>rot mean</th><th>rot max</th><th>Sim(3) scale</th>"
       "<th>interpolated</th><th class=\"text\">RPE L [m]: trans [m], [%], rot [deg] (n)</th></tr>\n";
  for (const doe::FlightResult* f : logged) {
    const estimation::ErrorStatistics& a = f->trajectory.ate;
    std::string rpe;
    for (const estimation::RelativeError& e : f->trajectory.rpe) {
      rpe += (rpe.empty() ? "" : "; ") + Num(e.length, 3) + ": " + Num(e.translation.mean) + ", " +
             Num(e.translation_percent.mean, 3) + ", " + Num(e.rotation_deg.mean, 3) + " (" +
             std::to_string(e.translation.count) + ")";
    }
    h << "<tr>" << Cell(Escape(doe::FlightName(*f)), "text") << Cell(std::to_string(a.count)) << Cell(Num(a.rmse))
      << Cell(Num(a.mean)) << Cell(Num(a.median)) << Cell(Num(a.std)) << Cell(Num(a.max));
    const estimation::ErrorStatistics& rot = f->trajectory.rotation_deg;
    if (rot.count > 0) {
      h << Cell(Num(rot.rmse)) << Cell(Num(rot.mean)) << Cell(Num(rot.max));
    } else {
      h << Cell("—") << Cell("—") << Cell("—");
    }
    h << Cell(std::isfinite(f->trajectory.sim3_scale) ? Num(f->trajectory.sim3_scale, 6) : "—")
      << Cell(Num(100.0 * f->trajectory.interpolated_fraction, 3) + " %")
      << Cell(rpe.empty() ? "—" : Escape(rpe), "text") << "</tr>\n";
  }
  h << "</table>\n";
  bool any = false;
  for (const doe::FlightResult* f : logged) {
    if (f->notes.empty()) continue;
    if (!any) h << "<h3>Ingest notes</h3>\n<ul>\n";
    any = true;
    std::istringstream lines(f->notes);
    std::string line;
    while (std::getline(lines, line)) h << "<li>" << Escape(doe::FlightName(*f) + ": " + line) << "</li>\n";
  }
  if (any) h << "</ul>\n";
  h << "</section>\n";
}

void FailuresSection(std::ostringstream& h, const doe::CampaignResults& r) {
  h << "<section id=\"failures\"><h2>Failed flights</h2>\n";
  std::vector<const doe::FlightResult*> failed;
  for (const auto& f : r.flights) {
    if (!(FlightCompleted(f) || FlightLogged(f)) || !f.ident.ok) failed.push_back(&f);
  }
  const bool logged = IsLoggedCampaign(r);
  if (failed.empty()) {
    h << "<p>All " << r.flights.size() << (logged ? " logged flights were analysed" : " flights completed")
      << " and were identified.</p></section>\n";
    return;
  }
  h << "<p class=\"note\">" << failed.size() << " of " << r.flights.size()
    << (logged ? " logged flights: their identification failed." : " flights did not complete or their identification failed.")
    << "</p>\n<table><tr><th>campaign</th><th>run</th>"
       "<th>design point</th><th class=\"text\">status</th><th>duration [s]</th><th class=\"text\">identification</th>"
       "</tr>\n";
  for (std::size_t i = 0; i < failed.size() && i < kMaxFailedRows; ++i) {
    const doe::FlightResult& f = *failed[i];
    h << "<tr>" << Cell(std::to_string(f.campaign)) << Cell(std::to_string(f.run))
      << Cell(std::to_string(f.design_point)) << Cell(Escape(f.status), "text") << Cell(Num(f.duration))
      << Cell(f.ident.ok ? "ok" : Escape(f.ident.error.empty() ? "failed" : f.ident.error), "text") << "</tr>\n";
  }
  h << "</table>\n";
  if (failed.size() > kMaxFailedRows) {
    h << "<p class=\"note\">… and " << failed.size() - kMaxFailedRows << " more (the results file lists them all).</p>\n";
  }
  h << "</section>\n";
}

}  // namespace

ReportFiles WriteReportFiles(const doe::CampaignResults& results, const std::string& out_dir,
                             const ReportOptions& options) {
  if (!(options.alpha > 0.0 && options.alpha < 1.0)) {
    throw std::invalid_argument("The report's significance level alpha must lie in (0, 1), not " +
                                std::to_string(options.alpha) + ".");
  }
  const fs::path dir = out_dir.empty() ? fs::path(".") : fs::path(out_dir);
  // Self-contained, the figures are drawn in a private temporary directory and embedded.
  std::unique_ptr<GnuplotWorkspace> scratch;
  if (options.self_contained) scratch = std::make_unique<GnuplotWorkspace>();
  const fs::path figures_dir = options.self_contained ? scratch->Dir() : dir / "figures";
  std::error_code ec;
  fs::create_directories(options.self_contained ? dir : figures_dir, ec);
  if (ec || !fs::is_directory(figures_dir) || !fs::is_directory(dir)) {
    throw std::runtime_error("Cannot create the report directory '" + (options.self_contained ? dir : figures_dir).string() + "': " +
                             (ec ? ec.message() : std::string("not a directory")) +
                             "; choose a directory you can write (--out).");
  }
  std::vector<ReportFigure> figures = DrawReportFigures(results, figures_dir.string(), options.gnuplot, options.alpha);
  for (ReportFigure& f : DrawTrajectoryFigures(options.trajectories, figures_dir.string(), options.gnuplot)) {
    figures.push_back(std::move(f));
  }

  const std::string title =
      options.title.empty() ? "vodoe campaign: " + (results.scenario_name.empty() ? std::string("(unnamed)")
                                                                                   : results.scenario_name)
                            : options.title;
  const bool logged_campaign = IsLoggedCampaign(results);
  const bool no_design = logged_campaign && HasNoDesign(results);
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" << Escape(title)
    << "</title>\n<style>" << kStyle << "</style>\n</head>\n<body>\n<h1>" << Escape(title) << "</h1>\n"
    << "<p class=\"meta\">"
    << (logged_campaign
            ? "Report of a vodoe logged campaign (vodoe analyze): " + std::to_string(results.flights.size()) +
                  " logged flight" + (results.flights.size() == 1 ? "" : "s") +
                  (no_design ? ", trials of one condition without a design (no ANOVA)"
                             : ", one campaign of " + std::to_string(results.design.runs.size()) + " runs")
            : "Report of a vodoe campaign run: " + std::to_string(results.flights.size()) + " simulated flights, " +
                  std::to_string(results.campaigns) + " Monte Carlo campaign(s) of " +
                  std::to_string(results.design.runs.size()) + " runs")
    << "; written by vodoe " << Escape(results.vodoe_version.empty() ? "" : results.vodoe_version) << ".</p>\n"
    << "<nav><a href=\"#scenario\">scenario</a><a href=\"#figures\">figures</a>"
    << (no_design ? "" : "<a href=\"#anova\">ANOVA</a>")
    << "<a href=\"#rejection\">rejection rates</a><a href=\"#bias\">fits vs truth</a>"
       "<a href=\"#characteristics\">identified models</a><a href=\"#transforms\">transforms</a><a href=\"#ident-truth\">models vs truth</a>"
       "<a href=\"#model-building\">model building</a><a href=\"#interpolation\">interpolation</a>"
       "<a href=\"#predictor-cv\">predictor CV</a>"
       "<a href=\"#failures\">failed flights</a></nav>\n";
  ProvenanceSection(h, results);
  FiguresSection(h, figures, figures_dir, options.self_contained);
  if (!no_design) AnovaSection(h, results, options.alpha);
  RejectionSection(h, results, options.alpha);
  BiasSection(h, results);
  CharacteristicsSection(h, results);
  TrajectorySection(h, results);
  h << PooledTrialsSection(results);
  h << TransformSection(results, options.alpha);
  h << IdentificationTruthSection(results);
  h << NoiseModelChecksSection(results, options.alpha);
  h << ModelBuildingSection(results);
  h << InterpolationSection(results);
  h << PredictorCrossValidationSection(results, 4, options.threads);
  FailuresSection(h, results);
  h << "</body>\n</html>\n";

  ReportFiles files;
  files.html = (dir / "report.html").string();
  WriteFileAtomically((dir / "report.html").string(), h.str(), "the report");
  for (const auto& f : figures) {
    if (f.drawn) {
      files.figures.push_back(options.self_contained ? files.html + "#fig-" + f.name
                                                     : (figures_dir / (f.name + ".png")).string());
    } else {
      files.missing_figures.push_back(f.name + ": " + f.missing);
    }
  }
  return files;
}

std::string WriteReport(const doe::CampaignResults& results, const std::string& out_dir,
                        const ReportOptions& options) {
  return WriteReportFiles(results, out_dir, options).html;
}

}  // namespace vodoe::results
