#include "results/report_pooled.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <vector>

#include "doe/pooled_flights.h"
#include "results/html_text.h"

namespace vodoe::results {
namespace {

std::string Num(double v) {
  if (!std::isfinite(v)) return "—";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.4g", v);
  return buffer;
}

std::string Escape(const std::string& s) { return HtmlEscape(s, Apostrophe::kEscape); }

// The trajectory quantities of the pooled statistics (the noise terms are in the tables above).
bool IsTrajectoryQuantity(const std::string& name) {
  for (const char* prefix : {"ate_rmse", "rot_ape_rmse", "sim3_scale", "rpe_", "evo_rpe_"}) {
    if (name.rfind(prefix, 0) == 0) return true;
  }
  return false;
}

}  // namespace

std::string PooledTrialsSection(const doe::CampaignResults& results) {
  for (const doe::FlightResult& f : results.flights) {
    if (f.status != "logged") return "";
  }
  if (results.flights.empty()) return "";
  const std::vector<doe::PooledCell> cells = doe::PoolCells(results);
  std::ostringstream h;
  h << "<section id=\"trials\"><h2>Trials pooled per cell</h2>\n"
    << "<p class=\"note\">Per cell of the design (one combination of factor levels; the whole campaign without a design), "
       "each trial's trajectory figures and their pool over the trials: mean ± sample sd (n − 1) and the number of "
       "trials that have the figure, as rpg_trajectory_evaluation's multi-trial tables. ATE and rotation APE: RMSE "
       "(m, deg); RPE: rpg's mean errors at the lengths every trial shares (m, deg); evo RPE: the RMSE of each "
       "ingest.evo_rpe setting.</p>\n";
  for (const doe::PooledCell& cell : cells) {
    std::vector<std::size_t> columns;
    for (std::size_t q = 0; q < cell.statistics.size(); ++q) {
      if (IsTrajectoryQuantity(cell.statistics[q].name) && cell.statistics[q].flights > 0) columns.push_back(q);
    }
    h << "<h3>" << (cell.levels.empty() ? std::string("All trials") : "Cell " + Escape(cell.levels)) << " ("
      << cell.flights.size() << " trial" << (cell.flights.size() == 1 ? "" : "s") << ")</h3>\n";
    if (columns.empty()) {
      h << "<p class=\"note\">No trajectory figure was computed for these trials.</p>\n";
      continue;
    }
    h << "<table><tr><th class=\"text\">trial</th>";
    for (std::size_t q : columns) {
      const doe::PooledStatistic& p = cell.statistics[q];
      h << "<th>" << Escape(p.name + (p.unit.empty() ? "" : " [" + p.unit + "]")) << "</th>";
    }
    h << "</tr>\n";
    for (std::size_t i : cell.flights) {
      const doe::FlightResult& f = results.flights[i];
      const std::vector<doe::PooledStatistic> own = doe::PoolFlights({f}, results.noise_model);
      h << "<tr><td class=\"text\">" << Escape(doe::FlightName(f)) << "</td>";
      for (std::size_t q : columns) {
        double v = std::nan("");
        for (const doe::PooledStatistic& p : own) {
          if (p.name == cell.statistics[q].name) v = p.mean;
        }
        h << "<td>" << Num(v) << "</td>";
      }
      h << "</tr>\n";
    }
    h << "<tr class=\"pooled\"><td class=\"text\"><b>mean ± sd (n)</b></td>";
    for (std::size_t q : columns) {
      const doe::PooledStatistic& p = cell.statistics[q];
      h << "<td><b>" << Num(p.mean) << (std::isfinite(p.sd) ? " ± " + Num(p.sd) : std::string()) << "</b> (" << p.flights
        << ")</td>";
    }
    h << "</tr>\n</table>\n";
  }
  h << "</section>\n";
  return h.str();
}

}  // namespace vodoe::results
