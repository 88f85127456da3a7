#include "doe/yaml_reader.h"

#include <cstdint>
#include <cstdio>
#include <map>
#include <sstream>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

#include "doe/utf8_text.h"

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

namespace {

std::string Location(const std::string& source, const YAML::Mark& mark) {
  return source + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

// The first byte of `text` that is not UTF-8 (doe/utf8_text.h), as "file:line:column: …" with
// the column counted in characters; empty when the whole text is UTF-8.
std::string FirstNonUtf8(const std::string& text, const std::string& source) {
  const std::size_t bad = FirstNonUtf8Byte(text);
  if (bad == std::string_view::npos) return {};
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < bad; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n') {
      ++line;
      column = 1;
    } else if ((c & 0xC0) != 0x80) {  // a continuation byte is not a character of its own
      ++column;
    }
  }
  return source + ":" + std::to_string(line) + ":" + std::to_string(column) + ": the byte " + ByteName(text[bad]) +
         " is not UTF-8 text; save the file as UTF-8";
}

// Walks the parse events of one document and throws on the second occurrence of a key in a
// mapping, naming both lines: yaml-cpp's node API keeps the first and drops the rest silently.
// Keys are compared by their scalar text (`seed` and `"seed"` are the same key); complex keys
// (a list or mapping as a key) and aliases are not compared.
class DuplicateKeyCheck : public YAML::EventHandler {
 public:
  explicit DuplicateKeyCheck(std::string source) : source_(std::move(source)) {}
  // Where the last document began (to name a second document).
  const YAML::Mark& DocumentStart() const { return document_start_; }

  void OnDocumentStart(const YAML::Mark& mark) override { document_start_ = mark; }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override { Node(mark, "~", true); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { Node(mark, "", false); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t, const std::string& value) override {
    Node(mark, value, true);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    Node(mark, "", false);
    stack_.push_back(Frame{false});
  }
  void OnSequenceEnd() override { stack_.pop_back(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    Node(mark, "", false);
    stack_.push_back(Frame{true});
  }
  void OnMapEnd() override { stack_.pop_back(); }

 private:
  struct Frame {
    bool map = false;
    bool expecting_key = true;   // map: the next node is a key (else its value)
    std::size_t index = 0;       // sequence: the index of the next item
    std::string last_key;        // map: the key whose value is being read
    std::map<std::string, int> lines;  // map: key -> 1-based line of its first occurrence
  };

  // The dotted path of the node being read, as YamlReader names keys ("design.replicates").
  std::string PathOfParent() const {
    std::string path;
    for (std::size_t d = 0; d + 1 < stack_.size(); ++d) {
      const Frame& f = stack_[d];
      if (f.map) {
        path += (path.empty() ? "" : ".") + f.last_key;
      } else {
        path += "[" + std::to_string(f.index == 0 ? 0 : f.index - 1) + "]";
      }
    }
    return path;
  }

  // Called at the start of every node, in the context of its parent.
  void Node(const YAML::Mark& mark, const std::string& scalar, bool is_scalar) {
    if (stack_.empty()) return;
    Frame& parent = stack_.back();
    if (!parent.map) {
      ++parent.index;
      return;
    }
    if (!parent.expecting_key) {
      parent.expecting_key = true;
      return;
    }
    parent.expecting_key = false;
    parent.last_key = is_scalar ? scalar : "?";
    if (!is_scalar) return;
    const auto [it, inserted] = parent.lines.emplace(scalar, mark.line + 1);
    if (!inserted) {
      const std::string path = PathOfParent();
      throw ScenarioError(Location(source_, mark) + ": " + (path.empty() ? "" : path + ": ") + "the key '" + scalar +
                          "' is given twice (first on line " + std::to_string(it->second) + ", again on line " +
                          std::to_string(mark.line + 1) + "); give each key once");
    }
  }

  std::string source_;
  std::vector<Frame> stack_;
  YAML::Mark document_start_;
};

}  // namespace

// The deepest nesting of flow collections ([ and {) a file may hold: yaml-cpp recurses once per
// level and reports a deeper file as "bad file" (or exhausts the stack); no scenario needs 10.
constexpr int kMaxFlowDepth = 64;

// What yaml-cpp would misreport or silently cut: a NUL byte (the text ends there for it), a
// second byte-order mark, carriage returns without line feeds (classic Mac line ends: one line
// for yaml-cpp) and flow collections nested beyond kMaxFlowDepth. Empty when none, else the
// message with the place.
std::string TextProblem(const std::string& text, const std::string& source) {
  if (text.compare(0, 6, "\xEF\xBB\xBF\xEF\xBB\xBF") == 0) {
    return source + ":1:1: the file starts with two UTF-8 byte-order marks; remove the second (an editor added one "
                    "to a file that had one)";
  }
  std::size_t line = 1, column = 1;
  int depth = 0;
  char quote = 0;
  bool comment = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    const std::string where = source + ":" + std::to_string(line) + ":" + std::to_string(column) + ": ";
    if (c == '\0') return where + "a NUL byte; a YAML file is text (is this a binary file?)";
    if (c == '\r' && (i + 1 == text.size() || text[i + 1] != '\n')) {
      return where + "a carriage return without a line feed (classic Mac line ends); save the file with LF (or "
                     "CRLF) line ends";
    }
    if (c == '\n') {
      ++line;
      column = 1;
      comment = false;
      if (quote == 0) continue;
    } else if ((static_cast<unsigned char>(c) & 0xC0) != 0x80) {
      ++column;  // a character, not a UTF-8 continuation byte
    }
    if (comment) continue;
    if (quote != 0) {
      if (quote == '"' && c == '\\') ++i;  // an escape: the next byte is not a closing quote
      else if (c == quote) quote = 0;
      continue;
    }
    if (c == '#' && (i == 0 || text[i - 1] == ' ' || text[i - 1] == '\t' || text[i - 1] == '\n')) comment = true;
    else if (c == '"' || c == '\'') quote = (i == 0 || std::string(" \t\n[{,:").find(text[i - 1]) != std::string::npos) ? c : 0;
    else if (c == '[' || c == '{') {
      if (++depth > kMaxFlowDepth) {
        return where + "lists or mappings nested more than " + std::to_string(kMaxFlowDepth) +
               " levels deep; a scenario needs a few";
      }
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return {};
}

YAML::Node ParseYaml(const std::string& text, const std::string& source) {
  const std::string bad = FirstNonUtf8(text, source);
  if (!bad.empty()) throw ScenarioError(bad);
  const std::string problem = TextProblem(text, source);
  if (!problem.empty()) throw ScenarioError(problem);
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    DuplicateKeyCheck check(source);
    parser.HandleNextDocument(check);
    if (parser.HandleNextDocument(check)) {
      throw ScenarioError(Location(source, check.DocumentStart()) +
                          ": a second YAML document ('---') follows the first; a file holds one document");
    }
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ScenarioError(Location(source, e.mark) + ": malformed YAML: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(Location(source, e.mark) + ": malformed YAML: " + e.msg);
  }
}

}  // namespace vodoe::doe
