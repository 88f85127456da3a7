// The mapping from a design run of a scenario to the simulator's input: the flight's height,
// TAV and yaw following from the factors the scenario names (flight.factors), the stream key
// (seed, design point, replicate), and the VO error generator's true parameters — the noise
// coefficients evaluated at the run's levels under the scenario's non-positive policy, the
// state-space matrices at the run's TAV.
//
//   Scenario s = LoadScenario("embedded:thesis");     // the embedded thesis scenario
//   Design d = BuildDesign(s.factors, s.design, s.seed);
//   sim::FlightSpec spec = MakeFlightSpec(s, d, d.runs[3]);
//   sim::FlightRecord r = sim::SimulateFlight(spec, s.simulation.flight);
//
// Cells are labelled "run K (height=1, tav=0.2, yf=no, light=100)" in messages and logs.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "doe/design.h"
#include "doe/scenario.h"
#include "sim/flight_simulator.h"

namespace vodoe::doe {

// The flight.cells entry (doe/scenario_sections.h) that sets the run's flight: the index of the
// last entry whose levels the run has, or −1 (the flight section).
int CellFlightIndex(const Scenario& scenario, const DesignRun& run);

// The flight settings the run flies: its flight.cells entry's, else the flight section's.
const sim::FlightOptions& FlightOptionsOf(const Scenario& scenario, const DesignRun& run);

// "run K (name=label, …)".
std::string CellLabel(const Design& design, const DesignRun& run);

// Factor values by name for the coefficient models: the numeric value of a quantitative
// factor, the level index (0, 1, …) of a qualitative one.
std::map<std::string, double> FactorValues(const Design& design, const DesignRun& run);

// Throws std::invalid_argument (naming the cell, coefficient and value) when a coefficient is
// non-positive without a policy, or when a named factor does not exist.
sim::FlightSpec MakeFlightSpec(const Scenario& scenario, const Design& design, const DesignRun& run);

// The cell of error_model.spectral whose levels the run has. Throws std::invalid_argument when
// none does or a cell names a factor the design lacks.
const SpectralCell& SpectralCellOf(const Scenario& scenario, const Design& design, const DesignRun& run);

// Every value the non-positive policy changes over the distinct design points of a design,
// for the run log and the results (one entry per coefficient, axis and cell).
std::vector<sim::CoefficientAdjustment> ListPolicyAdjustments(const Scenario& scenario, const Design& design);

}  // namespace vodoe::doe
