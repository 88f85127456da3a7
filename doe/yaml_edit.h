// Editing a scenario's YAML tree for the studies that derive scenarios from a scenario (sweeps,
// doe/sweep.h; plan candidates, doe/plan.h): set a value at a dotted key path, merge a mapping
// into another, and emit the tree as text that reads back to the same tree — a quoted scalar
// ("no", '3') stays quoted, so a qualitative level stays a name, and flow style is kept.
//
//   YAML::Node tree = ParseYaml(scenario.text, scenario.source);
//   YAML::Node variant = YAML::Clone(tree);
//   SetKeyPath(variant, "flight.trajectory.laps", YAML::Load("8"));   // creates missing mappings
//   std::string text = EmitYaml(variant);                              // a complete scenario
//
// Internal to doe/ (it exposes yaml-cpp); the rest of vodoe sees the derived scenarios' text.
#pragma once

#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace vodoe::doe {

// The segments of a key path: "flight.trajectory.laps" → {flight, trajectory, laps};
// "factors[1].levels" → {factors, [1], levels} (an index segment is "[N]"). Throws
// std::invalid_argument for an empty path, an empty segment or a malformed index.
std::vector<std::string> SplitKeyPath(const std::string& path);

// Sets `value` (cloned) at `path` in the mapping `root`, creating the mappings on the way that
// do not exist. Throws std::invalid_argument naming the segment when the path runs through a
// value that is not a mapping (or, for an index segment, not a list long enough).
void SetKeyPath(YAML::Node& root, const std::string& path, const YAML::Node& value);

// Merges the mapping `patch` into the mapping `target` key by key: a key whose values are both
// mappings is merged recursively, any other value of `patch` replaces (a clone of) the target's.
void MergeMapping(YAML::Node& target, const YAML::Node& patch);

// The tree as YAML text (block style where the source was, flow style kept, quoted scalars
// double-quoted), ending with a newline.
std::string EmitYaml(const YAML::Node& node);

// One value as a line of YAML (flow style): "8", "[1, 2]", "\"no\"" — for names and messages.
std::string EmitFlow(const YAML::Node& node);

}  // namespace vodoe::doe
