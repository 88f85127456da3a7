#include "doe/campaign_checks.h"

#include <cctype>
#include <sstream>
#include <stdexcept>

#include "doe/yaml_reader.h"
#include "sim/flight_simulator.h"

namespace vodoe::doe {

void CheckCampaignInputs(const Scenario& scenario, const Design& design, const CampaignRunOptions& options) {
  if (design.runs.empty()) throw std::invalid_argument("The design has no runs to fly.");
  if (options.campaigns < 1) {
    throw std::invalid_argument("The number of campaigns must be at least 1, not " + std::to_string(options.campaigns) + ".");
  }
  for (std::size_t r = 0; r < design.runs.size(); ++r) {
    const FlightUnit first{0, static_cast<int>(r)}, last{options.campaigns - 1, static_cast<int>(r)};
    sim::BuildFlightTrajectory(CampaignFlightSpec(scenario, design, first), scenario.simulation.flight);
    CampaignFlightSpec(scenario, design, last);
  }
}

ResourceLimits ScenarioLimits(const Scenario& scenario) {
  const YAML::Node root = ParseYaml(scenario.text, scenario.source);
  if (!root.IsMap() || !root["limits"] || root["limits"].IsNull()) return {};
  return ParseResourceLimits(YamlReader(root, "", scenario.source).Child("limits"));
}

std::string LocateInScenario(const Scenario& scenario, const std::string& message) {
  YAML::Node root;
  try {
    root = YAML::Load(scenario.text);
  } catch (const YAML::Exception&) {
    return scenario.source + ": " + message;
  }
  // Candidate words: runs of [A-Za-z0-9_.] holding a '.', e.g. "error_model.state_space.variable".
  for (std::size_t i = 0; i < message.size();) {
    std::size_t j = i;
    while (j < message.size() && (std::isalnum(static_cast<unsigned char>(message[j])) || message[j] == '_' || message[j] == '.')) ++j;
    const std::string word = message.substr(i, j - i);
    i = j == i ? i + 1 : j;
    if (word.find('.') == std::string::npos || word.front() == '.') continue;
    YAML::Node node = root;
    YAML::Mark mark;
    bool found = true;
    std::stringstream parts(word);
    for (std::string part; found && std::getline(parts, part, '.');) {
      found = false;
      if (!node.IsMap() || part.empty()) break;
      for (const auto& item : node) {
        if (item.first.Scalar() == part) {
          mark = item.first.Mark();
          node.reset(item.second);  // not operator=, which would overwrite the parent's value
          found = true;
          break;
        }
      }
    }
    if (found && mark.line >= 0) {
      return scenario.source + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1) + ": " + message;
    }
  }
  return scenario.source + ": " + message;
}

}  // namespace vodoe::doe
