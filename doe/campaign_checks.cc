#include "doe/campaign_checks.h"

#include <algorithm>
#include <cctype>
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

FlightWork CheckFlightWork(const Scenario& scenario, const Design& design, const ResourceLimits& limits) {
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
      std::string key = "flight.trajectory", why;
      if (!o.use_waypoints) {
        const double laps = sim::ThesisLaps(t, spec.tav);
        const double turn = spec.tav > 0.0 ? laps * 2.0 * 3.141592653589793 / spec.tav : 0.0;
        const std::vector<std::pair<double, std::pair<std::string, std::string>>> parts = {
            {turn, t.circle_time > 0.0
                       ? std::pair<std::string, std::string>{"flight.trajectory.circle_time",
                                                             "circle_time " + Short(t.circle_time) + " s"}
                       : std::pair<std::string, std::string>{"flight.trajectory.laps",
                                                             "laps " + Short(t.laps) + " at TAV " + Short(spec.tav) + " rad/s"}},
            {6.0 * t.hover_time, {"flight.trajectory.hover_time", "hover_time " + Short(t.hover_time) + " s"}},
            {2.0 * t.ground_time, {"flight.trajectory.ground_time", "ground_time " + Short(t.ground_time) + " s"}},
            {2.0 * t.ramp_time, {"flight.trajectory.ramp_time", "ramp_time " + Short(t.ramp_time) + " s"}},
            {t.climb_speed > 0 ? 4.0 * spec.height / t.climb_speed : 0.0,
             {"flight.trajectory.climb_speed", "climb_speed " + Short(t.climb_speed) + " m/s"}},
            {t.cruise_speed > 0 ? 4.0 * t.line_length / t.cruise_speed : 0.0,
             {"flight.trajectory.line_length", "line_length " + Short(t.line_length) + " m at cruise_speed " +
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
