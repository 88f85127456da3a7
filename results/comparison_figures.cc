#include "results/comparison_figures.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "results/gnuplot_figure.h"

namespace vodoe::results {

std::vector<std::string> DrawComparisonBoxplots(const doe::EstimatorComparison& c, const std::string& dir,
                                                const std::string& gnuplot) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("Cannot create the figure directory '" + dir + "' (" + ec.message() + ").");
  GnuplotWorkspace ws;
  std::vector<std::string> written;
  for (const doe::ComparedMetric& m : c.metrics) {
    // One row per value: estimator position (1-based) and value.
    std::ostringstream rows;
    int values = 0;
    for (std::size_t e = 0; e < c.estimators.size(); ++e) {
      for (std::size_t s = 0; s < c.sequences.size(); ++s) {
        const double v = m.values[s][e];
        if (!std::isfinite(v)) continue;
        char line[64];
        std::snprintf(line, sizeof line, "%zu %.17g ", e + 1, v);
        rows << line << GnuplotString(c.estimators[e]) << "\n";  // the box's label: gnuplot reads "…" in data
        ++values;
      }
    }
    if (values == 0) continue;
    std::string slug;
    for (char ch : m.name) slug += std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
    const std::string png = (fs::path(dir) / ("compare_" + slug + ".png")).string();
    const std::string data = ws.WriteFile("compare_" + slug + ".dat", rows.str());
    const std::string script =
        "set terminal pngcairo noenhanced size 720,480\nset output " + GnuplotString(PartialPath(png)) +
        "\nset style fill solid 0.25 border lc rgb '#1f5fa0'\nset style boxplot outliers pointtype 7\n"
        "set style data boxplot\nset boxwidth 0.5\nset grid ytics\nset key off\nset xrange [0.3:" +
        std::to_string(c.estimators.size()) + ".7]\nset ylabel " +
        GnuplotString(m.name + (m.unit.empty() ? "" : " (" + m.unit + ")")) + "\nset title " +
        GnuplotString(m.name + " over " + std::to_string(c.sequences.size()) + " sequences, per estimator") + "\nplot " +
        GnuplotString(data) + " using (1):2:(0.5):3 lc rgb '#1f5fa0', " + GnuplotString(data) +
        " using 1:2 with points pt 7 ps 0.8 lc rgb '#c03020'\n";
    const GnuplotRun run = RunGnuplot(gnuplot, ws, "compare_" + slug, script, png);
    if (!run.ok) throw std::runtime_error("The box plot of " + m.name + " was not drawn: " + run.error);
    written.push_back(png);
  }
  return written;
}

}  // namespace vodoe::results
