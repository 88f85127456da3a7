// The cells of a full factorial as level indices, in standard order (the first factor varying
// fastest): the base cells of a full design (doe/design.h) and the pilot cells of the design
// search's level sets (doe/design_search.h), which must agree cell for cell.
//
//   std::vector<std::vector<int>> cells = FullFactorialCells(factors);   // cells[c][f]: level of factor f
#pragma once

#include <vector>

#include "doe/factor.h"

namespace vodoe::doe {

// Π_f LevelCount(f) cells; cell c has level (c / Π_{g<f} L_g) mod L_f of factor f.
std::vector<std::vector<int>> FullFactorialCells(const std::vector<Factor>& factors);

}  // namespace vodoe::doe
