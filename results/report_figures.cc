#include "results/report_figures.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>

#include "doe/identification_bias.h"
#include "doe/matrix_interpolation_study.h"
#include "doe/model_building_study.h"
#include "doe/scenario.h"
#include "results/gnuplot_figure.h"
#include "results/report_statistics.h"

namespace vodoe::results {

namespace {

namespace fs = std::filesystem;

constexpr const char* kAxisColours[doe::kAxes] = {"#1f77b4", "#2ca02c", "#d62728"};
constexpr const char* kWhiteColour = "#9467bd";
constexpr const char* kRandomWalkColour = "#ff7f0e";
constexpr const char* kGaussMarkovColour = "#8c564b";
constexpr const char* kRampColour = "#e377c2";
// Points of the fitted curves between the shortest and the longest τ.
constexpr int kCurvePoints = 200;

// A figure that cannot be drawn for a reason of the data (not of gnuplot).
class NothingToDraw : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

std::string Num(double v, int digits = 10) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, v);
  return buffer;
}

std::string Short(double v) { return Num(v, 3); }

// What every panel of a multiplot starts from: gnuplot keeps settings from one panel to the next,
// and an empty panel turns its frame off.
constexpr const char* kPanelReset =
    "set border\nset tics\nset xtics autofreq\nset ytics autofreq\nset grid\nset key\nunset label\n"
    "unset arrow\nunset logscale\nset format x \"% h\"\nset format y \"% h\"\nset autoscale\n"
    "set tmargin -1\nset bmargin -1\n";

// `text` broken into lines of at most `width` characters at spaces.
std::string Wrap(const std::string& text, std::size_t width = 60) {
  std::string out, line;
  std::istringstream words(text);
  std::string word;
  while (words >> word) {
    if (!line.empty() && line.size() + 1 + word.size() > width) {
      out += line + "\n";
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word;
  }
  return out + line;
}

// The gnuplot commands that make an empty panel say `text` (gnuplot needs something to plot, so
// a line outside the y range is drawn).
std::string EmptyPanel(const std::string& title, const std::string& text) {
  return std::string(kPanelReset) + "set title " + GnuplotString(title) +
         "\nunset border\nunset tics\nunset grid\nunset key\nunset xlabel\nunset ylabel\n"
         "set xrange [0:1]\nset yrange [0:1]\nset label 99 " + GnuplotString(Wrap(text)) +
         " at graph 0.5, graph 0.5 center\nplot -1 notitle\n";
}

std::string Preamble(const std::string& png, int width, int height) {
  return "set terminal pngcairo noenhanced size " + std::to_string(width) + "," + std::to_string(height) +
         " font \"DejaVu Sans,11\"\nset output " + GnuplotString(PartialPath(png)) +
         "\nset encoding utf8\nset grid\nset key noautotitle\n"
         // Room above and below autoscaled data, so that no point sits on the frame.
         "set offsets 0, 0, graph 0.08, graph 0.08\n";
}

struct Context {
  const doe::CampaignResults& results;
  const GnuplotWorkspace& workspace;
  std::string figures_dir;
  std::string gnuplot;
  double alpha;
  int first_campaign;
};

std::string PngPath(const Context& ctx, const std::string& name) {
  return (fs::path(ctx.figures_dir) / (name + ".png")).string();
}

// Runs the script; a failure becomes the figure's reason.
void Draw(const Context& ctx, ReportFigure& figure, const std::string& script) {
  const GnuplotRun run = RunGnuplot(ctx.gnuplot, ctx.workspace, figure.name, script, PngPath(ctx, figure.name));
  figure.drawn = run.ok;
  figure.missing = run.error;
  figure.fatal = run.write_failed || run.timed_out;
}

std::size_t ResponseIndex(const doe::CampaignResults& results, const std::string& name) {
  const std::vector<std::string> names = doe::ResponseNames(results.noise_model);
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) throw NothingToDraw("the results have no response called " + name);
  return static_cast<std::size_t>(it - names.begin());
}

std::string Layout(std::size_t panels, int& rows, int& cols) {
  cols = panels <= 3 ? static_cast<int>(panels) : (panels == 4 ? 2 : 3);
  rows = static_cast<int>((panels + static_cast<std::size_t>(cols) - 1) / static_cast<std::size_t>(cols));
  return "set multiplot layout " + std::to_string(rows) + "," + std::to_string(cols);
}

// ---- (a) Allan deviation of the first flight -----------------------------------------------

// Tics at 1, 2 and 5 of every decade in [low, high]: gnuplot's own log tics are one per decade,
// which leaves a range of less than a decade (a flat Allan deviation) with one label or none.
std::string LogTics(const std::string& axis, double low, double high, const char* format = "%.0e") {
  std::string tics = "set " + axis + "tics (";
  bool first = true;
  for (int d = static_cast<int>(std::floor(std::log10(low))); d <= static_cast<int>(std::ceil(std::log10(high))); ++d) {
    for (double m : {1.0, 2.0, 5.0}) {
      const double v = m * std::pow(10.0, d);
      if (v < low || v > high) continue;
      char label[32];
      std::snprintf(label, sizeof label, format, v);
      tics += (first ? "" : ", ") + GnuplotString(label) + " " + Num(v);
      first = false;
    }
  }
  return first ? "set " + axis + "tics autofreq\n" : tics + ")\n";
}

// One axis' panel. `entries` is set to the number of key entries; `bottom_lines` (> 0) fixes the
// bottom margin, in character lines, so that panels with keys of different lengths keep plots of
// one height.
std::string AllanPanel(const Context& ctx, const doe::FlightResult& flight, int axis, int& entries,
                       double bottom_lines) {
  entries = 0;
  const doe::AxisNoiseResult& a = flight.noise[static_cast<std::size_t>(axis)];
  const std::string axis_name = doe::kAxisNames[static_cast<std::size_t>(axis)];
  const std::string title = "axis " + axis_name;
  if (a.tau.size() < 2) return EmptyPanel(title, "no Allan deviation on this axis");
  std::ostringstream data;
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  for (std::size_t i = 0; i < a.tau.size(); ++i) {
    if (!(a.tau[i] > 0.0 && a.adev[i] > 0.0)) continue;
    const double low = i < a.ci_low.size() && a.ci_low[i] > 0.0 ? a.ci_low[i] : a.adev[i];
    const double high = i < a.ci_high.size() && a.ci_high[i] > 0.0 ? a.ci_high[i] : a.adev[i];
    data << Num(a.tau[i]) << ' ' << Num(a.adev[i]) << ' ' << Num(low) << ' ' << Num(high) << '\n';
    lo = std::min(lo, low);
    hi = std::max(hi, high);
  }
  if (hi <= 0.0) return EmptyPanel(title, "no positive Allan deviation on this axis");
  const std::vector<double> tau = LogSpaced(a.tau.front(), a.tau.back(), kCurvePoints);
  const AllanComponents fit = AllanFitComponents(a.fit, tau);
  const AllanComponents truth = AllanFitComponents(a.truth, tau);
  std::ostringstream curves;
  for (std::size_t i = 0; i < tau.size(); ++i) {
    curves << Num(tau[i]) << ' ' << Num(fit.total[i]) << ' ' << Num(fit.white[i]) << ' ' << Num(fit.random_walk[i])
           << ' ' << Num(fit.gauss_markov[i]) << ' ' << Num(fit.rate_ramp[i]) << ' ' << Num(truth.total[i]) << '\n';
    if (fit.total[i] > 0.0) lo = std::min(lo, fit.total[i]);
  }
  const std::string points = ctx.workspace.WriteFile("allan_" + axis_name + ".dat", data.str());
  const std::string lines = ctx.workspace.WriteFile("allan_fit_" + axis_name + ".dat", curves.str());
  const char* colour = kAxisColours[axis];
  std::vector<std::string> plots;
  plots.push_back(GnuplotString(points) + " using 1:2:3:4 with yerrorbars pt 7 ps 0.6 lc rgb \"" + colour +
                  "\" title \"σ(τ), 68 % interval\"");
  if (fit.total.front() > 0.0) {
    plots.push_back(GnuplotString(lines) + " using 1:2 with lines lw 2.5 lc rgb \"" + colour +
                    "\" title \"fitted total\"");
  }
  const estimation::NoiseTerms& t = a.fit;
  if (t.n > 0.0) {
    plots.push_back(GnuplotString(lines) + " using 1:3 with lines dt 2 lw 2 lc rgb \"" + kWhiteColour +
                    "\" title " + GnuplotString("N²/τ, N = " + Short(t.n) + " m·√s"));
  }
  if (t.k > 0.0) {
    plots.push_back(GnuplotString(lines) + " using 1:4 with lines dt 2 lw 2 lc rgb \"" + kRandomWalkColour +
                    "\" title " + GnuplotString("K²τ/3, K = " + Short(t.k) + " m/√s"));
  }
  if (t.q_b > 0.0 && t.t_b > 0.0) {
    plots.push_back(GnuplotString(lines) + " using 1:5 with lines dt 2 lw 2 lc rgb \"" + kGaussMarkovColour +
                    "\" title " +
                    GnuplotString("Gauss–Markov (eq. 2.17), T_B = " + Short(t.t_b) + " s, Q_B = " + Short(t.q_b) +
                                  " m²/s"));
  }
  if (t.r > 0.0) {
    plots.push_back(GnuplotString(lines) + " using 1:6 with lines dt 2 lw 2 lc rgb \"" + kRampColour +
                    "\" title " + GnuplotString("R²τ²/2, R = " + Short(t.r) + " m/s"));
  }
  if (a.truth_known && truth.total.front() > 0.0) {
    plots.push_back(GnuplotString(lines) + " using 1:7 with lines dt 3 lw 2.5 lc rgb \"black\" title \"truth total\"");
    for (double v : truth.total) lo = std::min(lo, v);
    for (double v : truth.total) hi = std::max(hi, v);
  }
  // A misfit is marked in the panel's title (in red) and by a key entry naming the test.
  std::string panel_title = title + (a.truth_known ? "" : " (truth not known)");
  if (a.misfit) {
    char note[96];
    std::snprintf(note, sizeof note, "\nMISFIT: %s, reduced χ² %.3g > %.3g", estimation::NoiseModelName(a.model).c_str(),
                  a.reduced_chi2, a.misfit_threshold);
    panel_title += note;
    plots.push_back("NaN with lines lw 0 lc rgb \"white\" title " +
                    GnuplotString("the fitted model does not describe the data (99.9 % point of χ²)"));
  }
  entries = static_cast<int>(plots.size());
  std::string s = kPanelReset + std::string("set title ") + GnuplotString(panel_title) +
                  (a.misfit ? " textcolor rgb \"#c00000\"" : "") +
                  (bottom_lines > 0.0 ? "\nset bmargin " + Num(bottom_lines) : std::string()) +
                  "\nset logscale xy\nset format x \"%g\"\n" + LogTics("y", lo / 2.0, hi * 2.0) +
                  "set xlabel \"τ [s]\"\nset ylabel \"Allan deviation σ(τ) [m]\"\n"
                  "set key below left Left reverse samplen 3 font \",9\"\nset xrange [" + Num(a.tau.front() / 1.3) +
                  ":" + Num(a.tau.back() * 1.3) + "]\nset yrange [" + Num(lo / 2.0) + ":" + Num(hi * 2.0) + "]\nplot ";
  for (std::size_t i = 0; i < plots.size(); ++i) s += (i ? ", \\\n     " : "") + plots[i];
  return s + "\n";
}

