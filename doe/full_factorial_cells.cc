#include "doe/full_factorial_cells.h"

#include <cstddef>

namespace vodoe::doe {

std::vector<std::vector<int>> FullFactorialCells(const std::vector<Factor>& factors) {
  std::size_t count = 1;
  for (const Factor& f : factors) count *= static_cast<std::size_t>(f.LevelCount());
  std::vector<std::vector<int>> cells(count, std::vector<int>(factors.size(), 0));
  for (std::size_t c = 0; c < count; ++c) {
    std::size_t rest = c;
    for (std::size_t f = 0; f < factors.size(); ++f) {
      cells[c][f] = static_cast<int>(rest % static_cast<std::size_t>(factors[f].LevelCount()));
      rest /= static_cast<std::size_t>(factors[f].LevelCount());
    }
  }
  return cells;
}

}  // namespace vodoe::doe
