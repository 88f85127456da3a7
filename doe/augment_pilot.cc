#include "doe/augment_pilot.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

namespace vodoe::doe {
namespace {

std::string Joined(const std::vector<std::string>& items) {
  std::string s;
  for (const std::string& i : items) s += (s.empty() ? "" : ", ") + i;
  return "[" + s + "]";
}

}  // namespace

PilotReading PilotFromResults(const CampaignResults& results, const Scenario& scenario,
                              const std::vector<std::string>& responses, const std::string& source) {
  const std::size_t k = scenario.factors.size();
  std::vector<std::string> want, have;
  for (const Factor& f : scenario.factors) {
    if (f.LevelCount() != 2) {
      throw std::invalid_argument(scenario.source + ": the augmentation of a pilot covers two-level factors only; factor '" +
                                  f.name + "' has " + std::to_string(f.LevelCount()) + " levels.");
    }
    want.push_back(f.name);
  }
  for (const Factor& f : results.design.factors) have.push_back(f.name);
  // Factor j of the pilot's run sheet for scenario factor f, and pilot level → scenario level.
  std::vector<std::size_t> column(k);
  std::vector<std::vector<int>> level_map(k);
  for (std::size_t f = 0; f < k; ++f) {
    const auto it = std::find(have.begin(), have.end(), want[f]);
    if (it == have.end() || have.size() != k) {
      throw std::invalid_argument(source + ": the pilot's factors " + Joined(have) + " are not the scenario's " + Joined(want) +
                                  " (" + scenario.source + "); augment a pilot flown with the scenario's factors.");
    }
    column[f] = static_cast<std::size_t>(it - have.begin());
    const Factor& theirs = results.design.factors[column[f]];
    for (const std::string& label : theirs.labels) {
      const auto l = std::find(scenario.factors[f].labels.begin(), scenario.factors[f].labels.end(), label);
      if (l == scenario.factors[f].labels.end() || theirs.labels.size() != 2) {
        throw std::invalid_argument(source + ": the pilot's levels of factor '" + want[f] + "' " + Joined(theirs.labels) +
                                    " are not the scenario's " + Joined(scenario.factors[f].labels) + " (" + scenario.source + ").");
      }
      level_map[f].push_back(static_cast<int>(l - scenario.factors[f].labels.begin()));
    }
  }
  const std::vector<std::string> names = ResponseNames(results.noise_model);
  std::vector<std::size_t> index;
  for (const std::string& r : responses) {
    const auto it = std::find(names.begin(), names.end(), r);
    if (it == names.end()) {
      throw std::invalid_argument(source + ": the response '" + r + "' is not one of the pilot's " + Joined(names) + ".");
    }
    index.push_back(static_cast<std::size_t>(it - names.begin()));
  }
  std::map<int, const DesignRun*> run_of;
  for (const DesignRun& r : results.design.runs) run_of[r.run] = &r;

  PilotReading out;
  PilotData& p = out.data;
  p.source = source;
  p.factors = want;
  for (const Factor& f : scenario.factors) p.level_labels.push_back(f.labels);
  p.responses = responses;
  p.values.assign(responses.size(), {});
  int campaigns = 0;
  for (const FlightResult& f : results.flights) {
    campaigns = std::max(campaigns, f.campaign + 1);
    if (f.campaign != 0) continue;
    const auto r = run_of.find(f.run);
    if (r == run_of.end()) {
      throw std::invalid_argument(source + ": flight " + FlightName(f) + " names run " + std::to_string(f.run) +
                                  ", which the pilot's run sheet does not have.");
    }
    bool usable = !r->second->center;
    std::vector<double> v;
    for (std::size_t j : index) {
      v.push_back(ResponseValue(f, results.noise_model, j));
      usable = usable && std::isfinite(v.back());
    }
    if (!usable) {
      ++out.left_out;
      continue;
    }
    int cell = 0;
    for (std::size_t fi = 0; fi < k; ++fi) {
      const int level = r->second->levels[column[fi]].level_index;
      cell |= level_map[fi][static_cast<std::size_t>(level)] << fi;
    }
    p.cells.push_back(cell);
    p.minutes.push_back(f.duration / 60.0);
    for (std::size_t j = 0; j < v.size(); ++j) p.values[j].push_back(v[j]);
  }
  out.campaigns = std::max(1, campaigns);
  if (p.cells.empty()) {
    throw std::invalid_argument(source + ": the pilot has no flight of campaign 0 with every named response " + Joined(responses) +
                                " (" + std::to_string(out.left_out) + " left out: centre points or failed fits).");
  }
  return out;
}

}  // namespace vodoe::doe
