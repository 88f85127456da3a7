#include "doe/augment_cells.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "doe/full_factorial_cells.h"
#include "sim/random_stream.h"

namespace vodoe::doe {
namespace {

// The stream of the curvature draws (kUser + 42; + 40 the pilot's truth draws, + 41 the added flights').
constexpr auto kCurvatureStream = static_cast<sim::StreamId>(static_cast<std::uint32_t>(sim::StreamId::kUser) + 42);

// The 2^k index of a cell whose factors are at two-level indices `levels`.
int CellIndex2k(const std::vector<int>& levels) {
  int c = 0;
  for (std::size_t f = 0; f < levels.size(); ++f) c |= levels[f] << f;
  return c;
}

AugmentCells Cells(const PilotData& pilot, const AugmentLevelSet* set) {
  const std::size_t k = pilot.factors.size();
  AugmentCells out;
  out.factors = pilot.factors;
  out.level_labels = pilot.level_labels;
  if (set != nullptr) {
    if (set->factor >= k) throw std::invalid_argument("NewLevelCells: the factor index is beyond the pilot's factors.");
    out.factor = static_cast<int>(set->factor);
    out.name = set->name;
    for (const std::string& l : set->labels) out.level_labels[set->factor].push_back(l);
  }
  std::vector<Factor> shape(k);
  for (std::size_t f = 0; f < k; ++f) shape[f].labels = out.level_labels[f];
  out.levels = FullFactorialCells(shape);
  out.pilot_cell.assign(std::size_t{1} << k, -1);
  std::uint32_t fresh = 1U << k;
  for (std::size_t c = 0; c < out.levels.size(); ++c) {
    const std::vector<int>& at = out.levels[c];
    const int level = set != nullptr ? at[set->factor] : 0;
    if (level < 2) {
      const int base = CellIndex2k(at);
      out.pilot_cell[static_cast<std::size_t>(base)] = static_cast<int>(c);
      out.stream_keys.push_back(static_cast<std::uint32_t>(base));
      out.from_low.push_back(base);
      out.from_high.push_back(base);
      out.position.push_back(0.0);
      out.new_level.push_back(-1);
      continue;
    }
    std::vector<int> low = at, high = at;
    low[set->factor] = 0;
    high[set->factor] = 1;
    const double x = set->values[static_cast<std::size_t>(level - 2)];
    out.stream_keys.push_back(fresh++);
    out.from_low.push_back(CellIndex2k(low));
    out.from_high.push_back(CellIndex2k(high));
    out.position.push_back((x - set->low) / (set->high - set->low));
    out.new_level.push_back(level - 2);
  }
  return out;
}

}  // namespace

AugmentCells PilotCells(const PilotData& pilot) { return Cells(pilot, nullptr); }

AugmentCells NewLevelCells(const PilotData& pilot, const AugmentLevelSet& set) { return Cells(pilot, &set); }

std::vector<double> ExtendLinearly(const AugmentCells& cells, const std::vector<double>& base) {
  std::vector<double> out(cells.levels.size());
  for (std::size_t c = 0; c < out.size(); ++c) {
    const double lo = base[static_cast<std::size_t>(cells.from_low[c])], hi = base[static_cast<std::size_t>(cells.from_high[c])];
    out[c] = cells.new_level[c] < 0 ? lo : lo + cells.position[c] * (hi - lo);
  }
  return out;
}

std::vector<double> ExtendVariances(const AugmentCells& cells, const std::vector<double>& base) {
  std::vector<double> out(cells.levels.size());
  for (std::size_t c = 0; c < out.size(); ++c) {
    const double lo = base[static_cast<std::size_t>(cells.from_low[c])], hi = base[static_cast<std::size_t>(cells.from_high[c])];
    const double t = cells.position[c];
    if (cells.new_level[c] < 0 || t <= 0.0) {
      out[c] = lo;
    } else if (t >= 1.0) {
      out[c] = hi;
    } else {
      out[c] = std::exp((1.0 - t) * std::log(lo) + t * std::log(hi));
    }
  }
  return out;
}

TruthDraw ExtendTruthDraw(const AugmentCells& cells, const TruthDraw& base, double curvature_sd, std::uint64_t seed,
                          std::uint32_t response, std::uint32_t draw, std::uint32_t set_index) {
  TruthDraw t;
  t.means = ExtendLinearly(cells, base.means);
  t.variances = ExtendVariances(cells, base.variances);
  if (cells.factor < 0 || curvature_sd == 0.0) return t;
  sim::RandomStream rng({.seed = seed, .design_point = response, .replicate = draw, .stream = kCurvatureStream,
                         .substream = set_index});
  const std::size_t new_levels = cells.level_labels[static_cast<std::size_t>(cells.factor)].size() - 2;
  std::vector<double> delta(new_levels);
  for (double& d : delta) d = curvature_sd * rng.Normal();
  for (std::size_t c = 0; c < t.means.size(); ++c) {
    if (cells.new_level[c] >= 0) t.means[c] += delta[static_cast<std::size_t>(cells.new_level[c])];
  }
  return t;
}

}  // namespace vodoe::doe