void DrawAllan(const Context& ctx, ReportFigure& figure) {
  const auto& flights = ctx.results.flights;
  if (flights.empty()) throw NothingToDraw("the results hold no flights");
  const doe::FlightResult* first = &flights.front();
  for (const auto& f : flights) {
    if (f.campaign == ctx.first_campaign && f.run == 1) {
      first = &f;
      break;
    }
  }
  bool any = false;
  for (const auto& a : first->noise) any = any || a.tau.size() >= 2;
  if (!any) {
    throw NothingToDraw("the flight of campaign " + std::to_string(first->campaign) + ", run " +
                        std::to_string(first->run) + " has no Allan deviation (status " + first->status + ")");
  }
  figure.caption = "Campaign " + std::to_string(first->campaign) + ", run " + std::to_string(first->run) +
                   " (status " + first->status + "): the overlapping Allan deviation of the VO error per axis with "
                   "its 68 % confidence interval (points and bars), the fitted noise model (solid), each fitted "
                   "term on its own (dashed: N²/τ, K²τ/3, the Gauss–Markov form of eq. 2.17, R²τ²/2), and the "
                   "total of the generator's true coefficients (dotted black) where the truth is known. An axis "
                   "whose fitted model does not describe the data (reduced χ² above the 99.9 % point of its "
                   "distribution under the model, estimation/allan/noise_fit.h) is titled MISFIT in red.";
  std::string s = Preamble(PngPath(ctx, figure.name), 1800, 760) + "set multiplot layout 1,3 title " +
                  GnuplotString("Allan deviation of the VO error, campaign " + std::to_string(first->campaign) +
                                ", run " + std::to_string(first->run) + ": data, fitted terms and truth") +
                  "\n";
  // The key below each panel grows with the terms drawn: the tallest sets every panel's margin
  // (tic labels, the τ label and one line of the smaller key font per entry).
  int most_entries = 0;
  for (int axis = 0; axis < doe::kAxes; ++axis) {
    int entries = 0;
    AllanPanel(ctx, *first, axis, entries, 0.0);
    most_entries = std::max(most_entries, entries);
  }
  const double bottom_lines = 4.0 + 0.9 * most_entries;
  for (int axis = 0; axis < doe::kAxes; ++axis) {
    int entries = 0;
    s += AllanPanel(ctx, *first, axis, entries, bottom_lines);
  }
  Draw(ctx, figure, s + "unset multiplot\n");
}

// ---- (b) Main effects ----------------------------------------------------------------------

// Campaigns with flights in the results (a shard may hold fewer than the run asked for).
int CampaignCount(const doe::CampaignResults& r) {
  std::set<int> campaigns;
  for (const auto& f : r.flights) campaigns.insert(f.campaign);
  return static_cast<int>(campaigns.size());
}

struct MainEffectsSeries {
  std::string title;
  std::string colour;
  std::size_t response;
};

// x position of level l of factor f: the factors side by side, one gap between them.
std::vector<double> FactorBase(const doe::Design& design) {
  std::vector<double> base;
  double x = 0.0;
  for (const auto& f : design.factors) {
    base.push_back(x);
    x += f.LevelCount() + 1;
  }
  return base;
}

// Width in pixels of one main-effects panel: room for every level's label (kLevelPixels each) beside
// the margins, and never narrower than kMainEffectsPanelWidth.
constexpr int kMainEffectsPanelWidth = 620;
constexpr int kLevelPixels = 56;
constexpr int kPanelMarginPixels = 150;

double MainEffectsSlots(const doe::Design& design) {
  const std::vector<double> base = FactorBase(design);
  return base.empty() ? 1.0 : base.back() + design.factors.back().LevelCount();
}

int MainEffectsPanelWidth(const doe::Design& design) {
  return std::max(kMainEffectsPanelWidth,
                  kPanelMarginPixels + static_cast<int>(std::ceil(kLevelPixels * MainEffectsSlots(design))));
}

// The x axis of a main-effects panel: each level labelled on its own tic (value only), the factor's
// name and unit centred once below its levels, and a dotted line between neighbouring factors, so
// that the labels of neighbouring factors never run into each other.
std::string LevelTics(const doe::Design& design, int panel_width) {
  const std::vector<double> base = FactorBase(design);
  const double slots = MainEffectsSlots(design);
  // Characters of the factor's caption that fit in its share of the axis (about 7 px each).
  const double pixels_per_slot = (panel_width - kPanelMarginPixels) / (slots + 0.2);
  std::string tics = "set xtics (", labels;
  bool first = true;
  for (std::size_t f = 0; f < design.factors.size(); ++f) {
    const auto& factor = design.factors[f];
    for (int l = 0; l < factor.LevelCount(); ++l) {
      tics += (first ? "" : ", ") + GnuplotString(factor.labels[static_cast<std::size_t>(l)]) + " " +
              Num(base[f] + l);
      first = false;
    }
    const double centre = base[f] + (factor.LevelCount() - 1) / 2.0;
    const auto width = static_cast<std::size_t>(std::max(6.0, pixels_per_slot * (factor.LevelCount() + 0.8) / 7.0));
    const std::string caption = factor.name + (factor.unit.empty() ? "" : " [" + factor.unit + "]");
    labels += "set label " + std::to_string(10 + f) + " " + GnuplotString(Wrap(caption, width)) + " at first " +
              Num(centre) + ", graph 0 center offset 0,-2.4 font \",10\"\n";
    if (f > 0) {
      labels += "set arrow " + std::to_string(10 + f) + " from first " + Num(base[f] - 1.0) + ", graph 0 to first " +
                Num(base[f] - 1.0) + ", graph 1 nohead dt 3 lc rgb \"gray60\"\n";
    }
  }
  return tics + ")\nset xrange [-0.6:" + Num(slots - 0.4) + "]\n" + labels;
}

// The y range of values in [low, high] with 8 % room each side; a quantity that cannot be negative
// (every mean >= 0: noise terms, model characteristics) starts at 0 at the lowest, so that its axis
// never shows negative values (a ±1 sd bar reaching below 0 is cut there).
std::string ValueRange(double low, double high, bool non_negative) {
  if (!(high > low)) {
    const double pad = low != 0.0 ? std::abs(low) * 0.1 : 1.0;
    low -= pad;
    high += pad;
  }
  const double room = 0.08 * (high - low);
  double bottom = low - room;
  if (non_negative) bottom = std::max(bottom, 0.0);
  return "set yrange [" + Num(bottom) + ":" + Num(high + room) + "]\n";
}

