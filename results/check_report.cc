#include "results/check_report.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "results/atomic_file.h"
#include "results/gnuplot_figure.h"
#include "results/html_text.h"
#include "sim/vo_error/noise_coefficients.h"

namespace vodoe::results {
namespace {

namespace fs = std::filesystem;

std::string Format(const char* format, double v) {
  char b[64];
  std::snprintf(b, sizeof b, format, v);
  return b;
}

// A file-name-safe form of a cell label.
std::string Slug(const std::string& s) {
  std::string out;
  for (char c : s) out += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return out;
}

struct Band {
  double tau = 0, low = 0, median = 0, high = 0;
  int count = 0;
};

}  // namespace

ExportTable PredictiveCheckTable(const doe::PredictiveCheck& check) {
  ExportTable t;
  t.columns = {"flight", "cell", "quantity", "tau_s", "real", "low", "median", "high", "z", "inside"};
  auto row = [&](const doe::CheckedFlight& f, const std::string& quantity, double tau, const doe::CheckedValue& v) {
    t.rows.push_back({f.name, f.cell, quantity, std::isfinite(tau) ? ExportCell(tau) : ExportCell(), v.real, v.low, v.median,
                      v.high, v.z, static_cast<long long>(v.inside ? 1 : 0)});
  };
  for (const doe::CheckedFlight& f : check.flights) {
    for (int a = 0; a < 3; ++a) {
      const std::string axis = sim::kAxisNames[static_cast<std::size_t>(a)];
      for (std::size_t i = 0; i < f.tau[static_cast<std::size_t>(a)].size(); ++i) {
        row(f, "adev_" + axis, f.tau[static_cast<std::size_t>(a)][i], f.allan[static_cast<std::size_t>(a)][i]);
      }
      for (int k = 0; k < 5; ++k) {
        if (!f.term_checked[static_cast<std::size_t>(a)][static_cast<std::size_t>(k)]) continue;
        row(f, std::string(sim::kNoiseCoefficientNames[static_cast<std::size_t>(k)]) + "_" + axis, std::nan(""),
            f.terms[static_cast<std::size_t>(a)][static_cast<std::size_t>(k)]);
      }
    }
    row(f, "ate_rmse", std::nan(""), f.ate);
  }
  return t;
}

std::string WritePredictiveCheckPage(const doe::PredictiveCheck& check, const std::string& dir, const std::string& gnuplot) {
  const fs::path figures = fs::path(dir) / "figures";
  std::error_code ec;
  fs::create_directories(figures, ec);
  if (ec) throw std::runtime_error("Cannot create the directory '" + figures.string() + "' (" + ec.message() + ").");
  GnuplotWorkspace ws;
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>vodoe check: " << HtmlEscape(check.scenario)
       << "</title>\n<style>body{font-family:sans-serif;max-width:1200px;margin:2em auto;}table{border-collapse:collapse;}"
          "td,th{border:1px solid #ccc;padding:3px 8px;text-align:right;}img{max-width:100%;}"
          ".pass{color:#060;}.fail{color:#a00;}</style></head><body>\n";
  html << "<h1>Predictive check of " << HtmlEscape(check.scenario) << "</h1>\n";
  html << "<p class=\"" << (check.passed ? "pass" : "fail") << "\"><b>" << HtmlEscape(check.verdict) << "</b></p>\n";
  html << "<p>Every logged flight was simulated " << check.options.simulations
       << " times on its own pairs (times, MOCAP positions) with the scenario's error model and analysed as it was; a "
          "real value is inside when it lies in the central "
       << Format("%.0f", 100 * check.options.band)
       << " % of its copies. z = (ln real − mean ln copy) / sd: positive where the real flights lie above.</p>\n";
  html << "<table><tr><th>axis</th><th>Allan points</th><th>inside</th><th>fitted terms inside</th></tr>\n";
  for (int a = 0; a < 3; ++a) {
    html << "<tr><td>" << sim::kAxisNames[static_cast<std::size_t>(a)] << "</td><td>" << check.points[static_cast<std::size_t>(a)]
         << "</td><td>" << Format("%.1f %%", 100 * check.coverage[static_cast<std::size_t>(a)]) << "</td><td>"
         << Format("%.1f %%", 100 * check.terms_coverage[static_cast<std::size_t>(a)]) << "</td></tr>\n";
  }
  html << "</table>\n<p>ATE RMSE inside its band: " << Format("%.1f %%", 100 * check.ate_coverage) << " of the flights.</p>\n";

  for (const doe::CheckedCell& cell : check.cells) {
    const std::string axis = sim::kAxisNames[static_cast<std::size_t>(cell.axis)];
    // The band of the figure: the mean over the cell's flights of each end at each τ of the octave
    // grid (by index: the flights' τ differ slightly with their rates).
    std::map<std::size_t, Band> band;
    std::ostringstream real;
    for (const doe::CheckedFlight& f : check.flights) {
      if (f.cell != cell.cell) continue;
      const auto& taus = f.tau[static_cast<std::size_t>(cell.axis)];
      const auto& values = f.allan[static_cast<std::size_t>(cell.axis)];
      for (std::size_t i = 0; i < taus.size(); ++i) {
        Band& b = band[i];
        b.tau += taus[i];
        b.low += values[i].low;
        b.median += values[i].median;
        b.high += values[i].high;
        ++b.count;
        real << Format("%.9g", taus[i]) << " " << Format("%.9g", values[i].real) << "\n";
      }
      real << "\n\n";
    }
    std::ostringstream sim;
    for (const auto& [index, b] : band) {
      sim << Format("%.9g", b.tau / b.count) << " " << Format("%.9g", b.low / b.count) << " " << Format("%.9g", b.median / b.count) << " "
          << Format("%.9g", b.high / b.count) << "\n";
    }
    const std::string name = "check_" + Slug(cell.cell) + "_" + axis;
    const std::string png = (figures / (name + ".png")).string();
    const std::string sim_file = ws.WriteFile(name + "_band.dat", sim.str());
    const std::string real_file = ws.WriteFile(name + "_real.dat", real.str());
    const std::string script =
        "set terminal pngcairo noenhanced size 760,480\nset output " + GnuplotString(PartialPath(png)) +
        "\nset logscale xy\nset grid\nset key top left\nset xlabel 'tau (s)'\nset ylabel 'Allan deviation (m)'\nset title " +
        GnuplotString(cell.cell + ", axis " + axis + ": logged flights over the simulated band") + "\nplot " +
        GnuplotString(sim_file) + " using 1:2:4 with filledcurves lc rgb '#bcd4ec' title 'simulated " +
        Format("%.0f", 100 * check.options.band) + " % band', " + GnuplotString(sim_file) +
        " using 1:3 with lines lw 2 lc rgb '#1f5fa0' title 'simulated median', " + GnuplotString(real_file) +
        " using 1:2 with linespoints lc rgb '#c03020' pt 7 ps 0.5 title 'logged flights'\n";
    const GnuplotRun run = RunGnuplot(gnuplot, ws, name, script, png);
    html << "<h2>" << HtmlEscape(cell.cell) << ", axis " << axis << ": " << Format("%.0f %%", 100 * cell.coverage_all)
         << " of " << cell.points << " points inside</h2>\n";
    if (run.ok) {
      html << "<img src=\"figures/" << HtmlEscape(name) << ".png\" alt=\"" << HtmlEscape(cell.cell + " " + axis) << "\">\n";
    } else {
      html << "<p class=\"fail\">figure not drawn: " << HtmlEscape(run.error) << "</p>\n";
    }
    html << "<table><tr><th>τ (s)</th>";
    for (double t : cell.tau) html << "<td>" << Format("%.3g", t) << "</td>";
    html << "</tr><tr><th>mean z</th>";
    for (double z : cell.mean_z) html << "<td>" << Format("%+.2f", z) << "</td>";
    html << "</tr><tr><th>inside</th>";
    for (double c : cell.coverage) html << "<td>" << Format("%.0f %%", 100 * c) << "</td>";
    html << "</tr></table>\n";
  }
  html << "</body></html>\n";
  const std::string page = (fs::path(dir) / "check.html").string();
  WriteFileAtomically(page, html.str(), "the check page");
  return page;
}

}  // namespace vodoe::results
