// The simulation sections of a scenario (`flight:`, `error_model:`), parsed into the option
// structs of sim/. Owned by the simulator work (issue 6); the scenario loader calls
// ParseSimulationSections on the root mapping.
#pragma once

namespace vodoe::doe {

class YamlReader;

struct SimulationSections {};

// Reads the `flight` and `error_model` keys of the scenario root (if present) into `sections`.
void ParseSimulationSections(const YamlReader& root, SimulationSections& sections);

}  // namespace vodoe::doe
