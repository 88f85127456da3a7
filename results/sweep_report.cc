#include "results/sweep_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "results/atomic_file.h"
#include "results/gnuplot_figure.h"
#include "results/html_text.h"

namespace vodoe::results {
namespace {

namespace fs = std::filesystem;

std::string Num(double v, int digits = 3) {
  if (!std::isfinite(v)) return "–";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, v);
  return buffer;
}


std::string Colour(std::size_t i) {
  static const char* const kColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b",
                                         "#e377c2", "#7f7f7f", "#bcbd22", "#17becf", "#000000", "#aec7e8"};
  return std::string("\"") + kColours[i % std::size(kColours)] + "\"";
}

// The mean over the variants with value k of axis a of `value(row)`, for the rows matching `keep`.
template <typename Keep, typename Value>
std::vector<double> Marginal(const SweepSummary& s, std::size_t a, Keep keep, Value value) {
  const std::size_t n = s.axes[a].values.size();
  std::vector<double> sum(n, 0.0);
  std::vector<int> count(n, 0);
  for (const SweepRow& r : s.rows) {
    if (!keep(r)) continue;
    const double x = value(r);
    if (!std::isfinite(x)) continue;
    const std::string& v = s.variants[static_cast<std::size_t>(r.variant)].values[a];
    const auto it = std::find(s.axes[a].values.begin(), s.axes[a].values.end(), v);
    const auto k = static_cast<std::size_t>(it - s.axes[a].values.begin());
    if (k >= n) continue;
    sum[k] += x;
    ++count[k];
  }
  std::vector<double> mean(n);
  for (std::size_t k = 0; k < n; ++k) mean[k] = count[k] ? sum[k] / count[k] : std::nan("");
  return mean;
}

std::string XTics(const doe::SweepAxis& axis) {
  std::string t = "set xtics (";
  for (std::size_t k = 0; k < axis.values.size(); ++k) {
    t += (k ? ", " : "") + GnuplotString(axis.values[k]) + " " + std::to_string(k);
  }
  return t + ")\nset xrange [-0.3:" + std::to_string(axis.values.size() - 1) + ".3]\n";
}

struct Figure {
  std::string name, title, caption, missing;
  bool drawn = false;
};

std::vector<std::string> KeyResponses(const SweepSummary& s) {
  std::vector<std::string> all;
  for (const SweepRow& r : s.rows) {
    if (std::find(all.begin(), all.end(), r.response) == all.end()) all.push_back(r.response);
  }
  std::vector<std::string> shown;
  for (const char* key : {"N_x", "N_y", "N_z", "e_max"}) {
    if (std::find(all.begin(), all.end(), key) != all.end()) shown.emplace_back(key);
  }
  for (const std::string& r : all) {
    if (shown.size() >= 4) break;
    if (std::find(shown.begin(), shown.end(), r) == shown.end()) shown.push_back(r);
  }
  return shown;
}

