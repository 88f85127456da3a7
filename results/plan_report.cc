#include "results/plan_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "results/atomic_file.h"
#include "results/gnuplot_figure.h"
#include "results/html_text.h"
#include "results/plan_variant_pilots.h"

namespace vodoe::results {
namespace {

namespace fs = std::filesystem;

std::string Num(double v, int digits = 3) {
  if (!std::isfinite(v)) return "–";
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}


std::string Colour(std::size_t i) {
  static const char* const kColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b",
                                         "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
  return std::string("\"") + kColours[i % std::size(kColours)] + "\"";
}

// The figure; returns why it was not drawn ("" when drawn).
std::string DrawPowerCost(const doe::PlanStudy& plan, const std::string& png, const std::string& gnuplot) {
  if (gnuplot.empty()) return "no gnuplot was given";
  std::vector<std::string> series;
  for (const doe::PlanCandidateResult& c : plan.candidates) {
    for (const doe::PlanSourceResult& s : c.sources) {
      const std::string key = s.response + ": " + s.source;
      if (s.named && std::find(series.begin(), series.end(), key) == series.end()) series.push_back(key);
    }
  }
  if (series.empty()) return "no named source was analysed";
  std::vector<std::size_t> order(plan.candidates.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return plan.candidates[a].flight_minutes < plan.candidates[b].flight_minutes;
  });
  double max_minutes = 0.0;
  for (const doe::PlanCandidateResult& c : plan.candidates) max_minutes = std::max(max_minutes, c.flight_minutes);
  // Candidates of (nearly) the same cost — 2 replicates and 2× the laps — are drawn a little
  // apart, and their labels at alternating heights, so that neither hides the other.
  std::vector<double> x(plan.candidates.size());
  double previous = -1e300;
  for (std::size_t i : order) {
    const double step = 0.025 * max_minutes;
    x[i] = std::max(plan.candidates[i].flight_minutes, previous + step);
    previous = x[i];
  }
  const GnuplotWorkspace ws;
  std::ostringstream data, labels;
  for (const std::string& key : series) {
    data << "# " << key << "\n";
    for (std::size_t i : order) {
      const doe::PlanCandidateResult& c = plan.candidates[i];
      for (const doe::PlanSourceResult& s : c.sources) {
        if (s.response + ": " + s.source != key) continue;
        data << GnuplotNumber(x[i]) << " " << GnuplotNumber(s.mc_power) << " " << GnuplotNumber(s.mc_low) << " " << GnuplotNumber(s.mc_high) << " "
             << GnuplotNumber(s.analytic_power) << "\n";
      }
    }
    data << "\n\n";
  }
  for (std::size_t k = 0; k < order.size(); ++k) {
    const std::size_t i = order[k];
    labels << GnuplotNumber(x[i]) << (k % 2 ? " -0.09 " : " -0.03 ") << GnuplotString(plan.candidates[i].name) << "\n";
  }
  const std::string file = ws.WriteFile("power_cost.dat", data.str());
  const std::string label_file = ws.WriteFile("labels.dat", labels.str());
  std::ostringstream gp;
  gp << "set terminal pngcairo noenhanced size 1100,620 font \"DejaVu Sans,10\"\nset output "
     << GnuplotString(PartialPath(png)) << "\nset encoding utf8\nset grid\nset xlabel \"flight minutes per campaign\"\n"
     << "set ylabel \"Monte Carlo power (filled, Wilson interval; open: analytic)\"\nset yrange [-0.16:1.05]\nset xrange [0:" << GnuplotNumber(max_minutes * 1.15 + 0.1)
     << "]\nset key outside right top vertical font \",9\"\n"
     << "set arrow 1 from graph 0, first " << plan.target << " to graph 1, first " << plan.target
     << " nohead dashtype 2 lc rgb \"gray30\"\nset title " << GnuplotString("Power against cost, target " + Num(plan.target))
     << "\nplot ";
  for (std::size_t i = 0; i < series.size(); ++i) {
    gp << (i ? ", " : "") << GnuplotString(file) << " index " << i << " using 1:2:3:4 with yerrorbars pt 7 ps 1.0 lw 1.5 lc rgb "
       << Colour(i) << " title " << GnuplotString(series[i]) << ", " << GnuplotString(file) << " index " << i
       << " using 1:5 with points pt 6 ps 1.2 lc rgb " << Colour(i) << " notitle";
  }
  gp << ", " << GnuplotString(label_file) << " using 1:2:3 with labels rotate by 20 left font \",8\" notitle\n";
  const GnuplotRun run = RunGnuplot(gnuplot, ws, "plan_power_cost", gp.str(), png);
  return run.ok ? "" : run.error;
}

std::string DrawSearchFront(const doe::DesignSearch& s, const std::string& png, const std::string& gnuplot);
void SearchSections(std::ostream& h, const doe::DesignSearch& s, const std::string& missing);

constexpr const char* kStyle = R"css(
body { font-family: "DejaVu Sans", Helvetica, Arial, sans-serif; margin: 2em auto; max-width: 1300px;
       padding: 0 1.5em; color: #222; line-height: 1.45; }
h2 { border-bottom: 2px solid #1f77b4; padding-bottom: 0.15em; margin-top: 2em; }
table { border-collapse: collapse; margin: 0.5em 0 1em; font-size: 0.9em; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.55em; text-align: right; }
th { background: #eef3f8; }
td.text, th.text { text-align: left; }
tr.chosen td { background: #e3f1e3; font-weight: bold; }
p.verdict { font-size: 1.15em; background: #fff3cd; padding: 0.6em; }
.missing { color: #a00; }
p.flag { background: #fdecea; padding: 0.3em 0.6em; font-size: 0.9em; }
img { max-width: 100%; border: 1px solid #ddd; }
)css";


// The augmentation's figure; returns why it was not drawn ("" when drawn).
std::string DrawAugmentAssurance(const doe::Augmentation& a, const std::string& png, const std::string& gnuplot) {
  if (gnuplot.empty()) return "no gnuplot was given";
  std::ostringstream valid, liberal, chosen, fresh;
  double max_cost = 0.0;
  std::size_t points = 0;
  for (std::size_t i = 0; i < a.candidates.size(); ++i) {
    const doe::AugmentCandidate& c = a.candidates[i];
    if (!std::isfinite(c.assurance)) continue;
    ++points;
    // Valid candidates at a new level are drawn apart: their assurance rests on the linearity assumption.
    std::ostringstream& file = !c.valid ? liberal : c.level_set >= 0 ? fresh : valid;
    file << GnuplotNumber(c.cost) << " " << GnuplotNumber(c.assurance) << " " << GnuplotNumber(c.power_p10) << "\n";
    if (static_cast<int>(i) == (a.chosen >= 0 ? a.chosen : a.best)) {
      chosen << GnuplotNumber(c.cost) << " " << GnuplotNumber(c.assurance) << "\n";
    }
    max_cost = std::max(max_cost, c.cost);
  }
  if (points == 0) return "no candidate could be analysed";
  const GnuplotWorkspace ws;
  // gnuplot refuses to plot an empty file: a point off the axes stands in for an empty set.
  const auto body = [](const std::ostringstream& s) { return s.str().empty() ? std::string("-1 -1 -1\n") : s.str(); };
  const std::string valid_file = ws.WriteFile("valid.dat", body(valid));
  const std::string liberal_file = ws.WriteFile("liberal.dat", body(liberal));
  const std::string chosen_file = ws.WriteFile("chosen.dat", chosen.str().empty() ? std::string("-1 -1\n") : chosen.str());
  const std::string fresh_file = ws.WriteFile("new_level.dat", body(fresh));
  std::ostringstream gp;
  gp << "set terminal pngcairo noenhanced size 1100,620 font \"DejaVu Sans,10\"\nset output " << GnuplotString(PartialPath(png))
     << "\nset encoding utf8\nset grid\nset xlabel \"cost of the added flights (flight minutes unless the scenario sets a cost)\"\n"
     << "set ylabel \"assurance: P(every named source significant), pilot + added\"\nset yrange [0:1.3]\nset xrange [0:"
     << GnuplotNumber(max_cost * 1.05 + 0.1) << "]\nset key inside left top vertical font \",9\" box opaque\n"
     << "set arrow 1 from graph 0, first " << a.target << " to graph 1, first " << a.target
     << " nohead dashtype 2 lc rgb \"gray30\"\nset title " << GnuplotString("Augmenting the pilot: assurance against cost, target " + Num(a.target))
     << "\nplot " << GnuplotString(valid_file) << " using 1:2 with points pt 7 ps 0.8 lc rgb " << Colour(0)
     << " title \"valid tests: assurance\", " << GnuplotString(valid_file) << " using 1:3 with points pt 1 ps 0.6 lc rgb "
     << Colour(0) << " title \"valid tests: 10th percentile of the draws' power\", " << GnuplotString(liberal_file)
     << " using 1:2 with points pt 6 ps 0.7 lc rgb \"gray60\" title \"liberal test (size > 1.5 alpha): not recommended\", ";
  if (!a.level_sets.empty()) {
    gp << GnuplotString(fresh_file) << " using 1:2 with points pt 9 ps 1.0 lc rgb " << Colour(1)
       << " title \"at a new level: assurance (assumes the pilot's line, see the note)\", ";
  }
  gp << GnuplotString(chosen_file) << " using 1:2 with points pt 4 ps 2.4 lw 2 lc rgb " << Colour(2) << " title " << (a.chosen >= 0 ? "\"recommended\"" : "\"best, short of the target\"") << "\n";
  const GnuplotRun run = RunGnuplot(gnuplot, ws, "plan_augment_assurance", gp.str(), png);
  return run.ok ? "" : run.error;
}
}  // namespace

std::string WritePlanReport(const doe::PlanStudy& plan, const std::string& out_dir, const std::string& gnuplot) {
  const fs::path dir(out_dir);
  std::error_code ec;
  fs::create_directories(dir / "figures", ec);
  if (ec) throw std::runtime_error("Cannot create '" + (dir / "figures").string() + "' (" + ec.message() + ").");
  const std::string png = (dir / "figures" / "plan_power_cost.png").string();
  const std::string missing = DrawPowerCost(plan, png, gnuplot);

  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>vodoe plan: " << HtmlEscape(plan.scenario)
    << "</title><style>" << kStyle << "</style></head><body>\n<h1>vodoe plan: " << HtmlEscape(plan.scenario) << "</h1>\n"
    << "<p class=\"verdict\">" << HtmlEscape(plan.verdict) << "</p>\n<p>" << plan.candidates.size() << " candidates, "
    << plan.campaigns << " Monte Carlo campaigns each (" << plan.flights_flown << " distinct flights simulated), F tests at "
    << "alpha " << Num(plan.alpha) << ", target power " << Num(plan.target)
    << ". Candidates that differ only in their replicates per cell share their flights.</p>\n"
    << "<h2>Candidates</h2>\n<table><tr><th class=\"text\">candidate</th><th>flights</th><th>flight minutes</th>"
    << "<th>replicates</th><th class=\"text\">ANOVA model</th><th class=\"text\">weakest named source</th><th>its power</th>"
    << "<th class=\"text\">reaches the target</th><th>P(≥ 1 null source significant)</th></tr>\n";
  for (std::size_t i = 0; i < plan.candidates.size(); ++i) {
    const doe::PlanCandidateResult& c = plan.candidates[i];
    h << "<tr" << (static_cast<int>(i) == plan.chosen ? " class=\"chosen\"" : "") << "><td class=\"text\">" << HtmlEscape(c.name)
      << "</td><td>" << c.flights << "</td><td>" << Num(c.flight_minutes) << "</td><td>" << c.replicates
      << "</td><td class=\"text\">" << c.anova_model << "</td><td class=\"text\">" << HtmlEscape(c.worst_source) << "</td><td>"
      << Num(c.worst_power) << "</td><td class=\"text\">" << (c.reaches_target ? "yes" : "no") << "</td><td>"
      << Num(c.any_null_rate, 2) << " [" << Num(c.any_null_low, 2) << ", " << Num(c.any_null_high, 2) << "]</td></tr>\n";
  }
  h << "</table>\n";
  // No candidate reaches the target: the design search's cheapest design that does, right under
  // the candidates, as the verdict says.
  if (plan.search) {
    const std::string search_png = (dir / "figures" / "plan_search_front.png").string();
    h << "<h2>The cheapest design the search found</h2>\n<p class=\"verdict\">" << HtmlEscape(plan.search->verdict)
      << "</p>\n<p>No listed candidate reaches the target, so the design search (<code>vodoe plan --search</code>, its "
         "settings from <code>studies.plan.search</code>) ran on the scenario's factors and flight settings with the same "
         "responses, sources and target.</p>\n";
    SearchSections(h, *plan.search, DrawSearchFront(*plan.search, search_png, gnuplot));
  } else if (!plan.search_error.empty()) {
    h << "<h2>The design search</h2>\n<p class=\"missing\">No listed candidate reaches the target and the design search "
         "could not run: "
      << HtmlEscape(plan.search_error) << "</p>\n";
  }
  h << "<h2>Power against cost</h2>\n";
  if (missing.empty()) {
    h << "<img src=\"figures/plan_power_cost.png\" alt=\"power against flight minutes\">\n";
  } else {
    h << "<p class=\"missing\">Not drawn: " << HtmlEscape(missing) << ".</p>\n";
  }
  h << "<p>Filled points with Wilson 95 % bars: the Monte Carlo power of each named source; open circles: the analytic "
       "(noncentral F) power from the candidate's own flights; dashed: the target.</p>\n"
    << "<p>Null sources (no effect in the generator's truth): their Monte Carlo rejection rate is the type-I error. A rate "
       "whose Wilson interval excludes alpha is flagged with its cause: <i>test miscalibrated</i> when the F test also "
       "rejects too often (or too rarely) on cell-centred data, where every cell keeps its spread and loses its mean; "
       "<i>estimator artefact</i> when the fitted cell means differ along the source although the true ones do not "
       "(the artefact z: that contrast over its standard error) — a valid test then finds a difference of the estimator, "
       "not an effect on the VO noise. "
    << HtmlEscape(doe::ArtefactCause()) << "</p>\n";
  for (const doe::PlanCandidateResult& c : plan.candidates) {
    h << "<h2>" << HtmlEscape(c.name) << "</h2>\n<table><tr><th class=\"text\">response</th><th class=\"text\">source</th>"
      << "<th class=\"text\">role</th><th class=\"text\">true effect</th><th>MC power</th><th>± se</th><th>analytic</th>"
      << "<th>analytic (true means)</th><th>campaigns</th><th>cell-centred rate</th><th>artefact z</th>"
      << "<th class=\"text\">what a rejection means</th></tr>\n";
    for (const doe::PlanSourceResult& s : c.sources) {
      h << "<tr><td class=\"text\">" << HtmlEscape(s.response) << "</td><td class=\"text\">" << HtmlEscape(s.source)
        << "</td><td class=\"text\">" << (s.named ? "named: power" : "null: type-I error") << "</td><td class=\"text\">"
        << doe::TrueEffectName(s.truth) << "</td><td>" << Num(s.mc_power) << "</td><td>" << Num(s.mc_se, 2) << "</td><td>"
        << Num(s.analytic_power) << "</td><td>" << Num(s.analytic_power_true) << "</td><td>" << s.analysed << "</td>";
      const doe::NullSourceCheck& n = s.null_check;
      if (n.computed) {
        h << "<td>" << Num(n.calibration, 2) << "</td><td>" << Num(n.artefact.z, 2) << "</td><td class=\"text\">"
          << (n.flagged ? "<b>" + HtmlEscape(doe::NullSourceCauseName(n.cause)) + "</b>" : std::string("nominal")) << "</td>";
      } else {
        h << "<td></td><td></td><td></td>";
      }
      h << "</tr>\n";
    }
    h << "</table>\n";
    for (const doe::PlanSourceResult& s : c.sources) {
      if (s.null_check.computed && s.null_check.flagged) h << "<p class=\"flag\">" << HtmlEscape(s.null_check.explanation) << "</p>\n";
    }
    if (!c.terms.empty()) {
      h << "<table><tr><th class=\"text\">fitted term</th><th>flights</th><th>bias</th><th>RMSE</th><th>rel. bias</th>"
           "<th>rel. RMSE</th></tr>\n";
      for (const doe::PlanTermResult& t : c.terms) {
        h << "<tr><td class=\"text\">" << HtmlEscape(t.response) << "</td><td>" << t.flights << "</td><td>" << Num(t.bias)
          << "</td><td>" << Num(t.rmse) << "</td><td>" << Num(t.rel_bias) << "</td><td>" << Num(t.rel_rmse) << "</td></tr>\n";
      }
      h << "</table>\n";
    }
  }
  h << "</body></html>\n";
  const fs::path html = dir / "report.html";
  WriteFileAtomically(html.string(), h.str(), "the report");
  return html.string();
}

// ---- the design search's page (vodoe plan --search)

namespace {

// The search figure: analytic joint power (product and minimum bounds) of the Pareto front against
// the cost, and every finalist's Monte Carlo joint power with its Wilson bar; only the finalists are
// labelled, numbered in the figure and named in the table under it, so no label covers a point.
std::string DrawSearchFront(const doe::DesignSearch& s, const std::string& png, const std::string& gnuplot) {
  if (gnuplot.empty()) return "no gnuplot was given";
  if (s.front.empty()) return "the search screened no design";
  const GnuplotWorkspace ws;
  std::ostringstream front, finalists, labels;
  double max_cost = 0.0;
  for (const doe::SearchDesign& d : s.front) {
    front << GnuplotNumber(d.cost) << " " << GnuplotNumber(d.joint_low) << " " << GnuplotNumber(d.joint_high) << "\n";
    max_cost = std::max(max_cost, d.cost);
  }
  for (std::size_t i = 0; i < s.finalists.size(); ++i) {
    const doe::SearchVerification& v = s.finalists[i];
    finalists << GnuplotNumber(v.design.cost) << " " << GnuplotNumber(v.joint_rate) << " " << GnuplotNumber(v.joint_low) << " " << GnuplotNumber(v.joint_high) << " "
              << (static_cast<int>(i) == s.chosen ? 1 : 0) << "\n";
    // Numbers above the bar's top, alternately a little higher, so neighbours do not collide.
    labels << GnuplotNumber(v.design.cost) << " " << GnuplotNumber(std::min(1.0, v.joint_high) + (i % 2 ? 0.075 : 0.035)) << " \"" << (i + 1)
           << "\"\n";
    max_cost = std::max(max_cost, v.design.cost);
  }
  const std::string front_file = ws.WriteFile("front.dat", front.str());
  const std::string finalist_file = ws.WriteFile("finalists.dat", finalists.str());
  const std::string label_file = ws.WriteFile("labels.dat", labels.str());
  std::ostringstream gp;
  gp << "set terminal pngcairo noenhanced size 1100,620 font \"DejaVu Sans,10\"\nset output " << GnuplotString(PartialPath(png))
     << "\nset encoding utf8\nset grid\nset xlabel \"cost per campaign (flight minutes unless the scenario sets a cost)\"\n"
     << "set ylabel \"joint power: every named source significant\"\nset yrange [0:1.12]\nset xrange [0:"
     << GnuplotNumber(max_cost * 1.08 + 0.1) << "]\nset key outside right top vertical font \",9\"\n"
     << "set arrow 1 from graph 0, first " << s.target << " to graph 1, first " << s.target
     << " nohead dashtype 2 lc rgb \"gray30\"\nset title " << GnuplotString("Design search: joint power against cost, target " + Num(s.target))
     << "\nplot " << GnuplotString(front_file) << " using 1:2 with steps lw 1.5 lc rgb " << Colour(0)
     << " title \"Pareto front, analytic lower bound (product)\", " << GnuplotString(front_file)
     << " using 1:3 with points pt 6 ps 0.7 lc rgb " << Colour(0) << " title \"analytic upper bound (weakest source)\", "
     << GnuplotString(finalist_file) << " using 1:2:3:4 with yerrorbars pt 7 ps 1.1 lw 1.5 lc rgb " << Colour(1)
     << " title \"finalists: Monte Carlo, Wilson 95 %\", " << GnuplotString(finalist_file)
     << " using 1:($5 > 0 ? $2 : 1/0) with points pt 4 ps 2.4 lw 2 lc rgb " << Colour(2) << " title \"chosen\", "
     << GnuplotString(label_file) << " using 1:2:3 with labels font \",9\" notitle\n";
  const GnuplotRun run = RunGnuplot(gnuplot, ws, "plan_search_front", gp.str(), png);
  return run.ok ? "" : run.error;
}

// The search's sections of a page (its own, or the plan's when no candidate reaches the target):
// the chosen design's section, how the search works, the figure (or why it is missing), the
// finalists and the Pareto front.
// The levels a design flies, with studies.plan.search.levels: its level set, or the scenario's.
std::string LevelsFlown(const doe::SearchDesign& d) { return d.level_set >= 0 ? d.levels_name : "the scenario's"; }

void SearchSections(std::ostream& h, const doe::DesignSearch& s, const std::string& missing) {
  const bool level_sets = !s.level_pilots.empty();
  std::string targets;
  for (const doe::SearchTarget& t : s.targets) targets += (targets.empty() ? "" : ", ") + t.response + ": " + t.source;
  if (!s.design_yaml.empty()) h << "<p>The chosen design, as scenario sections to paste:</p>\n<pre>" << HtmlEscape(s.design_yaml) << "</pre>\n";
  if (level_sets) {
    h << "<p>Levels searched besides the scenario's (each with its own pilot; the cells at the scenario's levels reuse its "
         "flights):</p>\n<ul>\n";
    for (const doe::SearchPilot& p : s.level_pilots) {
      std::string set;
      for (std::size_t f = 0; f < p.factors.size(); ++f) {
        std::string labels;
        for (const std::string& l : p.level_labels[f]) labels += (labels.empty() ? "" : ", ") + l;
        set += (set.empty() ? "" : "; ") + p.factors[f] + " " + labels;
      }
      h << "<li>" << HtmlEscape(set) << " (" << p.levels.size() << " cells)</li>\n";
    }
    h << "</ul>\n<p>Fractions and level-pair rules stay two-level; a level set of three or more levels is searched with "
         "equal allocations and the one-factor rules.</p>\n";
  }
  h << "<p>Joint power: the share of campaigns in which every one of " << HtmlEscape(targets) << " is significant at alpha "
    << Num(s.alpha) << ". " << s.screened << " designs screened analytically from a pilot of " << s.pilot_flights
    << " flights per cell (unequal cell variances by Satterthwaite's effective error df and, for a term of more than one "
       "df, a two-moment match of its sum of squares; the model's lack of fit as the doubly noncentral F); the joint power of a screened design lies between the product of its sources' powers and the "
       "weakest one. The cheapest designs whose upper bound reaches the target were flown as Monte Carlo campaigns, "
       "batch after batch, until the Wilson 95 % interval of the joint power cleared the target or fell below it; "
    << s.flights_flown << " distinct flights simulated.</p>\n<h2>Joint power against cost</h2>\n";
  if (missing.empty()) {
    h << "<img src=\"figures/plan_search_front.png\" alt=\"joint power against cost\">\n";
  } else {
    h << "<p class=\"missing\">Not drawn: " << HtmlEscape(missing) << ".</p>\n";
  }
  h << "<h2>Finalists (Monte Carlo)</h2>\n<table><tr><th>#</th><th class=\"text\">design</th>"
    << (level_sets ? "<th class=\"text\">levels flown</th>" : "") << "<th class=\"text\">ANOVA model</th>"
    << "<th>flights</th><th>flight minutes</th><th>cost</th><th>analytic joint power</th><th>MC joint power</th>"
    << "<th>campaigns</th><th class=\"text\">decision</th><th>P(≥ 1 null source significant)</th>"
    << "<th class=\"text\">null sources off alpha</th></tr>\n";
  for (std::size_t i = 0; i < s.finalists.size(); ++i) {
    const doe::SearchVerification& v = s.finalists[i];
    std::string off;
    for (std::size_t n = 0; n < v.null_sources.size(); ++n) {
      const doe::RejectionCount& c = v.nulls[n];
      if (c.analysed == 0) continue;
      const doe::Interval w = doe::WilsonInterval(c.rejected, c.analysed);
      if (w.low <= s.alpha && w.high >= s.alpha) continue;
      off += (off.empty() ? "" : ", ") + v.null_sources[n].response + ": " + v.null_sources[n].source + " " +
             Num(static_cast<double>(c.rejected) / c.analysed, 2);
    }
    h << "<tr" << (static_cast<int>(i) == s.chosen ? " class=\"chosen\"" : "") << "><td>" << (i + 1) << "</td><td class=\"text\">"
      << HtmlEscape(v.design.name) << "</td>"
      << (level_sets ? "<td class=\"text\">" + HtmlEscape(LevelsFlown(v.design)) + "</td>" : std::string())
      << "<td class=\"text\">" << v.design.model << "</td><td>" << v.design.flights << "</td><td>"
      << Num(v.design.minutes, 4) << "</td><td>" << Num(v.design.cost, 4) << "</td><td>" << Num(v.design.joint_low, 2) << " – "
      << Num(v.design.joint_high, 2) << "</td><td>" << Num(v.joint_rate, 2) << " [" << Num(v.joint_low, 2) << ", "
      << Num(v.joint_high, 2) << "]</td><td>" << v.analysed << "</td><td class=\"text\">" << v.decision << "</td><td>"
      << Num(v.any_null_rate, 2) << " [" << Num(v.any_null_low, 2) << ", " << Num(v.any_null_high, 2) << "]</td><td class=\"text\">"
      << HtmlEscape(off.empty() ? "none" : off) << "</td></tr>\n";
  }
  h << "</table>\n<h2>Pareto front (analytic)</h2>\n<table><tr><th class=\"text\">design</th>"
    << (level_sets ? "<th class=\"text\">levels flown</th>" : "") << "<th>flights</th><th>flight minutes</th>"
    << "<th>cost</th><th>joint power, lower bound</th><th>upper bound</th></tr>\n";
  for (const doe::SearchDesign& d : s.front) {
    h << "<tr><td class=\"text\">" << HtmlEscape(d.name) << "</td>"
      << (level_sets ? "<td class=\"text\">" + HtmlEscape(LevelsFlown(d)) + "</td>" : std::string()) << "<td>" << d.flights
      << "</td><td>" << Num(d.minutes, 4) << "</td><td>"
      << Num(d.cost, 4) << "</td><td>" << Num(d.joint_low, 2) << "</td><td>" << Num(d.joint_high, 2) << "</td></tr>\n";
  }
  h << "</table>\n";
  WriteFlightVariantPilots(h, s);  // with studies.plan.search.flight_variants only
}

}  // namespace

std::string WritePlanSearchReport(const doe::DesignSearch& s, const std::string& out_dir, const std::string& gnuplot) {
  const fs::path dir(out_dir);
  std::error_code ec;
  fs::create_directories(dir / "figures", ec);
  if (ec) throw std::runtime_error("Cannot create '" + (dir / "figures").string() + "' (" + ec.message() + ").");
  const std::string png = (dir / "figures" / "plan_search_front.png").string();
  const std::string missing = DrawSearchFront(s, png, gnuplot);
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>vodoe plan --search: " << HtmlEscape(s.scenario)
    << "</title><style>" << kStyle << "</style></head><body>\n<h1>vodoe plan --search: " << HtmlEscape(s.scenario) << "</h1>\n"
    << "<p class=\"verdict\">" << HtmlEscape(s.verdict) << "</p>\n";
  SearchSections(h, s, missing);
  h << "</body></html>\n";
  const fs::path html = dir / "report.html";
  WriteFileAtomically(html.string(), h.str(), "the report");
  return html.string();
}

std::string WritePlanAugmentReport(const doe::Augmentation& a, const std::string& scenario, const std::string& pilot,
                                   const std::string& out_dir, const std::string& gnuplot) {
  const fs::path dir(out_dir);
  std::error_code ec;
  fs::create_directories(dir / "figures", ec);
  if (ec) throw std::runtime_error("Cannot create '" + (dir / "figures").string() + "' (" + ec.message() + ").");
  const std::string png = (dir / "figures" / "plan_augment_assurance.png").string();
  const std::string missing = DrawAugmentAssurance(a, png, gnuplot);
  std::string targets;
  for (const doe::AugmentTarget& t : a.targets) targets += (targets.empty() ? "" : ", ") + t.response + ": " + t.source;
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>vodoe plan --augment: " << HtmlEscape(scenario)
    << "</title><style>" << kStyle << "</style></head><body>\n<h1>vodoe plan --augment: " << HtmlEscape(scenario) << "</h1>\n"
    << "<p>Pilot: " << HtmlEscape(pilot) << ", " << a.pilot_flights << " flights.</p>\n<p class=\"verdict\">" << HtmlEscape(a.verdict)
    << "</p>\n";
  if (!a.added_runs_yaml.empty()) h << "<p>The runs to add:</p>\n<pre>" << HtmlEscape(a.added_runs_yaml) << "</pre>\n";
  if (!a.design_yaml.empty()) h << "<p>The combined campaign, as a scenario's design section:</p>\n<pre>" << HtmlEscape(a.design_yaml) << "</pre>\n";
  h << "<p>Assurance: over " << a.draws << " draws of the truth from the pilot (a parametric bootstrap of its fitted ANOVA "
       "model: per-cell variances where a cell was flown five times or more, the residual variance elsewhere, the coefficients "
       "normal around the estimates), " << a.campaigns_per_draw << " campaigns of the added flights each, analysed together "
       "with the pilot's observed flights; the share in which every one of " << HtmlEscape(targets) << " is significant at alpha "
    << Num(a.alpha) << ". Candidates whose F test would reject a null effect in more than 1.5 alpha of campaigns (pooled "
       "error with unequal cell variances) are shown but not recommended.</p>\n";
  if (!a.assumption.empty()) {
    h << "<p class=\"note\">New levels (kind \"new level\", triangles in the figure): " << HtmlEscape(a.assumption)
      << " The assurance of these candidates is the pilot's straight line (and the curvature prior) carried to the new "
         "level, not a prediction the pilot's two levels can make.</p>\n";
  }
  h << "<h2>Assurance against cost</h2>\n";
  if (missing.empty()) {
    h << "<img src=\"figures/plan_augment_assurance.png\" alt=\"assurance against cost\">\n";
  } else {
    h << "<p class=\"missing\">Not drawn: " << HtmlEscape(missing) << ".</p>\n";
  }
  h << "<h2>The pilot's fit</h2>\n<table><tr><th class=\"text\">response</th><th class=\"text\">model</th><th>residual "
       "variance</th><th>df</th><th>cells with their own variance</th></tr>\n";
  for (const doe::PilotFit& f : a.fits) {
    int own = 0;
    for (bool b : f.own_variance) own += b ? 1 : 0;
    h << "<tr><td class=\"text\">" << HtmlEscape(f.response) << "</td><td class=\"text\">" << HtmlEscape(f.model) << "</td><td>"
      << Num(f.pooled_variance) << "</td><td>" << f.pooled_df << "</td><td>" << own << " of " << f.own_variance.size() << "</td></tr>\n";
  }
  h << "</table>\n<h2>Candidates (by cost)</h2>\n<table><tr><th class=\"text\">augmentation</th><th class=\"text\">kind</th>"
    << "<th>flights</th><th>flight minutes</th><th>cost</th><th class=\"text\">ANOVA model</th><th>assurance</th><th>MC s.e.</th>"
    << "<th>10th percentile</th><th>largest size</th><th class=\"text\">note</th></tr>\n";
  for (std::size_t i = 0; i < a.candidates.size(); ++i) {
    const doe::AugmentCandidate& c = a.candidates[i];
    double size = 0.0;
    for (double s : c.target_size) size = std::max(size, s);
    h << "<tr" << (static_cast<int>(i) == a.chosen ? " class=\"chosen\"" : "") << "><td class=\"text\">" << HtmlEscape(c.name)
      << "</td><td class=\"text\">" << c.kind << "</td><td>" << c.flights << "</td><td>" << Num(c.minutes, 4) << "</td><td>"
      << Num(c.cost, 4) << "</td><td class=\"text\">" << HtmlEscape(c.model) << "</td><td>" << Num(c.assurance, 2) << "</td><td>"
      << Num(c.assurance_se, 2) << "</td><td>" << Num(c.power_p10, 2) << "</td><td>" << Num(size, 2) << "</td><td class=\"text\">"
      << HtmlEscape(c.note) << "</td></tr>\n";
  }
  h << "</table>\n</body></html>\n";
  const fs::path html = dir / "report.html";
  WriteFileAtomically(html.string(), h.str(), "the report");
  return html.string();
}

}  // namespace vodoe::results