// One panel; returns false in `drawn_any` when no series had a value.
std::string MainEffectsPanel(const Context& ctx, const std::string& name, const std::string& title,
                             const std::string& ylabel, const std::vector<MainEffectsSeries>& series,
                             bool& drawn_any) {
  const int panel_width = MainEffectsPanelWidth(ctx.results.design);
  const doe::Design& design = ctx.results.design;
  const std::vector<double> base = FactorBase(design);
  std::vector<std::string> plots;
  double low = std::numeric_limits<double>::infinity(), high = -low;
  bool non_negative = true;
  for (std::size_t s = 0; s < series.size(); ++s) {
    const MainEffects m = ComputeMainEffects(ctx.results, series[s].response);
    // Error bars are the spread over the campaigns in the file (a shard may hold fewer than asked).
    const bool bars = m.campaigns.size() > 1;
    std::ostringstream data;
    bool any = false;
    const double dx = (static_cast<double>(s) - (static_cast<double>(series.size()) - 1.0) / 2.0) * 0.06;
    for (std::size_t f = 0; f < m.factors.size(); ++f) {
      for (std::size_t l = 0; l < m.factors[f].mean.size(); ++l) {
        const double mean = m.factors[f].mean[l], sd = m.factors[f].sd[l];
        if (!std::isfinite(mean)) continue;
        const double bar = bars && std::isfinite(sd) ? sd : 0.0;
        data << Num(base[f] + static_cast<double>(l) + dx) << ' ' << Num(mean) << ' ' << Num(bar) << '\n';
        low = std::min(low, mean - bar);
        high = std::max(high, mean + bar);
        non_negative = non_negative && mean >= 0.0;
        any = true;
      }
      data << '\n';  // a blank line: gnuplot does not join the levels of different factors
    }
    if (!any) continue;
    const std::string file = ctx.workspace.WriteFile(name + "_" + std::to_string(s) + ".dat", data.str());
    plots.push_back(GnuplotString(file) + (bars ? " using 1:2:3 with yerrorlines" : " using 1:2 with linespoints") +
                    " lw 2 pt 7 ps 0.9 lc rgb \"" + series[s].colour + "\" title " + GnuplotString(series[s].title));
  }
  if (plots.empty()) return EmptyPanel(title, "no values of this response");
  drawn_any = true;
  std::string s = kPanelReset + std::string("set title ") + GnuplotString(title) + "\n" + LevelTics(design, panel_width) +
                  ValueRange(low, high, non_negative) + "set format y \"%.4g\"\nunset xlabel\nset ylabel " +
                  GnuplotString(ylabel) +
                  // In the top margin: below the plot it would sit on the two-line level labels.
                  "\nset key tmargin center horizontal font \",9\"\nset tmargin 4.5\nset bmargin 5\n" +
                  (plots.size() > 1 ? "" : "unset key\n") +
                  "plot ";
  for (std::size_t i = 0; i < plots.size(); ++i) s += (i ? ", \\\n     " : "") + plots[i];
  return s + "\n";
}

std::string MeanOverText(const doe::CampaignResults& r) {
  const int campaigns = CampaignCount(r);
  return campaigns > 1 ? "the mean over the " + std::to_string(campaigns) +
                               " campaigns of each campaign's mean response at that level; bars: ±1 standard "
                               "deviation of those campaign means"
                         : "the mean response over the runs at that level (one campaign, so no spread)";
}

void DrawMainEffectsNoise(const Context& ctx, ReportFigure& figure) {
  const std::vector<std::string> terms = NoiseTermNames(ctx.results.noise_model);
  int rows = 0, cols = 0;
  std::string s;
  bool drawn_any = false;
  std::string panels;
  for (std::size_t t = 0; t < terms.size(); ++t) {
    std::vector<MainEffectsSeries> series;
    for (int axis = 0; axis < doe::kAxes; ++axis) {
      series.push_back({std::string("axis ") + doe::kAxisNames[static_cast<std::size_t>(axis)], kAxisColours[axis],
                        t * doe::kAxes + static_cast<std::size_t>(axis)});
    }
    panels += MainEffectsPanel(ctx, figure.name + "_" + terms[t], "fitted " + terms[t] + " per axis",
                               terms[t] + " [" + NoiseTermUnit(terms[t]) + "]", series, drawn_any);
  }
  if (!drawn_any) throw NothingToDraw("no flight has a fitted noise term");
  const std::string layout = Layout(terms.size(), rows, cols);
  s = Preamble(PngPath(ctx, figure.name), MainEffectsPanelWidth(ctx.results.design) * cols, 500 * rows) + layout +
      " title " +
      GnuplotString("Main effects on the fitted noise terms") + "\n" + panels + "unset multiplot\n";
  figure.caption = "Each point is " + MeanOverText(ctx.results) +
                   "; one line per axis, the factors side by side. A steep line is a factor that moves the term.";
  Draw(ctx, figure, s);
}

void DrawMainEffectsCharacteristics(const Context& ctx, ReportFigure& figure) {
  const doe::CampaignResults& r = ctx.results;
  bool drawn_any = false;
  std::string panels;
  panels += MainEffectsPanel(ctx, figure.name + "_dsigma", "Δσ_B = σ_max(B) − σ_min(B)", "Δσ_B",
                             {{"Δσ_B", "#1f77b4", ResponseIndex(r, "dsigma_B")}}, drawn_any);
  panels += MainEffectsPanel(ctx, figure.name + "_sigma_g", "peak singular values of G(e^jω)", "σ_G,k max",
                             {{"σ_G1 max", "#1f77b4", ResponseIndex(r, "sigma_G1_max")},
                              {"σ_G2 max", "#2ca02c", ResponseIndex(r, "sigma_G2_max")},
                              {"σ_G3 max", "#d62728", ResponseIndex(r, "sigma_G3_max")}},
                             drawn_any);
  panels += MainEffectsPanel(ctx, figure.name + "_emax", "largest position error e_max", "e_max [m]",
                             {{"e_max", "#1f77b4", ResponseIndex(r, "e_max")}}, drawn_any);
  if (!drawn_any) throw NothingToDraw("no flight has an identified model");
  figure.caption = "The characteristics of the identified innovation models (thesis section 3.3): each point is " +
                   MeanOverText(r) + ".";
  Draw(ctx, figure,
       Preamble(PngPath(ctx, figure.name), 3 * MainEffectsPanelWidth(r.design), 500) +
           "set multiplot layout 1,3 title " + GnuplotString("Main effects on the identified models' characteristics") + "\n" + panels +
           "unset multiplot\n");
}

// ---- (c) Normal probability plot of the effects --------------------------------------------

std::string DanielPanel(const Context& ctx, const EffectEstimates& e, const std::string& unit, const char* colour,
                        bool& drawn_any) {
  const std::string title = "effects on " + e.response;
  if (!e.ok) return EmptyPanel(title, "not estimable: " + e.error);
  const std::vector<DanielPoint> points = DanielPlot(e);
  const LenthMargins lenth = LenthPse(e.Estimates(), ctx.alpha);
  // Label the three largest effects and every effect beyond the margin of error.
  std::vector<double> magnitudes;
  for (const auto& p : points) magnitudes.push_back(std::abs(p.estimate));
  std::vector<double> sorted = magnitudes;
  std::sort(sorted.rbegin(), sorted.rend());
  const double third = sorted[std::min<std::size_t>(2, sorted.size() - 1)];
  std::ostringstream data;
  double extent = lenth.sme;
  for (std::size_t i = 0; i < points.size(); ++i) {
    std::string label = points[i].term;
    std::replace(label.begin(), label.end(), '"', '\'');
    const bool labelled = magnitudes[i] >= third || (lenth.pse > 0.0 && magnitudes[i] > lenth.me);
    data << Num(points[i].estimate) << ' ' << Num(points[i].score) << " \"" << (labelled ? label : "") << "\"\n";
    extent = std::max(extent, magnitudes[i]);
  }
  if (!(extent > 0.0)) extent = 1.0;
  drawn_any = true;
  const std::string file = ctx.workspace.WriteFile("daniel_" + e.response + ".dat", data.str());
  std::string s = kPanelReset + std::string("set title ") + GnuplotString(title) + "\nset format x \"%.2g\"\n"
                  "set format y \"%.1f\"\nset xrange [" + Num(-1.25 * extent) + ":" + Num(1.25 * extent) +
                  "]\nset yrange [" + Num(points.front().score - 0.4) + ":" + Num(points.back().score + 0.4) +
                  "]\nset xlabel " + GnuplotString("effect estimate [" + unit + "]") +
                  "\nset ylabel \"normal score (Blom)\"\nset key top left Left reverse box opaque font \",9\"\n";
  std::vector<std::string> plots;
  plots.push_back(GnuplotString(file) + " using 1:2 with points pt 7 ps 1.1 lc rgb \"" + colour + "\" title \"effects\"");
  plots.push_back(GnuplotString(file) + " using 1:2:3 with labels left offset 0.8,0 font \",9\" notitle");
  if (lenth.pse > 0.0) {
    plots.push_back("x / " + Num(lenth.pse) + " with lines dt 4 lw 1.5 lc rgb \"gray30\" title " +
                    GnuplotString("N(0, PSE²): PSE = " + Short(lenth.pse)));
    // The margins as vertical lines: parametric pieces would need `set parametric`; arrows do it.
    s += "set arrow 1 from " + Num(lenth.me) + ", graph 0 to " + Num(lenth.me) +
         ", graph 1 nohead dt 2 lc rgb \"gray50\"\nset arrow 2 from " + Num(-lenth.me) + ", graph 0 to " +
         Num(-lenth.me) + ", graph 1 nohead dt 2 lc rgb \"gray50\"\nset arrow 3 from " + Num(lenth.sme) +
         ", graph 0 to " + Num(lenth.sme) + ", graph 1 nohead dt 3 lc rgb \"gray50\"\nset arrow 4 from " +
         Num(-lenth.sme) + ", graph 0 to " + Num(-lenth.sme) + ", graph 1 nohead dt 3 lc rgb \"gray50\"\n";
    s += "set label 98 " + GnuplotString("dashed ±ME = " + Short(lenth.me) + ", dotted ±SME = " + Short(lenth.sme)) +
         " at graph 0.98, graph 0.05 right font \",9\"\n";
  }
  s += "plot ";
  for (std::size_t i = 0; i < plots.size(); ++i) s += (i ? ", \\\n     " : "") + plots[i];
  return s + "\nunset arrow\nunset label 98\n";
}

