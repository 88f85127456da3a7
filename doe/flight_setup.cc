#include "doe/flight_setup.h"

#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

namespace vodoe::doe {

namespace {

// The index of the factor called `name`, or −1 if `name` is empty or no factor has it.
int FindFactor(const Design& d, const std::string& name) {
  if (name.empty()) return -1;
  for (std::size_t i = 0; i < d.factors.size(); ++i) {
    if (d.factors[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

double NumericLevel(const Design& d, const DesignRun& run, int index, const char* what) {
  const Factor& f = d.factors[index];
  const FactorSetting& s = run.levels[index];
  if (!f.IsQuantitative() || !std::isfinite(s.value)) {
    throw std::invalid_argument("The factor '" + f.name + "' sets the flight's " + what +
                                " but is not quantitative (level '" + s.label + "'); flight.factors must name a numeric factor.");
  }
  return s.value;
}

// Whether the run has every level the spectral cell names (a quantitative factor by value).
bool CellMatches(const Design& d, const DesignRun& run, const SpectralCell& cell, const std::string& where) {
  for (const auto& [name, level] : cell.levels) {
    const int i = FindFactor(d, name);
    if (i < 0) {
      throw std::invalid_argument("error_model.spectral: a cell names the factor '" + name + "', which " + where +
                                  " does not have.");
    }
    const Factor& f = d.factors[static_cast<std::size_t>(i)];
    const FactorSetting& s = run.levels[static_cast<std::size_t>(i)];
    if (f.IsQuantitative()) {
      char* end = nullptr;
      const double v = std::strtod(level.c_str(), &end);
      if (end == level.c_str() || *end != '\0') {
        throw std::invalid_argument("error_model.spectral: the level '" + level + "' of the quantitative factor '" + name +
                                    "' is not a number.");
      }
      if (v != s.value) return false;
    } else if (s.label != level) {
      return false;
    }
  }
  return true;
}

}  // namespace

const SpectralCell& SpectralCellOf(const Scenario& scenario, const Design& d, const DesignRun& run) {
  const std::vector<SpectralCell>& cells = scenario.simulation.error_model.spectral_cells;
  for (const SpectralCell& c : cells) {
    if (CellMatches(d, run, c, "the scenario")) return c;
  }
  throw std::invalid_argument("error_model.spectral has no cell for " + CellLabel(d, run) + " (" +
                              std::to_string(cells.size()) + " cells; each names the levels it applies to).");
}

int CellFlightIndex(const Scenario& scenario, const DesignRun& run) {
  const std::vector<CellFlightSettings>& cells = scenario.simulation.cell_flights;
  for (int i = static_cast<int>(cells.size()) - 1; i >= 0; --i) {
    bool match = true;
    for (const auto& [factor, level] : cells[static_cast<std::size_t>(i)].levels) {
      match = match && factor >= 0 && static_cast<std::size_t>(factor) < run.levels.size() &&
              run.levels[static_cast<std::size_t>(factor)].level_index == level;
    }
    if (match) return i;
  }
  return -1;
}

const sim::FlightOptions& FlightOptionsOf(const Scenario& scenario, const DesignRun& run) {
  const int i = CellFlightIndex(scenario, run);
  return i < 0 ? scenario.simulation.flight : scenario.simulation.cell_flights[static_cast<std::size_t>(i)].flight;
}

std::string CellLabel(const Design& d, const DesignRun& run) {
  std::ostringstream s;
  s << "run " << run.run << " (";
  for (std::size_t i = 0; i < d.factors.size() && i < run.levels.size(); ++i) {
    s << (i ? ", " : "") << d.factors[i].name << "=" << run.levels[i].label;
  }
  s << ")";
  return s.str();
}

std::map<std::string, double> FactorValues(const Design& d, const DesignRun& run) {
  std::map<std::string, double> values;
  for (std::size_t i = 0; i < d.factors.size() && i < run.levels.size(); ++i) {
    const FactorSetting& s = run.levels[i];
    values[d.factors[i].name] = d.factors[i].IsQuantitative() ? s.value : static_cast<double>(s.level_index);
  }
  return values;
}

sim::FlightSpec MakeFlightSpec(const Scenario& scenario, const Design& d, const DesignRun& run) {
  const FlightFactorNames& names = scenario.simulation.factors;
  const ErrorModelSection& em = scenario.simulation.error_model;
  sim::FlightSpec spec;
  spec.cell = CellLabel(d, run);
  spec.key.seed = scenario.seed;
  spec.key.design_point = static_cast<std::uint32_t>(run.design_point);
  spec.key.replicate = static_cast<std::uint32_t>(run.replicate);

  const int h = FindFactor(d, names.height), t = FindFactor(d, names.tav), y = FindFactor(d, names.yaw_following);
  spec.height = h >= 0 ? NumericLevel(d, run, h, "height") : names.fixed_height;
  spec.tav = t >= 0 ? NumericLevel(d, run, t, "TAV") : names.fixed_tav;
  if (y >= 0) {
    const FactorSetting& s = run.levels[y];
    spec.yaw_following = d.factors[y].IsQuantitative() ? s.value != 0.0 : s.label == names.yaw_following_on;
  } else {
    spec.yaw_following = names.fixed_yaw_following;
  }

  sim::VoErrorParameters& e = spec.error;
  e.rate = FlightOptionsOf(scenario, run).vo.rate;
  e.use_noise = em.use_noise;
  e.use_state_space = em.use_state_space;
  e.use_physical = em.use_physical;
  e.state_space_input_is_truth = em.state_space_input_is_truth;
  e.physical = em.physical;
  if (em.use_noise) {
    sim::EvaluatedNoise noise;
    if (em.noise_source == ErrorModelSection::NoiseSource::kCells) {
      const CellNoiseCoefficients* found = nullptr;
      for (const auto& c : em.cells) {
        if (c.design_point == run.design_point) found = &c;
      }
      if (!found) {
        throw std::invalid_argument("error_model.noise.cells gives no coefficients for design point " +
                                    std::to_string(run.design_point) + " of " + spec.cell + ".");
      }
      noise = sim::ApplyNonPositivePolicy(found->coefficients, em.policy, spec.cell);
    } else {
      std::map<std::string, double> values = FactorValues(d, run);
      // Named flight inputs are available to the models even when fixed.
      values.emplace(names.height.empty() ? "height" : names.height, spec.height);
      values.emplace(names.tav.empty() ? "tav" : names.tav, spec.tav);
      noise = sim::EvaluateNoiseModels(em.noise_models, values, spec.yaw_following, em.policy, spec.cell);
    }
    e.noise = noise.coefficients;
    e.adjustments = noise.adjustments;
  }
  if (em.use_spectral) {
    e.use_spectral = true;
    e.spectral = SpectralCellOf(scenario, d, run).model;
  }
  if (em.use_state_space) {
    double v = spec.tav;
    if (em.state_space.variable != names.tav) {
      const int i = FindFactor(d, em.state_space.variable);
      if (i < 0) {
        throw std::invalid_argument("error_model.state_space.variable '" + em.state_space.variable +
                                    "' is not a factor of the scenario.");
      }
      v = NumericLevel(d, run, i, "state-space variable");
    }
    try {
      e.state_space = em.state_space.At(v);
    } catch (const std::invalid_argument& ex) {
      throw std::invalid_argument("At " + spec.cell + ": " + ex.what());
    }
  }
  return spec;
}

std::vector<sim::CoefficientAdjustment> ListPolicyAdjustments(const Scenario& scenario, const Design& d) {
  std::vector<sim::CoefficientAdjustment> all;
  std::set<int> seen;
  for (const DesignRun& run : d.runs) {
    if (!seen.insert(run.design_point).second) continue;
    const sim::FlightSpec spec = MakeFlightSpec(scenario, d, run);
    all.insert(all.end(), spec.error.adjustments.begin(), spec.error.adjustments.end());
  }
  return all;
}

}  // namespace vodoe::doe
