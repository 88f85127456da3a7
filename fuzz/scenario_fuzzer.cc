// libFuzzer harness of the scenario reader (doe/scenario.h LoadScenarioText, with the YAML
// parse, duplicate-key and UTF-8 checks of doe/yaml_reader.h): any input must either load or be
// refused with a ScenarioError (or std::invalid_argument from a check); anything else — a crash,
// a sanitizer report, another exception — is a finding. See fuzz/README.md.
//
// It also fuzzes the level-word parser (doe/level_word.h) on the whole input and on each of its
// lines, with its contract as assertions: a kNumber is finite and is what strtod reads, and no
// word strtod reads as non-finite is a kNumber or a kName. (One harness for both keeps the CI
// smoke at two rounds of 60 s: the scenario corpus is full of level words.)
#include <cstddef>
#include <cstdint>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "doe/level_word.h"
#include "doe/scenario.h"
#include "doe/yaml_reader.h"

namespace {

void CheckLevelWord(const std::string& word) {
  using vodoe::doe::LevelWordKind;
  const vodoe::doe::LevelWord w = vodoe::doe::ClassifyLevelWord(word);
  // strtod stops at a NUL and skips leading blanks; YAML hands over neither in a plain scalar.
  if (word.find('\0') != std::string::npos || (!word.empty() && std::isspace(static_cast<unsigned char>(word[0])))) return;
  char* end = nullptr;
  const double v = std::strtod(word.c_str(), &end);
  const bool whole = !word.empty() && end == word.c_str() + word.size();
  if (w.kind == LevelWordKind::kNumber) {
    if (!std::isfinite(w.value) || !whole || v != w.value) std::abort();
  }
  // strtod reads hex floats and "nan(…)"; every non-finite reading must be refused, never a number or a name.
  if (whole && !std::isfinite(v) && (w.kind == LevelWordKind::kNumber || w.kind == LevelWordKind::kName)) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  if (size <= 256) CheckLevelWord(text);
  for (std::size_t begin = 0; begin < text.size() && begin < 4096;) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    if (end - begin <= 256) CheckLevelWord(text.substr(begin, end - begin));
    begin = end + 1;
  }
  try {
    const vodoe::doe::Scenario s = vodoe::doe::LoadScenarioText(text, "fuzz.yaml");
    (void)vodoe::doe::BuildScenarioDesign(s);
  } catch (const vodoe::doe::ScenarioError&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