Figure DrawPower(const SweepSummary& s, std::size_t a, const std::string& figures, const std::string& gnuplot) {
  Figure fig;
  fig.name = "sweep_power_" + std::to_string(a + 1);
  fig.title = "Rejection rate against " + s.axes[a].key;
  fig.caption = std::string("Share of the ") + std::to_string(s.campaigns) +
                " Monte Carlo campaigns per variant in which each ANOVA source was significant: the power of sources "
                "with a true effect, the type-I error of null ones (marked null)." +
                (s.axes.size() > 1 ? " Each point is the mean over the variants with that value of " + s.axes[a].key + "." : "");
  if (gnuplot.empty()) {
    fig.missing = "no gnuplot was given";
    return fig;
  }
  const std::vector<std::string> responses = KeyResponses(s);
  if (responses.empty()) {
    fig.missing = "no response has an analysable ANOVA";
    return fig;
  }
  const GnuplotWorkspace ws;
  const std::string png = figures + "/" + fig.name + ".png";
  const int columns = responses.size() == 1 ? 1 : 2, rows = (static_cast<int>(responses.size()) + 1) / 2;
  std::ostringstream gp;
  gp << "set terminal pngcairo noenhanced size " << 620 * columns << "," << 430 * rows
     << " font \"DejaVu Sans,10\"\nset output " << GnuplotString(PartialPath(png)) << "\nset encoding utf8\nset grid\n"
     << "set multiplot layout " << rows << "," << columns << "\nset xlabel " << GnuplotString(s.axes[a].key)
     << "\nset ylabel \"rejection rate\"\nset yrange [0:1.05]\n" << XTics(s.axes[a])
     << "set key outside right top vertical font \",8\"\n";
  for (std::size_t p = 0; p < responses.size(); ++p) {
    const std::string& response = responses[p];
    std::vector<std::string> sources;
    std::map<std::string, std::string> truth;
    for (const SweepRow& r : s.rows) {
      if (r.response != response || r.source.empty()) continue;
      if (std::find(sources.begin(), sources.end(), r.source) == sources.end()) sources.push_back(r.source);
      truth[r.source] = r.truth;
    }
    gp << "set title " << GnuplotString(response) << "\n";
    if (sources.empty()) {
      gp << "plot -1 notitle\n";
      continue;
    }
    std::ostringstream data;
    for (const std::string& source : sources) {
      const std::vector<double> power = Marginal(
          s, a, [&](const SweepRow& r) { return r.response == response && r.source == source; },
          [](const SweepRow& r) { return r.power; });
      data << "# " << source << "\n";
      for (std::size_t k = 0; k < power.size(); ++k) data << k << " " << GnuplotNumber(power[k]) << "\n";
      data << "\n\n";
    }
    const std::string file = ws.WriteFile("power_" + std::to_string(p) + ".dat", data.str());
    gp << "plot ";
    for (std::size_t i = 0; i < sources.size(); ++i) {
      const std::string title = sources[i] + (truth[sources[i]] == "null" ? " (null)" : "");
      gp << (i ? ", " : "") << GnuplotString(file) << " index " << i << " using 1:2 with linespoints pt 7 ps 0.7 lw 1.5 lc rgb "
         << Colour(i) << (truth[sources[i]] == "null" ? " dashtype 2" : "") << " title " << GnuplotString(title);
    }
    gp << "\n";
  }
  gp << "unset multiplot\n";
  const GnuplotRun run = RunGnuplot(gnuplot, ws, fig.name, gp.str(), png);
  fig.drawn = run.ok;
  fig.missing = run.error;
  return fig;
}

