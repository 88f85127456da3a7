// The `levels: {factor: level, …}` key of a cell entry (design.replicates.cells, flight.cells,
// studies.plan.search.flight_variants[].cells): which cells of the design an entry applies to.
#pragma once

#include <utility>
#include <vector>

#include "doe/factor.h"

namespace vodoe::doe {

class YamlReader;

// The entry's levels as (factor index, level index) pairs; an unknown factor or level throws
// ScenarioError at its key. A quantitative factor's level may be written as a number ("0.60").
std::vector<std::pair<int, int>> ParseCellLevels(const YamlReader& entry, const std::vector<Factor>& factors);

}  // namespace vodoe::doe
