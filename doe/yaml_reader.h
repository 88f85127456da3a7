// Strict reading of one YAML mapping of a scenario file: every key must be known, every value
// of the expected type, and every error names the file, line, column, key and what was expected.
//
//   YamlReader design(node, "design", source);       // node = scenario["design"]
//   design.AllowKeys({"type", "fraction", "generators", "replicates"});   // unknown -> error
//   int replicates = design.Get<int>("replicates", 1);                   // optional with default
//   std::string type = design.Require<std::string>("type");              // required
//   YamlReader factors = design.Child("factors");                        // nested section
//
// Internal to doe/: the rest of vodoe sees the typed structs these readers fill.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace vodoe::doe {

// A scenario error: already a whole sentence with "file:line:column: key: ...".
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class YamlReader {
 public:
  // `path` is the dotted key path of `node` ("design", "factors[2]") for messages, `source`
  // the file name (or "<embedded thesis>").
  YamlReader(YAML::Node node, std::string path, std::string source);

  const YAML::Node& Node() const { return node_; }
  const std::string& Path() const { return path_; }
  const std::string& Source() const { return source_; }
  bool Has(const std::string& key) const;

  // Throws naming the first key of the mapping that is not in `known` (and listing `known`).
  void AllowKeys(const std::vector<std::string>& known) const;

  template <typename T>
  T Require(const std::string& key) const;
  template <typename T>
  T Get(const std::string& key, const T& fallback) const;
  template <typename T>
  std::optional<T> Optional(const std::string& key) const;
  // A list of scalars under `key` (a missing key gives an empty list).
  template <typename T>
  std::vector<T> List(const std::string& key) const;

  YamlReader Child(const std::string& key) const;              // must exist and be a mapping
  std::vector<YamlReader> Sequence(const std::string& key) const;  // items of a sequence

  // "file:line:column: path.key: message" for the value at `key` (or the mapping itself when
  // `key` is empty).
  [[noreturn]] void Fail(const std::string& key, const std::string& message) const;
  std::string Where(const std::string& key) const;

  // A scalar as T, or a ScenarioError saying what T was expected.
  template <typename T>
  T As(const YAML::Node& value, const std::string& key) const;

 private:
  YAML::Node node_;
  std::string path_;
  std::string source_;
};

// Parses YAML text; a syntax error, a byte that is not UTF-8, a key given twice in one mapping
// (at any depth; both lines are named) or a second document becomes a ScenarioError with file,
// line and column.
YAML::Node ParseYaml(const std::string& text, const std::string& source);

// The name of the type T in messages: "a number", "a whole number", "text", "true or false".
template <typename T>
const char* YamlTypeName();

// ---- implementation of the templates ----

template <typename T>
T YamlReader::As(const YAML::Node& value, const std::string& key) const {
  if (!value.IsScalar()) Fail(key, std::string("expected ") + YamlTypeName<T>() + ", found a " +
                                       (value.IsSequence() ? "list" : value.IsMap() ? "mapping" : "null value"));
  try {
    return value.as<T>();
  } catch (const YAML::Exception&) {
    Fail(key, std::string("expected ") + YamlTypeName<T>() + ", found '" + value.Scalar() + "'");
  }
}

template <typename T>
T YamlReader::Require(const std::string& key) const {
  if (!Has(key)) Fail("", "the required key '" + key + "' is missing");
  return As<T>(node_[key], key);
}

template <typename T>
T YamlReader::Get(const std::string& key, const T& fallback) const {
  return Has(key) ? As<T>(node_[key], key) : fallback;
}

template <typename T>
std::optional<T> YamlReader::Optional(const std::string& key) const {
  if (!Has(key)) return std::nullopt;
  return As<T>(node_[key], key);
}

template <typename T>
std::vector<T> YamlReader::List(const std::string& key) const {
  std::vector<T> items;
  if (!Has(key)) return items;
  const YAML::Node list = node_[key];
  if (list.IsNull()) return items;
  if (!list.IsSequence()) Fail(key, std::string("expected a list of ") + YamlTypeName<T>());
  for (std::size_t i = 0; i < list.size(); ++i) {
    items.push_back(As<T>(list[i], key + "[" + std::to_string(i) + "]"));
  }
  return items;
}

}  // namespace vodoe::doe