Figure DrawError(const SweepSummary& s, std::size_t a, const std::string& figures, const std::string& gnuplot) {
  Figure fig;
  fig.name = "sweep_error_" + std::to_string(a + 1);
  fig.title = "Error of the fitted noise terms against " + s.axes[a].key;
  fig.caption = "Relative bias mean(fit/truth − 1) and relative RMSE √mean((fit/truth − 1)²) of each fitted noise "
                "term over the flights of the variants, one line per term and axis" +
                std::string(s.axes.size() > 1 ? "; each point the mean over the variants with that value." : ".");
  std::vector<std::string> responses;
  for (const SweepRow& r : s.rows) {
    if (std::isfinite(r.rel_bias) && std::find(responses.begin(), responses.end(), r.response) == responses.end()) {
      responses.push_back(r.response);
    }
  }
  if (gnuplot.empty()) {
    fig.missing = "no gnuplot was given";
    return fig;
  }
  if (responses.empty()) {
    fig.missing = "no fitted term has a known truth (the noise component is not the only error component)";
    return fig;
  }
  const GnuplotWorkspace ws;
  const std::string png = figures + "/" + fig.name + ".png";
  std::ostringstream data;
  // One value per variant and response: the first row of each (variant, response) carries it.
  std::set<std::pair<int, std::string>> seen;
  std::vector<SweepRow> firsts;
  for (const SweepRow& r : s.rows) {
    if (seen.insert({r.variant, r.response}).second) firsts.push_back(r);
  }
  SweepSummary one = s;
  one.rows = firsts;
  for (const std::string& response : responses) {
    const auto keep = [&](const SweepRow& r) { return r.response == response; };
    const std::vector<double> bias = Marginal(one, a, keep, [](const SweepRow& r) { return r.rel_bias; });
    const std::vector<double> rmse = Marginal(one, a, keep, [](const SweepRow& r) { return r.rel_rmse; });
    data << "# " << response << "\n";
    for (std::size_t k = 0; k < bias.size(); ++k) data << k << " " << GnuplotNumber(bias[k]) << " " << GnuplotNumber(rmse[k]) << "\n";
    data << "\n\n";
  }
  const std::string file = ws.WriteFile("error.dat", data.str());
  std::ostringstream gp;
  gp << "set terminal pngcairo noenhanced size 1240,430 font \"DejaVu Sans,10\"\nset output "
     << GnuplotString(PartialPath(png)) << "\nset encoding utf8\nset grid\nset multiplot layout 1,2\nset xlabel "
     << GnuplotString(s.axes[a].key) << "\n" << XTics(s.axes[a]) << "set key outside right top vertical font \",8\"\n";
  for (int panel = 0; panel < 2; ++panel) {
    gp << "set title " << (panel == 0 ? "\"relative bias fit/truth - 1\"" : "\"relative RMSE\"") << "\nset ylabel "
       << (panel == 0 ? "\"bias\"" : "\"RMSE\"") << "\nplot ";
    for (std::size_t i = 0; i < responses.size(); ++i) {
      gp << (i ? ", " : "") << GnuplotString(file) << " index " << i << " using 1:" << (panel == 0 ? 2 : 3)
         << " with linespoints pt 7 ps 0.6 lw 1.2 lc rgb " << Colour(i) << " title " << GnuplotString(responses[i]);
    }
    gp << "\n";
  }
  gp << "unset multiplot\n";
  const GnuplotRun run = RunGnuplot(gnuplot, ws, fig.name, gp.str(), png);
  fig.drawn = run.ok;
  fig.missing = run.error;
  return fig;
}

