#include "doe/yaml_reader.h"

#include <cstdint>

namespace vodoe::doe {

template <> const char* YamlTypeName<double>() { return "a number"; }
template <> const char* YamlTypeName<int>() { return "a whole number"; }
template <> const char* YamlTypeName<std::int64_t>() { return "a whole number"; }
template <> const char* YamlTypeName<std::uint64_t>() { return "a non-negative whole number"; }
template <> const char* YamlTypeName<unsigned>() { return "a non-negative whole number"; }
template <> const char* YamlTypeName<std::string>() { return "text"; }
template <> const char* YamlTypeName<bool>() { return "true or false"; }

YamlReader::YamlReader(YAML::Node node, std::string path, std::string source)
    : node_(std::move(node)), path_(std::move(path)), source_(std::move(source)) {
  if (!node_.IsMap()) Fail("", "expected a mapping of keys to values");
}

bool YamlReader::Has(const std::string& key) const {
  return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull();
}

void YamlReader::AllowKeys(const std::vector<std::string>& known) const {
  for (const auto& item : node_) {
    const std::string key = item.first.Scalar();
    bool ok = false;
    for (const auto& k : known) ok = ok || k == key;
    if (!ok) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      const YAML::Mark mark = item.first.Mark();
      throw ScenarioError(source_ + ":" + std::to_string(mark.line + 1) + ":" +
                          std::to_string(mark.column + 1) + ": " +
                          (path_.empty() ? "" : path_ + ": ") + "unknown key '" + key +
                          "'; the keys allowed here are: " + list);
    }
  }
}

std::string YamlReader::Where(const std::string& key) const {
  YAML::Mark mark = node_.Mark();
  if (!key.empty() && node_.IsMap()) {
    // Point at the key itself when it is present (its value may be a null scalar).
    for (const auto& item : node_) {
      if (item.first.Scalar() == key.substr(0, key.find('['))) {
        mark = item.second.IsDefined() && !item.second.IsNull() ? item.second.Mark() : item.first.Mark();
        break;
      }
    }
  }
  std::string location = source_;
  if (mark.line >= 0) {
    location.append(":").append(std::to_string(mark.line + 1));
    location.append(":").append(std::to_string(mark.column + 1));
  }
  std::string full_key = path_;
  if (!key.empty()) {
    if (!full_key.empty()) full_key.append(".");
    full_key.append(key);
  }
  if (!full_key.empty()) location.append(": ").append(full_key);
  return location;
}

void YamlReader::Fail(const std::string& key, const std::string& message) const {
  throw ScenarioError(Where(key) + ": " + message);
}

YamlReader YamlReader::Child(const std::string& key) const {
  if (!Has(key)) Fail("", "the required section '" + key + "' is missing");
  const YAML::Node child = node_[key];
  if (!child.IsMap()) Fail(key, "expected a mapping of keys to values");
  return YamlReader(child, path_.empty() ? key : path_ + "." + key, source_);
}

std::vector<YamlReader> YamlReader::Sequence(const std::string& key) const {
  std::vector<YamlReader> items;
  if (!Has(key)) return items;
  const YAML::Node list = node_[key];
  if (!list.IsSequence()) Fail(key, "expected a list");
  const std::string base = path_.empty() ? key : path_ + "." + key;
  for (std::size_t i = 0; i < list.size(); ++i) {
    if (!list[i].IsMap()) {
      Fail(key + "[" + std::to_string(i) + "]", "expected a mapping of keys to values");
    }
    items.emplace_back(list[i], base + "[" + std::to_string(i) + "]", source_);
  }
  return items;
}

YAML::Node ParseYaml(const std::string& text, const std::string& source) {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ScenarioError(source + ":" + std::to_string(e.mark.line + 1) + ":" +
                        std::to_string(e.mark.column + 1) + ": malformed YAML: " + e.msg);
  }
}

}  // namespace vodoe::doe