void DrawDaniel(const Context& ctx, ReportFigure& figure) {
  const doe::CampaignResults& r = ctx.results;
  const estimation::ModelTerms terms = AnovaTerms(r);
  const std::vector<std::pair<std::string, std::string>> responses = {
      {"N_x", NoiseTermUnit("N")}, {"N_y", NoiseTermUnit("N")}, {"N_z", NoiseTermUnit("N")}, {"e_max", "m"}};
  std::string panels, reasons;
  bool drawn_any = false;
  for (std::size_t i = 0; i < responses.size(); ++i) {
    const EffectEstimates e = EstimateEffects(r, ctx.first_campaign, ResponseIndex(r, responses[i].first), terms);
    if (!e.ok && reasons.empty()) reasons = e.response + ": " + e.error;
    panels += DanielPanel(ctx, e, responses[i].second, kAxisColours[i % doe::kAxes], drawn_any);
  }
  if (!drawn_any) throw NothingToDraw("no effects could be estimated (" + reasons + ")");
  figure.caption = "The effect estimates (contrast/(n/2), first level −1, second +1) of every term of the ANOVA "
                   "model in campaign " + std::to_string(ctx.first_campaign) +
                   ", against their Blom normal scores. Inactive effects fall on the dashed line through the origin "
                   "of slope 1/PSE (Lenth's pseudo standard error); effects beyond the vertical dashed lines (ME, "
                   "α = " + Short(ctx.alpha) + ") or dotted lines (SME, simultaneous) stand out. The three largest "
                   "effects and all beyond ME are labelled.";
  Draw(ctx, figure,
       Preamble(PngPath(ctx, figure.name), 1300, 1000) + "set multiplot layout 2,2 title " +
           GnuplotString("Normal probability plots of the effects, campaign " + std::to_string(ctx.first_campaign)) +
           "\n" + panels + "unset multiplot\n");
}

// ---- (d) Rejection rates -------------------------------------------------------------------

void DrawRejection(const Context& ctx, ReportFigure& figure) {
  const doe::CampaignResults& r = ctx.results;
  if (r.anova.size() < 2) {
    throw NothingToDraw("the results hold " + std::to_string(r.anova.size()) +
                        " analysed campaign(s); rejection rates need two or more Monte Carlo campaigns");
  }
  const RejectionTable table = RejectionRates(r, ctx.alpha);
  if (table.sources.empty()) throw NothingToDraw("no campaign ANOVA could be computed");
  std::ostringstream matrix, labels;
  for (std::size_t i = 0; i < table.responses.size(); ++i) {
    for (std::size_t s = 0; s < table.sources.size(); ++s) {
      const RejectionRate& c = table.At(i, s);
      const double rate = c.rejected.trials > 0 ? c.rejected.rate : -1.0;
      matrix << (s ? " " : "") << (rate < 0.0 ? "NaN" : Num(rate));  // an undefined pixel stays blank
      std::string text = c.rejected.trials > 0 ? Num(rate, 2) : "n/a";
      if (c.truth == TruthEffect::kNull) text += " (I)";
      if (c.truth == TruthEffect::kActive) text += " (P)";
      labels << s << ' ' << i << " \"" << text << "\" " << (rate > 0.6 ? 1 : 0) << '\n';
    }
    matrix << '\n';
  }
  const std::string mfile = ctx.workspace.WriteFile("rejection_matrix.dat", matrix.str());
  const std::string lfile = ctx.workspace.WriteFile("rejection_labels.dat", labels.str());
  std::string xtics = "set xtics rotate by 30 right (", ytics = "set ytics (";
  for (std::size_t s = 0; s < table.sources.size(); ++s) {
    xtics += (s ? ", " : "") + GnuplotString(table.sources[s]) + " " + std::to_string(s);
  }
  for (std::size_t i = 0; i < table.responses.size(); ++i) {
    ytics += (i ? ", " : "") + GnuplotString(table.responses[i]) + " " + std::to_string(i);
  }
  const int width = 260 + 95 * static_cast<int>(table.sources.size());
  const int height = 200 + 34 * static_cast<int>(table.responses.size());
  const std::string s =
      Preamble(PngPath(ctx, figure.name), std::max(width, 700), std::max(height, 400)) + "set grid noxtics noytics\n" +
      xtics + ")\n" + ytics + ")\nset xrange [-0.5:" + Num(table.sources.size() - 0.5) + "]\nset yrange [" +
      Num(table.responses.size() - 0.5) + ":-0.5]\nset tics scale 0\n"
      "set cbrange [0:1]\nset palette defined (0 \"#ffffff\", 0.05 \"#fde0c5\", 0.5 \"#6baed6\", 1 \"#08306b\")\n"
      "set cblabel \"share of campaigns with p < α\"\nset xlabel \"ANOVA source\"\nset ylabel \"response\"\n"
      "set title " +
      GnuplotString("Rejection rate at α = " + Short(ctx.alpha) + " over " + std::to_string(r.anova.size()) +
                    " campaigns (P: the truth has this effect, power; I: it has none, type-I error)") +
      "\nplot " + GnuplotString(mfile) + " matrix with image, \\\n     " + GnuplotString(lfile) +
      " using 1:2:3:($4 > 0 ? 0xffffff : 0x000000) with labels tc rgb variable font \",9\" notitle\n";
  figure.caption = "Each cell is the share of the " + std::to_string(r.anova.size()) +
                   " campaigns whose ANOVA of the response found the source significant (p < " +
                   Short(ctx.alpha) + "). Where the truth is known (noise terms, truth-only flights), (P) marks a "
                   "source the true coefficients do depend on — the share is the empirical power — and (I) one "
                   "they do not depend on — the share is the empirical type-I error, which should be near α.";
  Draw(ctx, figure, s);
}

// ---- (e) Bias distributions ----------------------------------------------------------------

// The ratios fit/truth are drawn on a log axis: a fit is off by factors (a Gauss–Markov term that
// the fit folded into K, a white-noise term a thousand times too large), and on a linear axis one
// such flight squashes every box to a line. Ratios beyond [kRatioFloor, kRatioCeiling] (a term
// fitted as 0 among them) are drawn at the edge.
constexpr double kRatioFloor = 1e-3;
constexpr double kRatioCeiling = 1e3;

