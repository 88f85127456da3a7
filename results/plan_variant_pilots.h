// The planner's section of the design search's pages on its flight variants
// (studies.plan.search.flight_variants, doe/flight_variant_outcome.h): per variant its name, the
// settings it changes (keys and the cells they reach), one sentence on what it changes in cost
// and power (its best design against the scenario's flight's), and its pilot as a table — per
// cell of the full design the levels, what the cell flies over the flight section, the mean
// flight minutes, the pilot flights it holds (its own, or shared with an earlier variant that
// flies the cell the same), and each named response's cell mean and standard deviation.
//
//   WriteFlightVariantPilots(html, search);   // nothing without flight variants
#pragma once

#include <ostream>

#include "doe/design_search.h"

namespace vodoe::results {

// Writes the section (an <h2> and per variant an <h3>, a sentence and a table) into `html`;
// writes nothing when the search had no flight variants.
void WriteFlightVariantPilots(std::ostream& html, const doe::DesignSearch& search);

}  // namespace vodoe::results
