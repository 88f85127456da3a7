// A small campaign whose VO error is the thesis' state-space model alone, for the tests of
// identification against the truth (tests/doe/offline_model_scoring_test.cc, the flight file
// reader's, `vodoe score`'s): a 2^2 full factorial (height 1 or 2 m, TAV 0.4 or 0.6 rad/s) of
// short flights — `laps` laps of short lines at 250 Hz physics: about 300 (1 lap) or 620 (2 laps)
// VO samples at 15 Hz — and the given `analysis:` section ("" for none).
#pragma once

#include <string>

namespace vodoe::testing {

inline std::string SmallStateSpaceCampaignYaml(const std::string& name, int seed, int laps, const std::string& analysis) {
  return "name: " + name + "\n"
         "seed: " + std::to_string(seed) + "\n"
         "factors:\n"
         "  - {name: height, unit: m, levels: [1, 2]}\n"
         "  - {name: tav, unit: rad/s, levels: [0.4, 0.6]}\n"
         "design: {type: full}\n"
         "flight:\n"
         "  physics_rate: 250\n"
         "  trajectory: {laps: " + std::to_string(laps) + ", hover_time: 0.5, ground_time: 0.5, line_length: 0.5, "
         "climb_speed: 1.0,\n"
         "               cruise_speed: 1.0, ramp_time: 1.5}\n"
         "error_model:\n"
         "  components: [state_space]\n"
         "  state_space: {source: thesis, variable: tav, input: vo_position, innovation_std: [0.002, 0.002, 0.002]}\n" +
         (analysis.empty() ? std::string() : "analysis:\n" + analysis);
}

}  // namespace vodoe::testing