void DrawBias(const Context& ctx, ReportFigure& figure) {
  const std::vector<BiasSummary> bias = results::NoiseTermBias(ctx.results);  // not doe::NoiseTermBias (ADL)
  const std::vector<std::string> terms = NoiseTermNames(ctx.results.noise_model);
  bool any = false;
  for (const auto& b : bias) any = any || !b.relative_errors.empty();
  if (!any) {
    throw NothingToDraw("no completed flight has a known, positive true coefficient (the truth is known only when "
                        "the scenario's VO error is the noise model alone)");
  }
  int rows = 0, cols = 0;
  const std::string layout = Layout(terms.size(), rows, cols);
  std::string panels;
  for (std::size_t t = 0; t < terms.size(); ++t) {
    std::vector<std::string> plots;
    std::ostringstream medians;
    std::string counts;
    int clamped = 0;
    double lo = 1.0, hi = 1.0;
    for (int axis = 0; axis < doe::kAxes; ++axis) {
      const BiasSummary& b = bias[t * doe::kAxes + static_cast<std::size_t>(axis)];
      counts += (axis ? ", " : "") + std::string(doe::kAxisNames[static_cast<std::size_t>(axis)]) + " " +
                std::to_string(b.relative_errors.size());
      if (b.relative_errors.empty()) continue;
      std::ostringstream data;
      for (double e : b.relative_errors) {
        const double ratio = std::clamp(1.0 + e, kRatioFloor, kRatioCeiling);
        clamped += ratio != 1.0 + e ? 1 : 0;
        lo = std::min(lo, ratio);
        hi = std::max(hi, ratio);
        data << Num(ratio) << '\n';
      }
      const std::string file =
          ctx.workspace.WriteFile("bias_" + terms[t] + "_" + std::to_string(axis) + ".dat", data.str());
      plots.push_back(GnuplotString(file) + " using (" + std::to_string(axis + 1) +
                      "):1 with boxplot lc rgb \"" + kAxisColours[axis] + "\" notitle");
      medians << axis + 1 << ' ' << Num(std::clamp(1.0 + b.median, kRatioFloor, kRatioCeiling)) << ' '
              << Num(b.median * 100.0, 3) << "\n";
    }
    if (!plots.empty()) {
      const std::string file = ctx.workspace.WriteFile("bias_" + terms[t] + "_medians.dat", medians.str());
      plots.push_back(GnuplotString(file) +
                      " using ($1 + 0.27):2:(sprintf(\"median %+.3g %%\", $3)) with labels left font \",9\" "
                      "notitle");
    }
    const std::string title = terms[t] + " (flights " + counts + ")" +
                              (clamped > 0 ? "; " + std::to_string(clamped) + " drawn at the range's edge" : "");
    if (plots.empty()) {
      panels += EmptyPanel(title, "no flight with a known, positive truth");
      continue;
    }
    lo /= 1.6;
    hi *= 1.6;
    panels += kPanelReset + std::string("set title ") + GnuplotString(title) +
              "\nset logscale y\nset xtics (\"x\" 1, \"y\" 2, \"z\" 3)\nset xrange [0.4:4.2]\nset yrange [" +
              Num(lo) + ":" + Num(hi) + "]\n" + LogTics("y", lo, hi, "%g") +
              "set xlabel \"axis\"\nset ylabel \"fit / truth (log scale; 1 = unbiased)\"\n"
              "set arrow 1 from graph 0, first 1 to graph 1, first 1 nohead dt 2 lc rgb \"gray40\"\nplot ";
    for (std::size_t i = 0; i < plots.size(); ++i) panels += (i ? ", \\\n     " : "") + plots[i];
    panels += "\nunset arrow 1\n";
  }
  figure.caption = "The ratio fit/truth (= 1 + relative error) of each fitted noise term over all completed flights "
                   "whose truth is known and positive, on a log axis: boxes span the quartiles with the median "
                   "inside (its relative error written beside it), whiskers reach 1.5 interquartile ranges, points "
                   "beyond are single flights. The dashed line is an unbiased fit; ratios beyond 10^±3 (a term "
                   "fitted as zero among them) are drawn at the edge. The table below gives the mean, sd, median "
                   "and RMSE of the relative error.";
  Draw(ctx, figure,
       Preamble(PngPath(ctx, figure.name), 600 * cols, 460 * rows) +
           "set style fill solid 0.35 border -1\nset style boxplot outliers pointtype 7\nset boxwidth 0.5\n" + layout +
           " title " + GnuplotString("Error of the fitted noise terms against the truth") + "\n" + panels +
           "unset multiplot\n");
}

// ---- (f) Characteristics per run -----------------------------------------------------------

void DrawCharacteristics(const Context& ctx, ReportFigure& figure) {
  const doe::CampaignResults& r = ctx.results;
  struct Quantity {
    std::string title, ylabel;
    std::vector<std::pair<std::string, std::function<double(const doe::IdentResult&)>>> series;
  };
  const std::vector<Quantity> quantities = {
      {"Δσ_B = σ_max(B) − σ_min(B)", "Δσ_B", {{"Δσ_B", [](const doe::IdentResult& i) { return i.dsigma_B; }}}},
      {"peak singular values of G(e^jω)",
       "σ_G,k max",
       {{"σ_G1 max", [](const doe::IdentResult& i) { return i.sigma_G_max[0]; }},
        {"σ_G2 max", [](const doe::IdentResult& i) { return i.sigma_G_max[1]; }},
        {"σ_G3 max", [](const doe::IdentResult& i) { return i.sigma_G_max[2]; }}}},
      {"largest position error e_max", "e_max [m]", {{"e_max", [](const doe::IdentResult& i) { return i.e_max; }}}},
  };
  int identified = 0;
  for (const auto& f : r.flights) identified += f.ident.ok ? 1 : 0;
  if (identified == 0) throw NothingToDraw("no flight has an identified model");
  const int runs = static_cast<int>(r.design.runs.size());
  std::string panels;
  for (std::size_t q = 0; q < quantities.size(); ++q) {
    std::vector<std::string> plots;
    double low = std::numeric_limits<double>::infinity(), high = -low;
    for (std::size_t s = 0; s < quantities[q].series.size(); ++s) {
      std::ostringstream points, means;
      std::map<int, std::vector<double>> by_run;
      for (const auto& f : r.flights) {
        if (!f.ident.ok) continue;
        const double v = quantities[q].series[s].second(f.ident);
        if (!std::isfinite(v)) continue;
        points << f.run << ' ' << Num(v) << '\n';
        by_run[f.run].push_back(v);
        low = std::min(low, v);
        high = std::max(high, v);
      }
      for (const auto& [run, values] : by_run) means << run << ' ' << Num(SummarizeValues(values).mean) << '\n';
      if (by_run.empty()) continue;
      const std::string stem = "characteristics_" + std::to_string(q) + "_" + std::to_string(s);
      const std::string pfile = ctx.workspace.WriteFile(stem + "_points.dat", points.str());
      const std::string mfile = ctx.workspace.WriteFile(stem + "_means.dat", means.str());
      const std::string colour = kAxisColours[s % doe::kAxes];
      const std::string& name = quantities[q].series[s].first;
      if (CampaignCount(r) > 1) {
        plots.push_back(GnuplotString(pfile) + " using 1:2 with points pt 7 ps 0.7 lc rgb \"" + colour +
                        "\" title " + GnuplotString(name + ", each flight"));
        plots.push_back(GnuplotString(mfile) + " using 1:2 with linespoints lw 2 pt 5 ps 0.8 lc rgb \"" + colour +
                        "\" title " + GnuplotString(name + ", mean over campaigns"));
      } else {
        plots.push_back(GnuplotString(mfile) + " using 1:2 with linespoints lw 2 pt 7 ps 0.9 lc rgb \"" + colour +
                        "\" title " + GnuplotString(name));
      }
    }
    if (plots.empty()) {
      panels += EmptyPanel(quantities[q].title, "no values");
      continue;
    }
    panels += kPanelReset + std::string("set title ") + GnuplotString(quantities[q].title) + "\nset xrange [0.5:" +
              Num(runs + 0.5) + "]\n" + (runs <= 24 ? "set xtics 1\n" : "set xtics autofreq\n") + ValueRange(low, high, low >= 0.0) + "set format y \"%.3g\"\n"
              "set xlabel \"run of the run sheet (standard order)\"\nset ylabel " +
              GnuplotString(quantities[q].ylabel) + "\nset key below Left reverse maxrows 2 font \",9\"\nset bmargin 7\nplot ";
    for (std::size_t i = 0; i < plots.size(); ++i) panels += (i ? ", \\\n     " : "") + plots[i];
    panels += "\n";
  }
  figure.caption = "The characteristics of the PO-MOESP innovation model identified on each flight (" +
                   std::to_string(identified) + " of " + std::to_string(r.flights.size()) +
                   " flights identified), by run of the run sheet" +
                   (CampaignCount(r) > 1 ? ": small points are single flights, the line their mean over campaigns."
                                    : ".");
  Draw(ctx, figure,
       Preamble(PngPath(ctx, figure.name), 1860, 560) + "set multiplot layout 1,3 title " +
           GnuplotString("Characteristics of the identified models per run") + "\n" + panels + "unset multiplot\n");
}

}  // namespace

// ---- (h) Model building re-run on every campaign (doe/model_building_study.h) --------------

