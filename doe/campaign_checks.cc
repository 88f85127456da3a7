#include "doe/campaign_checks.h"

#include <algorithm>
#include <cctype>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "doe/flight_setup.h"
#include "doe/yaml_reader.h"
#include "sim/flight_simulator.h"
#include "sim/trajectory/thesis_trajectory.h"
#include "sim/trajectory/waypoint_trajectory.h"

namespace vodoe::doe {
namespace {

std::string Short(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

// The key of a dotted path in a YAML tree, list items by index ("flight.cells[1].trajectory.laps"),
// or nothing when the tree does not hold it. The mark is the key's (a list item's own, for an index).
std::optional<YAML::Mark> FindKey(const YAML::Node& root, const std::string& path) {
  YAML::Node node = root;
  YAML::Mark mark;
  std::stringstream parts(path);
  for (std::string part; std::getline(parts, part, '.');) {
    std::vector<std::size_t> indices;
    const std::size_t bracket = part.find('[');
    if (bracket != std::string::npos) {
      for (std::size_t at = bracket; at < part.size();) {
        const std::size_t close = part.find(']', at);
        if (part[at] != '[' || close == std::string::npos || close == at + 1) return std::nullopt;
        const std::string digits = part.substr(at + 1, close - at - 1);
        if (digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 9) return std::nullopt;
        indices.push_back(static_cast<std::size_t>(std::stoul(digits)));
        at = close + 1;
      }
      part.resize(bracket);
    }
    if (!node.IsMap() || part.empty()) return std::nullopt;
    bool found = false;
    for (const auto& item : node) {
      if (item.first.Scalar() == part) {
        mark = item.first.Mark();
        node.reset(item.second);  // not operator=, which would overwrite the parent's value
        found = true;
        break;
      }
    }
    if (!found) return std::nullopt;
    for (const std::size_t i : indices) {
      if (!node.IsSequence() || i >= node.size()) return std::nullopt;
      const YAML::Node item = node[i];
      mark = item.Mark();
      node.reset(item);
    }
  }
  if (mark.line < 0) return std::nullopt;
  return mark;
}

// Where `leaf` ("trajectory.laps") of the run's flight is written: the first of its flight.cells
// entry (when it has one) and the sections that holds it, else the least specific section.
std::string WrittenAt(const Scenario& scenario, const DesignRun& run, const FlightSettingsKeys& keys,
                      const std::string& leaf, const std::string& lookup) {
  std::vector<std::string> places;
  if (const int entry = CellFlightIndex(scenario, run); entry >= 0) places.push_back(keys.cells + "[" + std::to_string(entry) + "]");
  places.insert(places.end(), keys.sections.begin(), keys.sections.end());
  YAML::Node root;
  try {
    root = YAML::Load(scenario.text);
  } catch (const YAML::Exception&) {
    return keys.sections.back() + "." + leaf;
  }
  for (const std::string& place : places) {
    if (FindKey(root, place + "." + lookup)) return place + "." + leaf;
  }
  return keys.sections.back() + "." + leaf;
}

}  // namespace

void CheckCampaignInputs(const Scenario& scenario, const Design& design, const CampaignRunOptions& options) {
  if (design.runs.empty()) throw std::invalid_argument("The design has no runs to fly.");
  if (options.campaigns < 1) {
    throw std::invalid_argument("The number of campaigns must be at least 1, not " + std::to_string(options.campaigns) + ".");
  }
  for (std::size_t r = 0; r < design.runs.size(); ++r) {
    const FlightUnit first{0, static_cast<int>(r)}, last{options.campaigns - 1, static_cast<int>(r)};
    sim::BuildFlightTrajectory(CampaignFlightSpec(scenario, design, first), FlightOptionsOf(scenario, design.runs[r]));
    CampaignFlightSpec(scenario, design, last);
  }
}

FlightWork CheckFlightWork(const Scenario& scenario, const Design& design, const ResourceLimits& limits,
                           const FlightSettingsKeys& keys) {
  FlightWork work;
  for (std::size_t r = 0; r < design.runs.size(); ++r) {
    // Each run with its own flight.cells settings, if any.
    const sim::FlightOptions& o = FlightOptionsOf(scenario, design.runs[r]);
    sim::FlightSpec spec;
    double seconds = 0.0;
    try {
      spec = CampaignFlightSpec(scenario, design, FlightUnit{0, static_cast<int>(r)});
      seconds = o.use_waypoints ? sim::BuildWaypointTrajectory(o.waypoints).Duration()
                                : sim::BuildThesisTrajectory(spec.height, spec.tav, spec.yaw_following, o.trajectory).Duration();
    } catch (const std::invalid_argument&) {
      continue;  // CheckCampaignInputs reports it, naming the run
    }
    if (!(seconds <= limits.max_flight_seconds)) {
      // The key behind most of the duration, for the message and its line in the file.
      const sim::ThesisTrajectoryOptions& t = o.trajectory;
      std::string key = "trajectory", why;
      if (!o.use_waypoints) {
        const double laps = sim::ThesisLaps(t, spec.tav);
        const double turn = spec.tav > 0.0 ? laps * 2.0 * 3.141592653589793 / spec.tav : 0.0;
        const std::vector<std::pair<double, std::pair<std::string, std::string>>> parts = {
            {turn, t.circle_time > 0.0
                       ? std::pair<std::string, std::string>{"trajectory.circle_time",
                                                             "circle_time " + Short(t.circle_time) + " s"}
                       : std::pair<std::string, std::string>{"trajectory.laps",
                                                             "laps " + Short(t.laps) + " at TAV " + Short(spec.tav) + " rad/s"}},
            {6.0 * t.hover_time, {"trajectory.hover_time", "hover_time " + Short(t.hover_time) + " s"}},
            {2.0 * t.ground_time, {"trajectory.ground_time", "ground_time " + Short(t.ground_time) + " s"}},
            {2.0 * t.ramp_time, {"trajectory.ramp_time", "ramp_time " + Short(t.ramp_time) + " s"}},
            {t.climb_speed > 0 ? 4.0 * spec.height / t.climb_speed : 0.0,
             {"trajectory.climb_speed", "climb_speed " + Short(t.climb_speed) + " m/s"}},
            {t.cruise_speed > 0 ? 4.0 * t.line_length / t.cruise_speed : 0.0,
             {"trajectory.line_length", "line_length " + Short(t.line_length) + " m at cruise_speed " +
                                                   Short(t.cruise_speed) + " m/s"}}};
        double largest = -1.0;
        for (const auto& [value, named] : parts) {
          if (value > largest) {
            largest = value;
            key = named.first;
            why = named.second;
          }
        }
      }
      // The key where it is written: the run's flight.cells entry, or a section it is read over.
      key = WrittenAt(scenario, design.runs[r], keys, key, o.use_waypoints ? "trajectory.waypoints" : key);
      throw ResourceLimitError(LocateInScenario(
          scenario, key + ": the flight of run " + std::to_string(design.runs[r].run) + " would last " + Short(seconds) +
                        " s" + (why.empty() ? std::string() : " (mostly from " + why + ")") + ", beyond the limit of " +
                        Short(limits.max_flight_seconds) +
                        " s (limits.max_flight_seconds); shorten the flight, or raise the limit"));
    }
    work.seconds = std::max(work.seconds, seconds);
    work.physics_steps = std::max(work.physics_steps, seconds * o.physics_rate);
    work.vo_samples = std::max(work.vo_samples, seconds * o.vo.rate);
    work.mocap_samples = std::max(work.mocap_samples, o.record_mocap ? seconds * o.mocap.rate : 0.0);
  }
  return work;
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
  // Candidate words: runs of [A-Za-z0-9_.] (and [i] indices) holding a '.', e.g.
  // "error_model.state_space.variable", "flight.cells[1].trajectory.laps".
  const auto word_char = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '[' || c == ']';
  };
  for (std::size_t i = 0; i < message.size();) {
    std::size_t j = i;
    while (j < message.size() && word_char(message[j])) ++j;
    std::string word = message.substr(i, j - i);
    i = j == i ? i + 1 : j;
    while (!word.empty() && (word.back() == '.' || word.back() == '[')) word.pop_back();  // a sentence's full stop
    if (word.find('.') == std::string::npos || word.front() == '.' || word.front() == '[') continue;
    // The path as written, else (an index the file lacks) the list's key, as before indices were read.
    std::optional<YAML::Mark> mark = FindKey(root, word);
    if (!mark && word.find('[') != std::string::npos) mark = FindKey(root, word.substr(0, word.find('[')));
    if (mark) return scenario.source + ":" + std::to_string(mark->line + 1) + ":" + std::to_string(mark->column + 1) + ": " + message;
  }
  return scenario.source + ": " + message;
}

}  // namespace vodoe::doe
