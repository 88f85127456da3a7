#include "results/power_report.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "results/atomic_file.h"
#include "results/gnuplot_figure.h"
#include "results/html_text.h"

namespace vodoe::results {
namespace {

namespace fs = std::filesystem;

std::string Num(double v, int digits = 2) {
  if (!std::isfinite(v)) return "–";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}


// Distinguishable colours for the sources with an effect; greys for the null ones.
std::string Colour(std::size_t i, bool null) {
  static const char* const kColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b",
                                         "#e377c2", "#bcbd22", "#17becf", "#000000", "#aec7e8", "#98df8a"};
  static const char* const kGreys[] = {"#555555", "#888888", "#aaaaaa", "#333333", "#777777", "#999999"};
  return std::string("\"") + (null ? kGreys[i % std::size(kGreys)] : kColours[i % std::size(kColours)]) + "\"";
}

bool IsNull(const doe::SourcePower& s) { return s.truth == doe::TrueEffect::kNo; }

// The gnuplot commands of one response's panel pair: effects (power, target line) and null
// sources (type-I error, α line), each source's points offset a little so that bars do not hide
// each other.
void Panels(const doe::PowerStudy& study, const doe::ResponsePower& r, const GnuplotWorkspace& ws, std::size_t k,
            std::ostringstream& gp) {
  for (int pass = 0; pass < 2; ++pass) {
    const bool null = pass == 1;
    std::vector<const doe::SourcePower*> sources;
    for (const doe::SourcePower& s : r.sources) {
      if (IsNull(s) == null) sources.push_back(&s);
    }
    double top = 1.05;
    if (null) {
      top = 2.0 * study.alpha;
      for (const doe::SourcePower* s : sources) {
        for (const doe::PowerPoint& p : s->points) {
          if (std::isfinite(p.mc_high)) top = std::max(top, p.mc_high);
        }
      }
      top = std::min(1.05, top * 1.1);
    }
    std::ostringstream data;
    for (const doe::SourcePower* s : sources) {
      data << "# " << s->source << "\n";
      for (const doe::PowerPoint& p : s->points) {
        data << p.replicates << " " << GnuplotNumber(p.mc_power) << " " << GnuplotNumber(p.mc_low) << " " << GnuplotNumber(p.mc_high) << " "
             << GnuplotNumber(p.power) << "\n";
      }
      data << "\n\n";
    }
    const std::string file = ws.WriteFile("power_" + std::to_string(k) + "_" + std::to_string(pass) + ".dat", data.str());
    gp << "set title " << GnuplotString(r.response + (null ? ": null sources (type-I error)" : ": sources with an effect"))
       << "\nset ylabel " << GnuplotString(null ? "rejection rate" : "power") << "\nset yrange [0:" << GnuplotNumber(top) << "]\n"
       << "unset arrow\nset arrow 1 from graph 0, first " << (null ? study.alpha : study.target) << " to graph 1, first "
       << (null ? study.alpha : study.target) << " nohead dashtype 2 lc rgb \"gray30\"\n";
    if (sources.empty()) {
      gp << "set label 1 " << GnuplotString(null ? "no null source" : "no source with an effect")
         << " at graph 0.5, graph 0.5 center\nplot -1 notitle\nunset label 1\n";
      continue;
    }
    gp << "plot ";
    const double spread = 0.3 / static_cast<double>(std::max<std::size_t>(sources.size(), 1));
    for (std::size_t i = 0; i < sources.size(); ++i) {
      const double offset = (static_cast<double>(i) - 0.5 * static_cast<double>(sources.size() - 1)) * spread;
      gp << (i ? ", " : "") << GnuplotString(file) << " index " << i << " using ($1+" << GnuplotNumber(offset)
         << "):2:3:4 with yerrorbars pt 7 ps 0.8 lw 1.2 lc rgb " << Colour(i, null) << " title "
         << GnuplotString(sources[i]->source) << ", " << GnuplotString(file) << " index " << i
         << " using 1:5 with lines lw 1.5 dashtype " << (null ? 3 : 1) << " lc rgb " << Colour(i, null) << " notitle";
    }
    gp << "\n";
  }
}

constexpr const char* kStyle = R"css(
body { font-family: "DejaVu Sans", Helvetica, Arial, sans-serif; margin: 2em auto; max-width: 1300px;
       padding: 0 1.5em; color: #222; line-height: 1.45; }
h2 { border-bottom: 2px solid #1f77b4; padding-bottom: 0.15em; margin-top: 2em; }
table { border-collapse: collapse; margin: 0.5em 0 1em; font-size: 0.9em; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.55em; text-align: right; }
th { background: #eef3f8; }
td.text, th.text { text-align: left; }
td.reached { background: #e3f1e3; }
td.flagged { background: #fdecea; }
p.summary { font-size: 1.1em; background: #fff3cd; padding: 0.6em; }
.missing { color: #a00; }
p.flag { background: #fdecea; padding: 0.3em 0.6em; font-size: 0.9em; }
img { max-width: 100%; border: 1px solid #ddd; }
)css";

std::string FileSafe(const std::string& name) {
  std::string out;
  for (char c : name) out += std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' ? c : '_';
  return out;
}

std::string Rate(const doe::RejectionCount& c) {
  if (c.analysed == 0) return "–";
  const doe::Interval w = doe::WilsonInterval(c.rejected, c.analysed);
  return Num(static_cast<double>(c.rejected) / c.analysed) + " [" + Num(w.low) + ", " + Num(w.high) + "]";
}

}  // namespace

std::string DrawPowerCurves(const doe::PowerStudy& study, const std::vector<const doe::ResponsePower*>& shown,
                            const std::string& png, const std::string& gnuplot) {
  if (gnuplot.empty()) return "no gnuplot was given";
  if (shown.empty()) return "no response was studied";
  const GnuplotWorkspace ws;
  const int rows = static_cast<int>(shown.size());
  std::ostringstream gp;
  gp << "set terminal pngcairo noenhanced size 1240," << 400 * rows << " font \"DejaVu Sans,10\"\nset output "
     << GnuplotString(PartialPath(png)) << "\nset encoding utf8\nset grid\nset multiplot layout " << rows << ",2\n"
     << "set xlabel \"replicates per cell\"\nset xrange [" << study.replicates.front() - 0.5 << ":"
     << study.replicates.back() + 0.5 << "]\nset xtics 1\nset key outside right top vertical font \",8\"\n";
  for (std::size_t k = 0; k < shown.size(); ++k) Panels(study, *shown[k], ws, k, gp);
  gp << "unset multiplot\n";
  const GnuplotRun run = RunGnuplot(gnuplot, ws, "power_curves", gp.str(), png);
  return run.ok ? std::string() : run.error;
}

std::string WritePowerReport(const doe::PowerStudy& study, const std::string& test, const std::string& out_dir,
                             const std::string& gnuplot) {
  const fs::path dir(out_dir);
  std::error_code ec;
  fs::create_directories(dir / "figures", ec);
  if (ec) throw std::runtime_error("Cannot create '" + (dir / "figures").string() + "' (" + ec.message() + ").");
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>vodoe power: " << HtmlEscape(study.scenario)
    << "</title><style>" << kStyle << "</style></head><body>\n<h1>vodoe power: " << HtmlEscape(study.scenario) << "</h1>\n";
  // The summary: what reaches the target, and the spurious-effect risk of each design size.
  int effects = 0, reached = 0, flagged = 0;
  for (const doe::ResponsePower& r : study.responses) {
    for (const doe::SourcePower& s : r.sources) {
      if (s.truth == doe::TrueEffect::kYes) {
        ++effects;
        reached += s.mc_needed > 0 ? 1 : 0;
      }
      for (const doe::PowerPoint& p : s.points) flagged += p.null_check.computed && p.null_check.flagged ? 1 : 0;
    }
  }
  h << "<p class=\"summary\">" << reached << " of the " << effects << " sources with a true effect reach power "
    << Num(study.target) << " within r ≤ " << study.replicates.back() << " (Monte Carlo). Chance that a campaign reports "
    << "at least one null source as significant:";
  for (std::size_t i = 0; i < study.any_null.size(); ++i) {
    h << (i ? ";" : "") << " r = " << study.replicates[i] << ": " << Rate(study.any_null[i]);
  }
  h << ". " << flagged << " null-source rate" << (flagged == 1 ? " is" : "s are") << " flagged (below).</p>\n"
    << "<p>" << HtmlEscape(test) << " at α = " << Num(study.alpha, 3) << "; " << study.campaigns
    << " Monte Carlo campaigns per replicate count (" << study.flights << " flights simulated); models:";
  for (std::size_t i = 0; i < study.replicates.size(); ++i) {
    h << " r = " << study.replicates[i] << " " << HtmlEscape(study.models[i]) << " (error df " << Num(study.error_df[i], 0) << ")"
      << (i + 1 < study.replicates.size() ? "," : ".");
  }
  h << " Points: the Monte Carlo rate with its Wilson 95 % interval; lines: the analytic noncentral-F power from the "
       "pilot (the r = "
    << study.pilot_replicates << " flights). A null source has no effect in the generator's truth: its rate is the "
       "type-I error, drawn against α (dashed); the sources with an effect against the target power.</p>\n";
  h << "<h2>Spurious-effect risk</h2>\n<table><tr><th>replicates per cell</th><th>campaigns analysed</th>"
       "<th>P(≥ 1 null source significant) [Wilson 95 %]</th></tr>\n";
  for (std::size_t i = 0; i < study.any_null.size(); ++i) {
    h << "<tr><td>" << study.replicates[i] << "</td><td>" << study.any_null[i].analysed << "</td><td>"
      << Rate(study.any_null[i]) << "</td></tr>\n";
  }
  h << "</table>\n<p>A null source is flagged when the Wilson interval of its rejection rate excludes α, with its cause: "
       "<i>test miscalibrated</i> when the test also rejects too often (or too rarely) on cell-centred data, where every "
       "cell keeps its spread and loses its mean; <i>estimator artefact</i> when the fitted cell means differ along the "
       "source although the true ones do not — a valid test then finds a difference of the estimator, not an effect on "
       "the VO noise. "
    << HtmlEscape(doe::ArtefactCause()) << "</p>\n";
  for (const doe::ResponsePower& r : study.responses) {
    h << "<h2>" << HtmlEscape(r.response) << "</h2>\n";
    if (!r.error.empty()) h << "<p class=\"missing\">" << HtmlEscape(r.error) << ".</p>\n";
    const std::string png_name = "power_" + FileSafe(r.response) + ".png";
    const std::string missing = DrawPowerCurves(study, {&r}, (dir / "figures" / png_name).string(), gnuplot);
    if (missing.empty()) {
      h << "<img src=\"figures/" << png_name << "\" alt=\"power of every source of " << HtmlEscape(r.response)
        << " against the replicates per cell\">\n";
    } else {
      h << "<p class=\"missing\">Figure not drawn: " << HtmlEscape(missing) << ".</p>\n";
    }
    h << "<table><tr><th class=\"text\">source</th><th class=\"text\">true effect</th>";
    for (int rr : study.replicates) h << "<th>r = " << rr << ": MC [95 %] / analytic</th>";
    h << "<th>needed r (MC / analytic)</th></tr>\n";
    for (const doe::SourcePower& s : r.sources) {
      h << "<tr><td class=\"text\">" << HtmlEscape(s.source) << "</td><td class=\"text\">" << doe::TrueEffectName(s.truth)
        << "</td>";
      for (const doe::PowerPoint& p : s.points) {
        const bool flag = p.null_check.computed && p.null_check.flagged;
        const bool ok = !IsNull(s) && std::isfinite(p.mc_power) && p.mc_power >= study.target;
        h << "<td" << (flag ? " class=\"flagged\"" : ok ? " class=\"reached\"" : "") << ">";
        if (p.in_model) {
          h << Num(p.mc_power) << " [" << Num(p.mc_low) << ", " << Num(p.mc_high) << "] / " << Num(p.power);
        } else {
          h << "–";
        }
        h << "</td>";
      }
      h << "<td>" << (s.mc_needed ? std::to_string(s.mc_needed) : "&gt;") << " / "
        << (s.analytic_needed ? std::to_string(s.analytic_needed) : "&gt;") << "</td></tr>\n";
    }
    h << "</table>\n";
    for (const doe::SourcePower& s : r.sources) {
      for (const doe::PowerPoint& p : s.points) {
        if (p.null_check.computed && p.null_check.flagged) {
          h << "<p class=\"flag\">r = " << p.replicates << ": " << HtmlEscape(p.null_check.explanation) << "</p>\n";
        }
      }
    }
  }
  h << "</body></html>\n";
  const fs::path html = dir / "power.html";
  WriteFileAtomically(html.string(), h.str(), "the power page");
  return html.string();
}

}  // namespace vodoe::results