void DrawModelSelection(const Context& ctx, ReportFigure& figure) {
  const doe::CampaignResults& r = ctx.results;
  doe::Scenario scenario;
  try {
    scenario = doe::LoadScenarioText(r.scenario_text, r.scenario_name);
  } catch (const std::exception&) {
    throw NothingToDraw("the results hold no simulation scenario (logged flights have no generator to compare with)");
  }
  const doe::ModelBuildingStudy study = doe::RunModelBuildingStudy(r, scenario, {});
  if (study.campaigns < 2) {
    throw NothingToDraw(std::to_string(study.campaigns) + " complete campaign(s); selection rates need two or more");
  }
  // Rows: response (and yf level); columns: the candidate terms (the intercept is always in).
  std::vector<std::string> rows, columns;
  std::map<std::pair<std::string, std::string>, const doe::TermRecovery*> cell;
  for (const doe::TermRecovery& t : study.terms) {
    if (t.term == "(Intercept)") continue;
    const std::string row = t.response + (t.split_level.empty() ? "" : ", " + study.split_factor + "=" + t.split_level);
    if (std::find(rows.begin(), rows.end(), row) == rows.end()) rows.push_back(row);
    if (std::find(columns.begin(), columns.end(), t.term) == columns.end()) columns.push_back(t.term);
    cell[{row, t.term}] = &t;
  }
  if (rows.empty() || columns.empty()) throw NothingToDraw("no response model has a candidate term");
  std::ostringstream matrix, labels;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (std::size_t j = 0; j < columns.size(); ++j) {
      const auto it = cell.find({rows[i], columns[j]});
      const doe::TermRecovery* t = it == cell.end() ? nullptr : it->second;
      const bool known = t && t->campaigns > 0;
      matrix << (j ? " " : "") << (known ? Num(t->selected_rate) : "NaN");
      std::string text = known ? Num(t->selected_rate, 2) : "n/a";
      if (known && study.coefficient_truth_known) text += t->truth_in_model ? " (T)" : " (N)";
      labels << j << ' ' << i << " \"" << text << "\" " << (known && t->selected_rate > 0.6 ? 1 : 0) << '\n';
    }
    matrix << '\n';
  }
  const std::string mfile = ctx.workspace.WriteFile("selection_matrix.dat", matrix.str());
  const std::string lfile = ctx.workspace.WriteFile("selection_labels.dat", labels.str());
  std::string xtics = "set xtics (", ytics = "set ytics (";
  for (std::size_t j = 0; j < columns.size(); ++j) xtics += (j ? ", " : "") + GnuplotString(columns[j]) + " " + std::to_string(j);
  for (std::size_t i = 0; i < rows.size(); ++i) ytics += (i ? ", " : "") + GnuplotString(rows[i]) + " " + std::to_string(i);
  // Right panel (when the generator's coefficients are known): the RMSE of every true
  // coefficient over the campaigns, relative to it (0 where not selected counts as an error).
  std::vector<std::string> coefficient_columns = {"(Intercept)"};
  coefficient_columns.insert(coefficient_columns.end(), columns.begin(), columns.end());
  for (const doe::TermRecovery& t : study.terms) {
    if (t.term != "(Intercept)") continue;
    cell[{t.response + (t.split_level.empty() ? "" : ", " + study.split_factor + "=" + t.split_level), t.term}] = &t;
  }
  std::ostringstream errors, error_labels;
  bool any_error = false;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (std::size_t j = 0; j < coefficient_columns.size(); ++j) {
      const auto it = cell.find({rows[i], coefficient_columns[j]});
      const doe::TermRecovery* t = it == cell.end() ? nullptr : it->second;
      const bool known = study.coefficient_truth_known && t && t->campaigns > 0 && t->truth_in_model &&
                         std::isfinite(t->truth) && t->truth != 0.0 && std::isfinite(t->rmse);
      const double ratio = known ? t->rmse / std::abs(t->truth) : 0.0;
      errors << (j ? " " : "") << (known && ratio > 0.0 ? Num(std::log10(ratio)) : "NaN");
      error_labels << j << ' ' << i << " \"" << (known ? Num(ratio, 2) : "-") << "\" "
                   << (known && ratio > 0.0 && std::log10(ratio) > 0.2 ? 1 : 0) << '\n';
      any_error = any_error || known;
    }
    errors << '\n';
  }
  std::string right;
  if (any_error) {
    const std::string efile = ctx.workspace.WriteFile("coefficient_errors.dat", errors.str());
    const std::string elfile = ctx.workspace.WriteFile("coefficient_error_labels.dat", error_labels.str());
    std::string etics = "set xtics (";
    for (std::size_t j = 0; j < coefficient_columns.size(); ++j) {
      etics += (j ? ", " : "") + GnuplotString(coefficient_columns[j]) + " " + std::to_string(j);
    }
    right = etics + ")\nset xrange [-0.5:" + Num(coefficient_columns.size() - 0.5) +
            "]\nset cbrange [-2:1]\nset cbtics (\"0.01\" -2, \"0.1\" -1, \"1\" 0, \"10\" 1)\n"
            "set palette defined (-2 \"#f7fcf5\", -1 \"#a1d99b\", 0 \"#fdae6b\", 1 \"#a63603\")\n"
            "set cblabel \"coefficient RMSE / |true coefficient|\"\nset xlabel \"coefficient (the generator's terms)\"\n"
            "unset ylabel\nset format y \"\"\nset title " +
            GnuplotString("Error of the re-fitted coefficients over the campaigns\n(a term not selected counts as 0)") +
            "\nplot " + GnuplotString(efile) + " matrix with image, \\\n     " + GnuplotString(elfile) +
            " using 1:2:3:($4 > 0 ? 0xffffff : 0x000000) with labels tc rgb variable font \",9\" notitle\n";
  }
  const int width = 360 + 110 * static_cast<int>(columns.size());
  const int height = 200 + 26 * static_cast<int>(rows.size());
  const std::string left =
      "set grid noxtics noytics\n" + xtics + ")\n" + ytics + ")\nset xrange [-0.5:" + Num(columns.size() - 0.5) +
      "]\nset yrange [" + Num(rows.size() - 0.5) + ":-0.5]\nset tics scale 0\n"
      "set cbrange [0:1]\nset palette defined (0 \"#ffffff\", 0.05 \"#fde0c5\", 0.5 \"#6baed6\", 1 \"#08306b\")\n"
      "set cblabel \"share of campaigns whose model holds the term\"\nset xlabel \"candidate term\"\nset ylabel \"model\"\n"
      "set title " +
      GnuplotString("Terms selected by the campaign ANOVA (" + study.rule + ") over " + std::to_string(study.campaigns) +
                    " campaigns\nT: the generator's model has the term (power), N: it has not (false selection)") +
      "\nplot " + GnuplotString(mfile) + " matrix with image, \\\n     " + GnuplotString(lfile) +
      " using 1:2:3:($4 > 0 ? 0xffffff : 0x000000) with labels tc rgb variable font \",9\" notitle\n";
  const int panel_width = std::max(width, 820);
  const int right_width = any_error ? 300 + 110 * static_cast<int>(coefficient_columns.size()) : 0;
  const std::string s =
      Preamble(PngPath(ctx, figure.name), panel_width + right_width, std::max(height, 420)) +
      (any_error ? "set multiplot layout 1,2\n" + left + right + "unset multiplot\n" : left);
  figure.caption = "The thesis' chapter 4 re-run on each of the " + std::to_string(study.campaigns) +
                   " campaigns: the ANOVA of the main effects of the campaign's fitted noise terms selects the terms (" +
                   study.rule + ")" + (study.split_factor.empty() ? "" : ", one model per level of " + study.split_factor) +
                   ". Each cell is the share of campaigns whose model holds the term: for a term the generator's "
                   "model has (T) the power of the procedure, for one it has not (N) its false-selection rate, "
                   "which should be near the rule's α. Right, where the generator's coefficients are known: the RMSE "
                   "over the campaigns of each of its coefficients as re-fitted (0 where the term was not selected), "
                   "relative to the true coefficient. Coefficients: vodoe export --table models.";
  Draw(ctx, figure, s);
}

// ---- (i) Matrix interpolation in TAV re-run on every campaign (doe/matrix_interpolation_study.h)

