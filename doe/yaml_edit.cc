#include "doe/yaml_edit.h"

#include <stdexcept>

namespace vodoe::doe {
namespace {

bool IsIndex(const std::string& segment) { return segment.size() >= 3 && segment.front() == '[' && segment.back() == ']'; }

void Emit(YAML::Emitter& e, const YAML::Node& n, bool flow) {
  switch (n.Type()) {
    case YAML::NodeType::Map:
      if (flow || n.Style() == YAML::EmitterStyle::Flow) e << YAML::Flow;
      e << YAML::BeginMap;
      for (const auto& item : n) {
        e << YAML::Key;
        Emit(e, item.first, flow);
        e << YAML::Value;
        Emit(e, item.second, flow);
      }
      e << YAML::EndMap;
      break;
    case YAML::NodeType::Sequence:
      if (flow || n.Style() == YAML::EmitterStyle::Flow) e << YAML::Flow;
      e << YAML::BeginSeq;
      for (const auto& item : n) Emit(e, item, flow);
      e << YAML::EndSeq;
      break;
    case YAML::NodeType::Scalar:
      // yaml-cpp marks a quoted (or block) scalar with the non-specific tag "!"; without the
      // quotes "no" or '3' would read back as a plain scalar (a number, for '3').
      if (n.Tag() == "!") {
        e << YAML::DoubleQuoted << n.Scalar();
      } else {
        e << n.Scalar();
      }
      break;
    default:
      e << YAML::Null;
      break;
  }
}

}  // namespace

std::vector<std::string> SplitKeyPath(const std::string& path) {
  if (path.empty()) throw std::invalid_argument("the key path is empty");
  std::vector<std::string> segments;
  std::string current;
  const auto flush = [&](bool required) {
    if (current.empty()) {
      if (required) throw std::invalid_argument("the key path '" + path + "' has an empty segment");
      return;
    }
    segments.push_back(current);
    current.clear();
  };
  for (std::size_t i = 0; i < path.size(); ++i) {
    const char c = path[i];
    if (c == '.') {
      if (!segments.empty() && IsIndex(segments.back()) && current.empty()) continue;  // "a[1].b"
      flush(true);
    } else if (c == '[') {
      flush(true);
      const std::size_t close = path.find(']', i);
      const std::string digits = close == std::string::npos ? "" : path.substr(i + 1, close - i - 1);
      if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 6) {
        throw std::invalid_argument("the key path '" + path + "' has a malformed index (expected [N], N = 0, 1, …)");
      }
      segments.push_back("[" + digits + "]");
      i = close;
    } else {
      current += c;
    }
  }
  flush(segments.empty() || !IsIndex(segments.back()));
  return segments;
}

void SetKeyPath(YAML::Node& root, const std::string& path, const YAML::Node& value) {
  const std::vector<std::string> segments = SplitKeyPath(path);
  if (IsIndex(segments.front())) throw std::invalid_argument("the key path '" + path + "' must start with a key");
  YAML::Node node = root;  // yaml-cpp nodes are references: assigning through `node` edits `root`
  std::string walked;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const std::string& s = segments[i];
    const bool last = i + 1 == segments.size();
    if (IsIndex(s)) {
      const std::size_t index = std::stoul(s.substr(1, s.size() - 2));
      if (!node.IsSequence() || index >= node.size()) {
        throw std::invalid_argument("'" + walked + "' is not a list with an item " + s);
      }
      if (last) {
        node[index] = YAML::Clone(value);
        return;
      }
      YAML::Node next = node[index];
      node.reset(next);
    } else {
      if (node.IsNull() || !node.IsDefined()) node = YAML::Node(YAML::NodeType::Map);
      if (!node.IsMap()) {
        throw std::invalid_argument("'" + walked + "' is not a mapping, so it has no key '" + s + "'");
      }
      if (last) {
        node[s] = YAML::Clone(value);
        return;
      }
      if (!node[s].IsDefined() || node[s].IsNull()) node[s] = YAML::Node(YAML::NodeType::Map);
      YAML::Node next = node[s];
      node.reset(next);
    }
    walked += (IsIndex(s) || walked.empty() ? "" : ".") + s;
  }
}

void MergeMapping(YAML::Node& target, const YAML::Node& patch) {
  for (const auto& item : patch) {
    const std::string key = item.first.Scalar();
    YAML::Node existing = target[key];
    if (item.second.IsMap() && existing.IsDefined() && existing.IsMap()) {
      MergeMapping(existing, item.second);
    } else {
      target[key] = YAML::Clone(item.second);
    }
  }
}

std::string EmitYaml(const YAML::Node& node) {
  YAML::Emitter e;
  Emit(e, node, false);
  return std::string(e.c_str()) + "\n";
}

std::string EmitFlow(const YAML::Node& node) {
  YAML::Emitter e;
  Emit(e, node, true);
  return e.c_str();
}

}  // namespace vodoe::doe
