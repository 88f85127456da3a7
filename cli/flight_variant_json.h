// The JSON of the design search's flight variants (doe/flight_variant_outcome.h), the
// "flight_variants" array of `vodoe plan`'s plan.json (search mode, and the search beside listed
// candidates): per variant {"name","changes":[…],"summary","best":QUOTE,"base_design":QUOTE,
// "cells":[{"levels":{factor: label},"settings","minutes","pilot_flights","shared_with" (the
// variant whose flights the cell holds, null: its own),"responses":{NAME:{"mean","sd","values"}}}]};
// QUOTE = {"name","flights","cost","joint_low","joint_high","reaches"} or null. Unknown numbers are null.
#pragma once

#include <nlohmann/json.hpp>

#include "doe/design_search.h"

namespace vodoe::cli {

// An empty array when the search had no flight variants.
nlohmann::ordered_json FlightVariantsJson(const doe::DesignSearch& search);

// "flight variant NAME: SUMMARY" lines for the text output, one per variant ("" without variants).
std::string FlightVariantsText(const doe::DesignSearch& search);

}  // namespace vodoe::cli