void DrawInterpolationStability(const Context& ctx, ReportFigure& figure) {
  const doe::CampaignResults& r = ctx.results;
  doe::Scenario scenario;
  try {
    scenario = doe::LoadScenarioText(r.scenario_text, r.scenario_name);
  } catch (const std::exception&) {
    throw NothingToDraw("the results hold no simulation scenario (logged flights)");
  }
  const doe::MatrixInterpolationStudy study = doe::RunMatrixInterpolationStudy(r, scenario, {});
  if (study.campaigns == 0) throw NothingToDraw(study.notes.empty() ? "no identified campaign" : study.notes.front());
  // One series per basis × (all levels | held out); x = the TAV level's index, bars side by side.
  struct Series {
    std::string title, color;
    std::string basis;
    bool held_out;
  };
  const std::vector<Series> series = {{"identified basis (the thesis)", "#d95f02", "identified", false},
                                      {"output basis C = I", "#1b9e77", "output", false},
                                      {"identified, level held out", "#fdb863", "identified", true},
                                      {"output, level held out", "#80cdc1", "output", true}};
  std::ostringstream data, radius;
  std::vector<std::size_t> used;
  for (std::size_t k = 0; k < series.size(); ++k) {
    bool any = false;
    for (std::size_t t = 0; t < study.tav_levels.size(); ++t) {
      for (const doe::InterpolationLevel& l : study.levels) {
        if (l.basis != series[k].basis || l.held_out != series[k].held_out || l.tav != study.tav_levels[t]) continue;
        data << k << ' ' << t << ' ' << Num(l.predictor_stable_rate) << ' ' << l.predictor_stable << '/' << l.campaigns << '\n';
        radius << k << ' ' << t << ' ' << Num(l.mean_predictor_radius) << ' ' << Num(l.true_predictor_radius) << '\n';
        any = true;
      }
    }
    data << "\n\n";
    radius << "\n\n";
    if (any) used.push_back(k);
  }
  if (used.empty()) throw NothingToDraw("no interpolated level");
  const std::string dfile = ctx.workspace.WriteFile("interpolation_stable.dat", data.str());
  const std::string rfile = ctx.workspace.WriteFile("interpolation_radius.dat", radius.str());
  const double width = 0.8 / static_cast<double>(used.size());
  std::string xtics = "set xtics (";
  for (std::size_t t = 0; t < study.tav_levels.size(); ++t) {
    xtics += (t ? ", " : "") + GnuplotString("TAV " + Num(study.tav_levels[t])) + " " + std::to_string(t);
  }
  xtics += ")\n";
  std::string bars, marks;
  for (std::size_t u = 0; u < used.size(); ++u) {
    const std::size_t k = used[u];
    const std::string shift = Num(-0.4 + width * (static_cast<double>(u) + 0.5));
    bars += std::string(u ? ", \\\n     " : "") + GnuplotString(dfile) + " index " + std::to_string(k) + " using ($2 + " + shift +
            "):3:(" + Num(width * 0.9) + ") with boxes fs solid 0.85 lc rgb " + GnuplotString(series[k].color) +
            " title " + GnuplotString(series[k].title) + ", " + GnuplotString(dfile) + " index " + std::to_string(k) +
            " using ($2 + " + shift + "):($3 + 0.03):4 with labels font \",9\" notitle";
    marks += std::string(u ? ", \\\n     " : "") + GnuplotString(rfile) + " index " + std::to_string(k) + " using ($2 + " +
             shift + "):3 with points pt 7 ps 1.4 lc rgb " + GnuplotString(series[k].color) + " title " +
             GnuplotString(series[k].title);
  }
  const std::string xrange = "set xrange [-0.6:" + Num(static_cast<double>(study.tav_levels.size()) - 0.4) + "]\n";
  const std::string s =
      Preamble(PngPath(ctx, figure.name), 1500, 560) + "set multiplot layout 1,2 title " +
      GnuplotString("TAV interpolation of the identified models, per campaign (" + std::to_string(study.campaigns) +
                    " campaigns, threshold " + Num(study.threshold) + ")") +
      "\n" + xtics + xrange + "set yrange [0:1.12]\nset ylabel \"share of campaigns with A - KC stable\"\n"
      "set key outside bottom center horizontal font \",9\"\nset boxwidth " + Num(width * 0.9) + " absolute\nset title \"stable predictor\"\nplot " +
      bars + "\nset yrange [*:*]\nset ylabel \"mean spectral radius of A - KC\"\nset title " +
      GnuplotString(study.truth_known ? "spectral radius (1 = stability limit; x: the true model's)"
                                      : "spectral radius (1 = stability limit)") +
      "\nset key outside bottom center horizontal font \",9\"\nplot " + marks +
      (study.truth_known ? ", \\\n     " + GnuplotString(rfile) + " index " + std::to_string(used.front()) +
                               " using 2:4 with points pt 2 ps 2 lw 2 lc rgb \"black\" title \"true model\""
                         : std::string()) +
      ", 1 with lines dt 2 lc rgb \"#666666\" title \"stability limit\"\nunset multiplot\n";
  figure.caption = "The identified A, B, C, K of each campaign's flights interpolated in TAV as in the thesis (eq. 4.71–4.74; "
                   "an entry is linear when its level means differ by more than " + Num(study.threshold) +
                   "), evaluated at each TAV level. Left: the share of campaigns whose interpolated Kalman predictor "
                   "A − KC is stable (label: count); right: its mean spectral radius, with the true model's where known. "
                   "Identified basis: the matrices as the identification returns them, whose state bases differ between "
                   "flights; output basis: each model first transformed to C = I. Table: vodoe export --table interpolation.";
  Draw(ctx, figure, s);
}

// ---- (j) Identified models against the true dynamics, by method and input (doe/identification_bias.h)

void DrawIdentificationBias(const Context& ctx, ReportFigure& figure) {
  const std::vector<doe::BiasRow> rows = doe::IdentificationBias(ctx.results);
  if (rows.empty()) {
    throw NothingToDraw("no flight carries the generator's state-space dynamics (error_model.components: [state_space] "
                        "alone gives them)");
  }
  // Scale-free quantities of the pooled rows: the relative errors themselves (their mean and
  // RMSE over the flights), and |bias| / truth of every |eig A|.
  std::vector<std::string> quantities, variants;
  // (quantity, variant) → (mean, RMSE, median); the median because the errors are heavy-tailed.
  std::map<std::pair<std::string, std::string>, std::array<double, 3>> value;
  for (const doe::BiasRow& b : rows) {
    if (b.cell != -1) continue;
    const std::string variant = b.method + ", u = " + (b.input == "true_position" ? "true position" : "VO position");
    double mean = 0.0, rmse = 0.0, median = 0.0;
    std::string label;
    if (b.quantity == "rel_h2_error" || b.quantity == "rel_h2_noise_error" || b.quantity == "rel_freq_error") {
      label = b.quantity == "rel_h2_error"         ? "rel. H2 error, G"
              : b.quantity == "rel_h2_noise_error" ? "rel. H2 error, noise channel"
                                                   : "rel. frequency-response error";
      mean = b.mean;
      rmse = b.rmse;
      median = b.error_quantiles.median;  // truth 0: the error is the value
    } else if (b.quantity.rfind("eig_abs_", 0) == 0 && b.truth > 0.0) {
      label = "|eig A|_" + b.quantity.substr(8) + " |bias| / truth";
      mean = std::abs(b.bias) / b.truth;
      rmse = b.rmse / b.truth;
      median = std::abs(b.error_quantiles.median) / b.truth;
    } else {
      continue;
    }
    if (std::find(quantities.begin(), quantities.end(), label) == quantities.end()) quantities.push_back(label);
    if (std::find(variants.begin(), variants.end(), variant) == variants.end()) variants.push_back(variant);
    value[{label, variant}] = {mean, rmse, median};
  }
  if (quantities.empty()) throw NothingToDraw("no pooled error of the identified models is defined");
  // One block per variant: x = quantity index + a small offset per variant, y = mean and RMSE.
  std::ostringstream data;
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  for (std::size_t v = 0; v < variants.size(); ++v) {
    const double offset = (static_cast<double>(v) - 0.5 * static_cast<double>(variants.size() - 1)) * 0.12;
    for (std::size_t q = 0; q < quantities.size(); ++q) {
      const auto it = value.find({quantities[q], variants[v]});
      if (it == value.end() || !(it->second[0] > 0.0) || !(it->second[1] > 0.0)) continue;
      const auto& [mean, rmse, median] = it->second;
      // A median of exactly 0 (or NaN) has no place on the log axis: "?" leaves that point out.
      data << Num(static_cast<double>(q) + offset) << ' ' << Num(mean) << ' ' << Num(rmse) << ' '
           << (median > 0.0 ? Num(median) : std::string("?")) << '\n';
      lo = std::min({lo, mean, rmse, median > 0.0 ? median : mean});
      hi = std::max({hi, mean, rmse, median > 0.0 ? median : mean});
    }
    data << "\n\n";
  }
  if (!(hi > 0.0)) throw NothingToDraw("every pooled error of the identified models is zero");
  const std::string file = ctx.workspace.WriteFile("identification_bias.dat", data.str());
  std::string xtics = "set xtics (";
  for (std::size_t q = 0; q < quantities.size(); ++q) xtics += (q ? ", " : "") + GnuplotString(quantities[q]) + " " + std::to_string(q);
  static const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};
  std::string plots;
  for (std::size_t v = 0; v < variants.size(); ++v) {
    const std::string colour = kColours[v % 6];
    plots += std::string(v ? ", \\\n     " : "") + GnuplotString(file) + " index " + std::to_string(v) +
             " using 1:2 with points pt 7 ps 1.6 lc rgb \"" + colour + "\" title " +
             GnuplotString(variants[v] + ": mean") + ", \\\n     " + GnuplotString(file) + " index " +
             std::to_string(v) + " using 1:3 with points pt 4 ps 1.6 lw 2 lc rgb \"" + colour + "\" title " +
             GnuplotString(variants[v] + ": RMSE") + ", \\\n     " + GnuplotString(file) + " index " +
             std::to_string(v) + " using 1:4 with points pt 9 ps 1.6 lc rgb \"" + colour + "\" title " +
             GnuplotString(variants[v] + ": median");
  }
  const std::string s =
      Preamble(PngPath(ctx, figure.name), std::max(900, 260 + 190 * static_cast<int>(quantities.size())), 560) +
      xtics + ") rotate by -20\nset xrange [-0.6:" + Num(quantities.size() - 0.4) + "]\nset logscale y\nset yrange [" +
      Num(lo / 3.0) + ":" + Num(hi * 3.0) + "]\n" + LogTics("y", lo / 3.0, hi * 3.0) +
      "set datafile missing \"?\"\nset ylabel \"relative error over the flights\"\nset grid ytics\n"
      "set key outside bottom center horizontal font \",9\"\n"
      "set title " +
      GnuplotString("Identified models against the generator's dynamics, by method and input") +
      "\nplot " + plots + "\n";
  figure.caption = "Every identified model of the run against the generator's (A, B, C, K) at its flight's TAV, in "
                   "state-basis-free terms, pooled over the cells: the relative H2 norm of G − G_true (input → output) "
                   "and of the noise channel, the largest relative error of the frequency response up to Nyquist, and "
                   "the relative bias of the sorted |eigenvalues| of A; filled circles: mean over the flights, open squares: "
                   "RMSE, triangles: median (the errors are heavy-tailed; unstable models are left out and counted). "
                   "Per cell and absolute: vodoe export --table bias.";
  Draw(ctx, figure, s);
}

