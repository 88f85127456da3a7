// A small campaign for the tests that fly whole campaigns (tests/doe/campaign_runner_test.cc,
// tests/cli/run_cli_test.cc): a 2^2 full factorial (height 1 or 2 m, TAV 0.4 or 0.6 rad/s) of
// short flights — one lap, short lines, hovers and ramps, 250 Hz physics: 20–30 s and 300–450 VO
// samples each, enough for eight octave τ and a 10-block-row identification — with per-cell
// noise coefficients: N doubles with height, K with TAV.
#pragma once

namespace vodoe::testing {

inline constexpr const char* kSmallCampaignYaml =
    "name: small\n"
    "seed: 7\n"
    "factors:\n"
    "  - {name: height, unit: m, levels: [1, 2]}\n"
    "  - {name: tav, unit: rad/s, levels: [0.4, 0.6]}\n"
    "design: {type: full}\n"
    "flight:\n"
    "  physics_rate: 250\n"
    "  trajectory: {laps: 1, hover_time: 0.5, ground_time: 0.5, line_length: 0.5, climb_speed: 1.0,\n"
    "               cruise_speed: 1.0, ramp_time: 1.5}\n"
    "error_model:\n"
    "  noise:\n"
    "    source: cells\n"
    "    cells:\n"
    "      - {design_point: 0, N: [3.0e-4, 3.0e-4, 1.0e-4], K: [1.0e-2, 1.0e-2, 1.0e-2]}\n"
    "      - {design_point: 1, N: [6.0e-4, 6.0e-4, 2.0e-4], K: [1.0e-2, 1.0e-2, 1.0e-2]}\n"
    "      - {design_point: 2, N: [3.0e-4, 3.0e-4, 1.0e-4], K: [2.0e-2, 2.0e-2, 2.0e-2]}\n"
    "      - {design_point: 3, N: [6.0e-4, 6.0e-4, 2.0e-4], K: [2.0e-2, 2.0e-2, 2.0e-2]}\n";

}  // namespace vodoe::testing
