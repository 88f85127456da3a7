// The cells of an augmented campaign — the pilot's full 2^k design, or that design with one
// quantitative factor flown at new levels too (doe/augment_levels.h) — and what the pilot's fitted
// model says of a cell it never flew at a new level: the linear extension along the factor.
//
//   AugmentCells cells = NewLevelCells(pilot, set);           // or PilotCells(pilot): the 2^k
//   TruthDraw t = ExtendTruthDraw(cells, DrawPilotTruth(fit, seed, s, b), sd, seed, s, b, set_index);
//
// Cells. Standard order over every factor's levels (first factor fastest, doe/full_factorial_cells.h);
// the factor with new levels has the pilot's two first (indices 0, 1) and the new ones after them
// (2, 3, …, in the order given) — the order of the level indices does not change a contr.sum Type
// II or III F test. A cell of the 2^k keeps its index in the 2^k as its stream key, so that its
// added flights are the same numbers in every candidate (common random numbers); a new cell gets
// 2^k + j.
//
// The linear extension. Along factor f of values x₀ (pilot level 0) and x₁ (level 1) a cell at the
// new value x lies at t = (x − x₀)/(x₁ − x₀) between its two 2^k neighbours c₀ and c₁ (the same
// levels of the other factors): the fitted model's every term in f is linear in the coded value
// z = 2t − 1 (a two-level factor's column is its ±1 sign), so its mean there is the model
// evaluated at z, μ(x) = μ_c₀ + t (μ_c₁ − μ_c₀) — for 0 < t < 1 an interpolation, else an
// extrapolation of the straight line — plus the draw's departure δ from that line (curvature, one
// value per new level and draw, shared by the cells of that level: a quadratic term in f, whose
// interactions with the other factors the pilot cannot see either). δ ~ N(0, curvature_sd²);
// with curvature_sd = 0 the line is the assumption, and the power the new level buys is what
// the line buys. The prior turns "is the middle level worth flying" into a question the pilot's
// data cannot answer but the user's knowledge can: the k − 1 df test of f is sensitive to δ, its
// 1 df linear part is not.
// The variance at a new cell: inside the flown range log-linear between the neighbours' (log σ²
// = (1 − t) log σ²_c₀ + t log σ²_c₁: the spread of VO errors grows multiplicatively with height and
// darkness, and it equals the pooled value wherever both neighbours are pooled); outside it the
// nearest flown level's (two levels cannot support a trend of the spread beyond them, and an
// extrapolated trend towards 0 would buy power the campaign will not see). Flight minutes: linear
// in t from the neighbours' (as the main-effects prediction of an unflown 2^k cell), floored at 0.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "doe/augment_levels.h"
#include "doe/pilot_bootstrap.h"

namespace vodoe::doe {

struct AugmentCells {
  std::vector<std::string> factors;
  std::vector<std::vector<std::string>> level_labels;  // per factor: the pilot's two, then the new ones
  std::vector<std::vector<int>> levels;                // per cell: the level index of every factor
  std::vector<std::uint32_t> stream_keys;              // per cell: its 2^k index, or 2^k + j for a new cell
  std::vector<int> pilot_cell;                         // per 2^k cell: its index among these cells
  std::vector<int> from_low, from_high;                // per cell: its 2^k neighbours c₀, c₁ (itself twice for a 2^k cell)
  std::vector<double> position;                        // per cell: t (0 for a 2^k cell)
  std::vector<int> new_level;                          // per cell: index of its new level, −1 for a 2^k cell
  int factor = -1;                                     // the factor with new levels; −1 for the 2^k
  std::string name;                                    // "" for the 2^k, "height 1.5" with new levels
};

// The pilot's full 2^k (identity maps: the existing augmentation's cells).
AugmentCells PilotCells(const PilotData& pilot);
// The 2^k with factor `set.factor` flown at `set.values` too.
AugmentCells NewLevelCells(const PilotData& pilot, const AugmentLevelSet& set);

// Per cell: μ_c₀ + t (μ_c₁ − μ_c₀) of `base` (per 2^k cell) — means and flight minutes.
std::vector<double> ExtendLinearly(const AugmentCells& cells, const std::vector<double>& base);
// Per cell: log-linear between the neighbours inside the flown range, the nearest outside.
std::vector<double> ExtendVariances(const AugmentCells& cells, const std::vector<double>& base);

// Draw `draw` of response `response` extended to `cells`: means linearly plus δ per new level,
// δ ~ N(0, curvature_sd²) from a Philox stream keyed by (seed, response, draw, set_index) — the
// same δ for every cell of a level, independent of the pilot draw's numbers.
TruthDraw ExtendTruthDraw(const AugmentCells& cells, const TruthDraw& base, double curvature_sd, std::uint64_t seed,
                          std::uint32_t response, std::uint32_t draw, std::uint32_t set_index);

}  // namespace vodoe::doe
