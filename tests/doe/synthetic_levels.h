// The synthetic plan scenario (tests/doe/synthetic_plan.h: height 1 or 2 m, a camera that changes
// nothing, short flights) with the noise as a model of the height — N of every axis = a + b·height
// under the thesis' non-positive policy (|N|), K = 1e-3 — and studies.plan.search over N_x: height
// with the level set `levels` of height: the known-answer scenarios of the level search
// (tests/doe/design_search_levels_test.cc, tests/cli/plan_levels_cli_test.cc). Under
// VODOE_TEST_QUICK the pilot is 6 flights per cell and the verification 50 campaigns at most.
#pragma once

#include <cstdlib>
#include <string>

#include "synthetic_plan.h"

namespace vodoe::testing {

inline std::string LevelsScenario(double a, double b, const std::string& levels) {
  const bool quick = std::getenv("VODOE_TEST_QUICK") != nullptr;
  std::string text = SyntheticPlanScenario(
      "    responses: [N_x]\n"
      "    sources: [height]\n"
      "    search:\n"
      "      max_replicates: 3\n"
      "      pair_max_replicates: 0\n"
      "      fractions: false\n"
      "      pilot_flights: " + std::string(quick ? "6" : "12") + "\n"
      "      finalists: 2\n"
      "      batch: 25\n"
      "      max_campaigns: " + std::string(quick ? "50" : "100") + "\n"
      "      levels: [{factor: height, levels: " + levels + "}]\n");
  const std::string model = "{terms: [height], coef: [" + std::to_string(a) + ", " + std::to_string(b) + "]}";
  const std::string k = "{terms: [], coef: [1.0e-3]}";
  const std::string noise = "error_model:\n"
                            "  noise:\n"
                            "    source: models\n"
                            "    non_positive_policy: thesis\n"
                            "    models:\n"
                            "      without_yf:\n"
                            "        N: {x: " + model + ", y: " + model + ", z: " + model + "}\n"
                            "        K: {x: " + k + ", y: " + k + ", z: " + k + "}\n";
  const std::size_t from = text.find("error_model:"), to = text.find("analysis:");
  text = text.substr(0, from) + noise + text.substr(to);
  // Replicates of a cell share their flown path and draw their own VO error (doe/flight_reuse.h):
  // what keeps hundreds of campaigns cheap under the sanitizers.
  return text.replace(text.find("flight:\n"), 8, "flight:\n  reuse: cell\n");
}

}  // namespace vodoe::testing
