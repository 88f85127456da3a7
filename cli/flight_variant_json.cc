#include "cli/flight_variant_json.h"

#include <cmath>

namespace vodoe::cli {
namespace {

nlohmann::ordered_json Number(double x) {
  return std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json(nullptr);
}

nlohmann::ordered_json QuoteJson(const doe::VariantDesignQuote& q) {
  if (!q.found) return nullptr;
  return {{"name", q.name}, {"flights", q.flights}, {"cost", Number(q.cost)}, {"joint_low", Number(q.joint_low)},
          {"joint_high", Number(q.joint_high)}, {"reaches", q.reaches}};
}

}  // namespace

nlohmann::ordered_json FlightVariantsJson(const doe::DesignSearch& s) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  if (s.variant_outcomes.size() != s.variant_pilots.size()) return out;
  for (std::size_t v = 0; v < s.variant_outcomes.size(); ++v) {
    const doe::FlightVariantOutcome& o = s.variant_outcomes[v];
    const doe::SearchPilot& p = s.variant_pilots[v];
    nlohmann::ordered_json cells = nlohmann::ordered_json::array();
    for (std::size_t c = 0; c < p.minutes.size(); ++c) {
      nlohmann::ordered_json levels = nlohmann::ordered_json::object(), responses = nlohmann::ordered_json::object();
      for (std::size_t f = 0; f < p.factors.size(); ++f) {
        levels[p.factors[f]] = p.level_labels[f][static_cast<std::size_t>(p.levels[c][f])];
      }
      for (std::size_t r = 0; r < p.responses.size(); ++r) {
        responses[p.responses[r]] = {{"mean", Number(p.means[r][c])}, {"sd", Number(std::sqrt(p.variances[r][c]))},
                                     {"values", p.counts[r][c]}};
      }
      const int owner = c < o.same_as.size() ? o.same_as[c] : static_cast<int>(v);
      const bool shared = owner != static_cast<int>(v) && owner >= 0 && static_cast<std::size_t>(owner) < s.variant_outcomes.size();
      cells.push_back({{"levels", levels},
                       {"settings", c < o.cell_settings.size() ? o.cell_settings[c] : std::string()},
                       {"minutes", Number(p.minutes[c])},
                       {"pilot_flights", s.pilot_flights},
                       {"shared_with", shared ? nlohmann::ordered_json(s.variant_outcomes[static_cast<std::size_t>(owner)].name)
                                              : nlohmann::ordered_json(nullptr)},
                       {"responses", responses}});
    }
    out.push_back({{"name", o.name}, {"changes", o.changes}, {"summary", o.summary}, {"best", QuoteJson(o.best)},
                   {"base_design", QuoteJson(o.base_design)}, {"cells", cells}});
  }
  return out;
}

std::string FlightVariantsText(const doe::DesignSearch& s) {
  std::string out;
  for (const doe::FlightVariantOutcome& o : s.variant_outcomes) out += "flight variant '" + o.name + "': " + o.summary + "\n";
  return out;
}

}  // namespace vodoe::cli
