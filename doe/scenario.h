// A scenario: everything a campaign needs — factors, design, seeds, and the sections the
// simulator, the analysis and the studies read — loaded from a YAML file with strict checks.
//
//   Scenario s = LoadScenarioFile("my_campaign.yaml");   // or LoadEmbeddedScenario("thesis")
//   Design d = BuildDesign(s.factors, s.design, s.seed);
//
// Every error is a ScenarioError whose message starts "file:line:column: key:" and says what
// was expected; unknown keys are errors, never ignored.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "doe/analysis_spec.h"
#include "doe/design.h"
#include "doe/design_spec.h"
#include "doe/factor.h"
#include "doe/scenario_sections.h"
#include "doe/study_spec.h"

namespace vodoe::doe {

struct Scenario {
  std::string name;
  std::string description;
  std::string source;         // file name, or "<embedded thesis>"
  std::string text;           // the YAML text as read, stored with results for provenance
  std::uint64_t seed = 1;     // master seed of every random stream
  std::vector<Factor> factors;
  DesignSpec design;
  SimulationSections simulation;  // flight, error_model (doe/scenario_sections.h)
  AnalysisSpec analysis;          // analysis (doe/analysis_spec.h); the defaults when absent
  StudySpec studies;              // studies (doe/study_spec.h); none when absent
};

Scenario LoadScenarioFile(const std::string& path);
Scenario LoadScenarioText(const std::string& text, const std::string& source);
// A scenario of scenarios/ embedded in the binary, by stem ("thesis").
Scenario LoadEmbeddedScenario(const std::string& name = "thesis");
// A path to a file, or "embedded:NAME"; an empty path is a ScenarioError (a command given no
// scenario at all passes "embedded:thesis", cli::ScenarioArgument).
Scenario LoadScenario(const std::string& path_or_name);

class YamlReader;

// The `factors:` list of a scenario (or of a manifest, doe/manifest.h), with every check of the
// scenario loader; errors are ScenarioErrors at the file, line and column of the list. A
// scenario's factors need two levels each (a design varies them); a manifest's may have one
// (trials of one condition: every flight at that level) — min_levels says which.
std::vector<Factor> ParseFactorList(const YamlReader& parent, int min_levels = 2);

// The name results and output directories use: the scenario's `name`, else its file's stem,
// else "scenario".
std::string DisplayName(const Scenario& scenario);

// DisplayName(scenario) checked for use as a folder name (`vodoe-out/NAME` when a command is
// given no --out): one path component of letters, digits, '_', '-' and '.', not "." or "..", as
// a manifest's campaign name must be. Throws ScenarioError at the file, line and column of
// `name:` (or naming the file's stem) otherwise, so `name: ../../etc/evil` cannot write outside
// vodoe-out/.
std::string OutputFolderName(const Scenario& scenario);

// The run sheet of the scenario's design (BuildDesign on its factors, design and seed); a
// design that cannot be built is a ScenarioError naming the scenario's source.
Design BuildScenarioDesign(const Scenario& scenario);

}  // namespace vodoe::doe
