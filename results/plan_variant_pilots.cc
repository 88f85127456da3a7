#include "results/plan_variant_pilots.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "results/html_text.h"

namespace vodoe::results {
namespace {

std::string Num(double v, int digits = 3) {
  if (!std::isfinite(v)) return "–";
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

// "height 1 m, tav 0.2": the cell's levels.
std::string CellName(const doe::SearchPilot& p, std::size_t cell) {
  std::string out;
  for (std::size_t f = 0; f < p.factors.size(); ++f) {
    const int level = p.levels[cell][f];
    out += (out.empty() ? "" : ", ") + p.factors[f] + " " + p.level_labels[f][static_cast<std::size_t>(level)];
  }
  return out;
}

}  // namespace

void WriteFlightVariantPilots(std::ostream& h, const doe::DesignSearch& s) {
  const std::vector<doe::FlightVariantOutcome>& variants = s.variant_outcomes;
  if (variants.empty() || variants.size() != s.variant_pilots.size()) return;
  h << "<h2>Flight variants and their pilots</h2>\n<p>The search priced and screened every design under each flight "
       "setting of <code>studies.plan.search.flight_variants</code>, from a pilot of "
    << s.pilot_flights
    << " flights per cell flown under that setting; a cell a variant flies as an earlier variant does holds that "
       "variant's flights (shared, flown once). Rows shaded: the cells a variant flies otherwise than the scenario. "
       "Costs and joint powers below are the analytic screening's (lower–upper bound), before the Monte Carlo of the "
       "finalists.</p>\n";
  const std::vector<std::string>& base_settings = variants.front().cell_settings;
  for (std::size_t v = 0; v < variants.size(); ++v) {
    const doe::FlightVariantOutcome& o = variants[v];
    const doe::SearchPilot& p = s.variant_pilots[v];
    h << "<h3>" << (v == 0 ? std::string("Variant 0: ") : "Variant " + std::to_string(v) + ": ") << HtmlEscape(o.name)
      << "</h3>\n<p>";
    if (o.changes.empty()) {
      h << "Flies the scenario's flight section and <code>flight.cells</code> as written.";
    } else {
      h << "Changes: ";
      for (std::size_t i = 0; i < o.changes.size(); ++i) h << (i ? "; " : "") << HtmlEscape(o.changes[i]);
      h << ".";
    }
    h << "</p>\n<p class=\"verdict\">" << HtmlEscape(o.summary) << "</p>\n";
    h << "<table><tr><th class=\"text\">cell</th><th class=\"text\">flies over the flight section</th>"
      << "<th>flight minutes</th><th class=\"text\">pilot flights</th>";
    for (const std::string& r : p.responses) h << "<th>" << HtmlEscape(r) << " mean</th><th>" << HtmlEscape(r) << " sd</th>";
    h << "</tr>\n";
    for (std::size_t c = 0; c < p.minutes.size(); ++c) {
      const bool changed = c < o.cell_settings.size() && c < base_settings.size() && o.cell_settings[c] != base_settings[c];
      const int owner = c < o.same_as.size() ? o.same_as[c] : static_cast<int>(v);
      std::string flights = std::to_string(s.pilot_flights);
      if (owner != static_cast<int>(v) && owner >= 0 && static_cast<std::size_t>(owner) < variants.size()) {
        flights += ", shared with '" + variants[static_cast<std::size_t>(owner)].name + "'";
      } else {
        flights += ", own";
      }
      const std::string settings = c < o.cell_settings.size() && !o.cell_settings[c].empty() ? o.cell_settings[c] : "—";
      h << "<tr" << (changed ? " style=\"background: #fdf3d8\"" : "") << "><td class=\"text\">" << HtmlEscape(CellName(p, c))
        << "</td><td class=\"text\">" << HtmlEscape(settings) << "</td><td>" << Num(p.minutes[c]) << "</td><td class=\"text\">"
        << HtmlEscape(flights) << "</td>";
      for (std::size_t r = 0; r < p.responses.size(); ++r) {
        // A cell whose fits failed on some flights says on how many values its mean stands.
        const int n = p.counts[r][c];
        h << "<td>" << Num(p.means[r][c]) << (n < s.pilot_flights ? " (" + std::to_string(n) + " values)" : std::string())
          << "</td><td>" << Num(std::sqrt(p.variances[r][c])) << "</td>";
      }
      h << "</tr>\n";
    }
    h << "</table>\n";
  }
}

}  // namespace vodoe::results
