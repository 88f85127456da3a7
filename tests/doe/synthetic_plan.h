// The synthetic plan scenario of the planning tests (tests/doe/plan_test.cc,
// tests/doe/design_search_test.cc): a 2^2 design — height 1 or 2 m, and a camera 'a' or 'b' that
// changes nothing — of short flights at a fixed TAV; the noise is set per cell and only N differs,
// by height, on every axis: N = 1e-4 at 1 m and 1.25e-4 at 2 m, δ = 2.5e-5. The within-cell
// variance of the fitted N_x at this flight length is σ² ≈ 4.6e-11 (the pooled variance of the
// r = 3 pilot of 40 campaigns, `vodoe power` on this scenario), so δ²/σ² ≈ 13.5. The main effect
// of a two-level factor in the 4r runs has SS = 4r(δ/2)² = rδ², the noncentrality is λ(r) = 13.5 r,
// and the noncentral F power at α = 0.05 (Boost.Math) is
//   r = 1: main-effects model, F(1, 1):  0.22
//   r = 2: two-way model,      F(1, 4):  0.96
//   r = 3: two-way model,      F(1, 8):  1.00
// so r = 2 is the cheapest equal design that reaches 80 % power.
#pragma once

#include <string>

namespace vodoe::testing {

// The scenario with `plan_lines` (indented four spaces) as its studies.plan section.
inline std::string SyntheticPlanScenario(const std::string& plan_lines) {
  return "name: synthetic\n"
         "seed: 3\n"
         "factors:\n"
         "  - {name: height, unit: m, levels: [1, 2]}\n"
         "  - {name: cam, levels: ['a', 'b']}\n"
         "design: {type: full}\n"
         "flight:\n"
         "  physics_rate: 250\n"
         "  factors: {tav: '', yaw_following: '', fixed_tav: 1.0}\n"
         "  trajectory: {laps: 1, hover_time: 0.5, ground_time: 0.5, line_length: 0.5, climb_speed: 1.0,\n"
         "               cruise_speed: 1.0, ramp_time: 1.0}\n"
         "error_model:\n"
         "  noise:\n"
         "    source: cells\n"
         "    cells:\n"
         "      - {design_point: 0, N: [1.0e-4, 1.0e-4, 1.0e-4], K: [1.0e-3, 1.0e-3, 1.0e-3]}\n"
         "      - {design_point: 1, N: [1.25e-4, 1.25e-4, 1.25e-4], K: [1.0e-3, 1.0e-3, 1.0e-3]}\n"
         "      - {design_point: 2, N: [1.0e-4, 1.0e-4, 1.0e-4], K: [1.0e-3, 1.0e-3, 1.0e-3]}\n"
         "      - {design_point: 3, N: [1.25e-4, 1.25e-4, 1.25e-4], K: [1.0e-3, 1.0e-3, 1.0e-3]}\n"
         "analysis: {noise_model: nk}\n"
         "studies:\n"
         "  plan:\n" +
         plan_lines;
}

}  // namespace vodoe::testing
