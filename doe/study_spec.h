// The `studies:` section of a scenario: the studies `vodoe power` (and later studies) run on the
// scenario's campaign when no command-line option overrides them. Today one study, power
// (doe/power_study.h): replicate counts, Monte Carlo campaigns, target power, responses.
//
//   studies:
//     power: {replicates: [1, 2, 3, 4], campaigns: 100, target: 0.8, responses: [N_x, N_y, e_max]}
//
//   StudySpec s = ParseStudySpec(root.Child("studies"));
//   if (s.power) RunPowerStudy(scenario, *s.power, nullptr);
//
// Every key is optional (a missing key keeps PowerStudyOptions' default); unknown keys and bad
// values are ScenarioErrors naming file:line:column and the key. Response names are checked
// against the analysis' noise model by the study itself, when it runs.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace vodoe::doe {

class YamlReader;

// The settings of the power study (doe/power_study.h), from `studies.power` or the command line.
struct PowerStudyOptions {
  // Replicates per cell to study, each ≥ 1; sorted and made unique. The largest costs the most
  // flights (M × runs of that design) and is the analytic pilot.
  std::vector<int> replicates = {1, 2, 3, 4};
  // Monte Carlo campaigns M per replicate count. The Wilson interval of a power near 0.5 is
  // about ±1/√M wide: 100 gives ±0.1, 400 gives ±0.05.
  int campaigns = 100;
  // OpenMP threads over flights; 0 = the OpenMP default. Changes no result.
  int threads = 0;
  // The power that "needed" replicates must reach, in (0, 1).
  double target = 0.8;
  // Responses to study (names of ResponseNames); empty = every response.
  std::vector<std::string> responses;
  // The analytic search for the needed replicates goes up to this r (one small AnovaModel per r).
  int analytic_max_replicates = 64;

  // Throws std::invalid_argument naming the field, the value and the rule.
  void Validate() const;
};

struct StudySpec {
  // The power study's settings; unset when the section has no `power:` key.
  std::optional<PowerStudyOptions> power;
};

// Reads a `studies:` mapping.
StudySpec ParseStudySpec(const YamlReader& section);

}  // namespace vodoe::doe