// ---- (k) Cross-validation of the re-fitted models (doe/model_building_study.h) -------------

void DrawCrossValidation(const Context& ctx, ReportFigure& figure) {
  const doe::CampaignResults& r = ctx.results;
  doe::Scenario scenario;
  try {
    scenario = doe::LoadScenarioText(r.scenario_text, r.scenario_name);
  } catch (const std::exception&) {
    throw NothingToDraw("the results hold no simulation scenario (the actual error needs an independent campaign)");
  }
  const doe::ModelBuildingStudy study = doe::RunModelBuildingStudy(r, scenario, {});
  // Per model (response and split level): the LOO and k-fold CV RMSE and the in-sample RMSE, each
  // over the actual prediction error on the next campaign — 1 means the estimate is right.
  std::vector<std::string> models;
  std::map<std::string, std::map<std::string, double>> ratio;  // model → series → ratio
  int k_folds = 0;
  for (const doe::CrossValidation& cv : study.cross_validation) {
    if (!(cv.actual_rmse > 0.0) || cv.campaigns == 0) continue;
    const std::string model = cv.response + (cv.split_level.empty() ? "" : ", " + study.split_factor + "=" + cv.split_level);
    if (std::find(models.begin(), models.end(), model) == models.end()) models.push_back(model);
    if (cv.scheme == "kfold") k_folds = cv.k;
    if (cv.cv_rmse > 0.0) ratio[model][cv.scheme] = cv.cv_rmse / cv.actual_rmse;
    if (cv.in_sample_rmse > 0.0) ratio[model]["in_sample"] = cv.in_sample_rmse / cv.actual_rmse;
  }
  if (models.empty()) {
    throw NothingToDraw(std::to_string(study.campaigns) +
                        " complete campaign(s); the actual error needs a next campaign of the same design");
  }
  const std::vector<std::pair<std::string, std::string>> series = {
      {"loo", "leave-one-run-out CV"}, {"kfold", std::to_string(k_folds) + "-fold CV"}, {"in_sample", "in-sample"}};
  std::ostringstream data;
  double hi = 1.0;
  for (std::size_t s = 0; s < series.size(); ++s) {
    const double offset = (static_cast<double>(s) - 1.0) * 0.15;
    for (std::size_t m = 0; m < models.size(); ++m) {
      const auto it = ratio[models[m]].find(series[s].first);
      if (it == ratio[models[m]].end()) continue;
      data << Num(static_cast<double>(m) + offset) << ' ' << Num(it->second) << '\n';
      hi = std::max(hi, it->second);
    }
    data << "\n\n";
  }
  const std::string file = ctx.workspace.WriteFile("cross_validation.dat", data.str());
  std::string xtics = "set xtics (";
  for (std::size_t m = 0; m < models.size(); ++m) xtics += (m ? ", " : "") + GnuplotString(models[m]) + " " + std::to_string(m);
  static const char* kMarks[] = {"pt 7 ps 1.6 lc rgb \"#1f77b4\"", "pt 9 ps 1.8 lc rgb \"#2ca02c\"",
                                 "pt 5 ps 1.4 lc rgb \"#d62728\""};
  std::string plots;
  for (std::size_t s = 0; s < series.size(); ++s) {
    plots += GnuplotString(file) + " index " + std::to_string(s) + " using 1:2 with points " + kMarks[s] + " title " +
             GnuplotString(series[s].second + " / actual") + ", \\\n     ";
  }
  plots += "1 with lines dt 2 lw 2 lc rgb \"#666666\" title \"= the actual error on the next campaign\"";
  const std::string s =
      Preamble(PngPath(ctx, figure.name), std::max(900, 220 + 70 * static_cast<int>(models.size())), 560) + xtics +
      ") rotate by -45\nset xrange [-0.6:" + Num(models.size() - 0.4) + "]\nset yrange [0:" +
      Num(std::max(1.25, 1.1 * hi)) + "]\nset ytics 0.1\n" +
      "set ylabel \"prediction RMSE / actual RMSE\"\nset grid ytics\nset key outside bottom center horizontal font \",9\"\n"
      "set title " +
      GnuplotString("Does cross-validation on one campaign estimate the real prediction error? (" +
                    std::to_string(study.campaigns) + " campaigns)") +
      "\nplot " + plots + "\n";
  figure.caption = "For every re-fitted chapter-4 model (response, split level): its prediction RMSE estimated on the "
                   "campaign itself — leave-one-run-out (PRESS), k-fold and in-sample — divided by the actual RMSE of "
                   "its predictions of the next campaign's runs (an independent campaign of the same design), averaged "
                   "over the campaigns. On the dashed line an estimate is right; the in-sample error sits below it by "
                   "construction. Table: vodoe export --table cv.";
  Draw(ctx, figure, s);
}

std::vector<ReportFigure> DrawReportFigures(const doe::CampaignResults& results, const std::string& figures_dir,
                                            const std::string& gnuplot, double alpha) {
  struct Spec {
    ReportFigure figure;
    void (*draw)(const Context&, ReportFigure&);
  };
  std::vector<Spec> specs = {
      {{"allan_first_flight", "Allan deviation of the first flight",
        "Allan deviation per axis of the first flight with the fitted noise terms and the truth", "", false, ""},
       &DrawAllan},
      {{"main_effects_noise", "Main effects on the noise terms",
        "Main-effects plots of the fitted noise terms per axis", "", false, ""},
       &DrawMainEffectsNoise},
      {{"main_effects_characteristics", "Main effects on the model characteristics",
        "Main-effects plots of the identified models' characteristics", "", false, ""},
       &DrawMainEffectsCharacteristics},
      {{"effects_normal_plot", "Normal probability plot of the effects",
        "Daniel plots of the effect estimates of campaign 1 with Lenth's margins", "", false, ""},
       &DrawDaniel},
      {{"rejection_rates", "Rejection rates over the campaigns",
        "Heat map of the share of campaigns in which each ANOVA source was significant, per response", "", false, ""},
       &DrawRejection},
      {{"bias_distributions", "Error of the noise-term fits against the truth",
        "Box plots of the relative error of each fitted noise term per axis", "", false, ""},
       &DrawBias},
      {{"characteristics_per_run", "Identified models per run",
        "Model characteristics of every identified flight by run", "", false, ""},
       &DrawCharacteristics},
      {{"model_selection", "Model building re-run on every campaign",
        "Heat map of the share of campaigns whose re-fitted model of each noise term holds each candidate term", "",
        false, ""},
       &DrawModelSelection},
      {{"interpolation_stability", "Matrix interpolation in TAV on every campaign",
        "Bars of the share of campaigns whose interpolated predictor A - KC is stable at each TAV level, per state "
        "basis, and its mean spectral radius",
        "", false, ""},
       &DrawInterpolationStability},
      {{"identification_bias", "Identified models against the true dynamics",
        "Mean and RMSE over the flights of the relative errors of the identified models, by method and input", "",
        false, ""},
       &DrawIdentificationBias},
      {{"cross_validation", "Cross-validation against the actual prediction error",
        "Ratio of the cross-validated and in-sample prediction errors to the actual error on the next campaign, "
        "per re-fitted model",
        "", false, ""},
       &DrawCrossValidation},
  };
  std::vector<ReportFigure> out;
  std::set<int> campaigns;
  for (const auto& f : results.flights) campaigns.insert(f.campaign);
  const int first_campaign = campaigns.empty() ? 0 : *campaigns.begin();
  std::unique_ptr<GnuplotWorkspace> workspace;
  if (!gnuplot.empty()) workspace = std::make_unique<GnuplotWorkspace>();
  for (auto& spec : specs) {
    ReportFigure figure = spec.figure;
    if (gnuplot.empty()) {
      figure.missing = "no gnuplot executable was given, so no figure is drawn";
    } else {
      const Context ctx{results, *workspace, figures_dir, gnuplot, alpha, first_campaign};
      try {
        spec.draw(ctx, figure);
      } catch (const NothingToDraw& e) {
        figure.drawn = false;
        figure.missing = std::string("nothing to draw: ") + e.what();
      } catch (const std::exception& e) {
        figure.drawn = false;
        figure.missing = std::string("the figure's data could not be prepared: ") + e.what();
      }
    }
    if (figure.fatal) throw std::runtime_error(figure.missing + "; report.html was not written (an earlier one is kept).");
    out.push_back(std::move(figure));
  }
  for (const ReportFigure& figure : out) {
    if (figure.drawn) continue;
    // A PNG of an earlier report would otherwise sit beside a page that says it is missing.
    std::error_code ignored;
    fs::remove(fs::path(figures_dir) / (figure.name + ".png"), ignored);
  }
  return out;
}

}  // namespace vodoe::results