constexpr const char* kStyle = R"css(
body { font-family: "DejaVu Sans", Helvetica, Arial, sans-serif; margin: 2em auto; max-width: 1400px;
       padding: 0 1.5em; color: #222; line-height: 1.45; }
h2 { border-bottom: 2px solid #1f77b4; padding-bottom: 0.15em; margin-top: 2em; }
table { border-collapse: collapse; margin: 0.5em 0 1em; font-size: 0.9em; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.55em; text-align: right; }
th { background: #eef3f8; }
td.text, th.text { text-align: left; }
td.power { background: #e3f1e3; }
td.typeone { background: #fde2e2; }
.missing { color: #a00; }
img { max-width: 100%; border: 1px solid #ddd; }
)css";

}  // namespace

std::string WriteSweepReport(const SweepSummary& s, const std::string& out_dir, const SweepReportOptions& options) {
  const fs::path dir(out_dir);
  std::error_code ec;
  fs::create_directories(dir / "figures", ec);
  if (ec) throw std::runtime_error("Cannot create '" + (dir / "figures").string() + "' (" + ec.message() + ").");
  std::vector<Figure> figures;
  for (std::size_t a = 0; a < s.axes.size(); ++a) {
    figures.push_back(DrawPower(s, a, (dir / "figures").string(), options.gnuplot));
    figures.push_back(DrawError(s, a, (dir / "figures").string(), options.gnuplot));
  }

  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>vodoe sweep: " << HtmlEscape(s.scenario)
    << "</title><style>" << kStyle << "</style></head><body>\n<h1>vodoe sweep: " << HtmlEscape(s.scenario) << "</h1>\n<p>"
    << s.variants.size() << " variants (" << (s.zip ? "axes paired, zip" : "grid of the axes") << "), " << s.campaigns
    << " Monte Carlo campaign" << (s.campaigns == 1 ? "" : "s") << " per variant. The numbers are in summary.csv and "
    << "summary.h5 beside this page.</p>\n<h2>Axes</h2>\n<table><tr><th class=\"text\">key</th><th class=\"text\">values</th></tr>\n";
  for (const doe::SweepAxis& a : s.axes) {
    std::string values;
    for (const std::string& v : a.values) values += (values.empty() ? "" : ", ") + v;
    h << "<tr><td class=\"text\">" << HtmlEscape(a.key) << "</td><td class=\"text\">" << HtmlEscape(values) << "</td></tr>\n";
  }
  h << "</table>\n<h2>Variants</h2>\n<table><tr><th class=\"text\">variant</th>";
  for (const doe::SweepAxis& a : s.axes) h << "<th>" << HtmlEscape(a.label) << "</th>";
  h << "<th>seed</th><th>flights</th><th>not completed</th><th>identifications failed</th></tr>\n";
  for (const SweepVariantInfo& v : s.variants) {
    const bool has_report = fs::exists(dir / v.name / "report.html", ec);
    h << "<tr><td class=\"text\">"
      << (has_report ? "<a href=\"" + HtmlEscape(v.name) + "/report.html\">" + HtmlEscape(v.name) + "</a>" : HtmlEscape(v.name))
      << "</td>";
    for (const std::string& value : v.values) h << "<td>" << HtmlEscape(value) << "</td>";
    h << "<td>" << v.seed << "</td><td>" << v.flights << "</td><td>" << v.not_completed << "</td><td>" << v.ident_failed
      << "</td></tr>\n";
  }
  h << "</table>\n<h2>Figures</h2>\n";
  for (const Figure& f : figures) {
    h << "<h3>" << HtmlEscape(f.title) << "</h3>\n";
    if (f.drawn) {
      h << "<img src=\"figures/" << f.name << ".png\" alt=\"" << HtmlEscape(f.title) << "\">\n";
    } else {
      h << "<p class=\"missing\">Not drawn: " << HtmlEscape(f.missing) << ".</p>\n";
    }
    h << "<p>" << HtmlEscape(f.caption) << "</p>\n";
  }
  h << "<h2>Rejection rates and errors per variant</h2>\n<p>Power (green) where the truth has the source's effect, "
       "type-I error (red) where it has not; ± is the Monte Carlo standard error √(p(1−p)/n). Bias and RMSE are "
       "relative (fit/truth − 1) and given where the truth is known.</p>\n<table><tr><th class=\"text\">variant</th>"
       "<th class=\"text\">response</th><th class=\"text\">source</th><th class=\"text\">truth</th><th>rate</th>"
       "<th>± se</th><th>campaigns</th><th>rel. bias</th><th>rel. RMSE</th></tr>\n";
  for (const SweepRow& r : s.rows) {
    const std::string cls = r.truth == "active" ? "power" : r.truth == "null" ? "typeone" : "";
    h << "<tr><td class=\"text\">" << HtmlEscape(s.variants[static_cast<std::size_t>(r.variant)].name)
      << "</td><td class=\"text\">" << HtmlEscape(r.response) << "</td><td class=\"text\">" << HtmlEscape(r.source)
      << "</td><td class=\"text\">" << r.truth << "</td><td" << (cls.empty() ? "" : " class=\"" + cls + "\"") << ">"
      << Num(r.power) << "</td><td>" << Num(r.mc_se, 2) << "</td><td>" << r.analysed << "</td><td>" << Num(r.rel_bias)
      << "</td><td>" << Num(r.rel_rmse) << "</td></tr>\n";
  }
  h << "</table>\n</body></html>\n";

  const fs::path html = dir / "report.html";
  WriteFileAtomically(html.string(), h.str(), "the report");
  return html.string();
}

}  // namespace vodoe::results
