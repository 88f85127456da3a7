// libFuzzer harness of the numeric-word parser of factor levels (doe/level_word.h
// ClassifyLevelWord): the whole input is one word, and its classification is checked against
// the contract, written here independently of the parser:
//  - a word in the decimal grammar ([+-]digits[.digits][(e|E)[+-]digits], at least one mantissa
//    digit) is a number or out of range, and every other word is neither;
//  - a number is finite and is exactly what strtod reads from the whole word; out of range is
//    what strtod reads as infinite, or as 0 from a non-zero mantissa;
//  - no word that strtod reads whole as NaN or infinite (hex floats, "nan(…)") is a number or a
//    name; a non-finite word spells nan or inf; another notation has its base letter or a digit
//    separator;
//  - a leading '-' changes the kind of no unsigned word, and negates a number;
//  - every kind has a description.
// A violated contract aborts (a finding); see fuzz/README.md.
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "doe/level_word.h"

namespace {

using vodoe::doe::ClassifyLevelWord;
using vodoe::doe::LevelWord;
using vodoe::doe::LevelWordKind;

bool Digit(char c) { return c >= '0' && c <= '9'; }

// The decimal grammar of a kNumber; `nonzero`: some mantissa digit is not 0.
bool DecimalGrammar(const std::string& w, bool& nonzero) {
  std::size_t i = 0, mantissa = 0;
  nonzero = false;
  if (i < w.size() && (w[i] == '+' || w[i] == '-')) ++i;
  for (; i < w.size() && Digit(w[i]); ++i, ++mantissa) nonzero |= w[i] != '0';
  if (i < w.size() && w[i] == '.') {
    for (++i; i < w.size() && Digit(w[i]); ++i, ++mantissa) nonzero |= w[i] != '0';
  }
  if (mantissa == 0) return false;
  if (i < w.size() && (w[i] == 'e' || w[i] == 'E')) {
    ++i;
    if (i < w.size() && (w[i] == '+' || w[i] == '-')) ++i;
    const std::size_t start = i;
    while (i < w.size() && Digit(w[i])) ++i;
    if (i == start) return false;
  }
  return i == w.size();
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

void Require(bool ok) {
  if (!ok) std::abort();
}

void Check(const std::string& word) {
  const LevelWord w = ClassifyLevelWord(word);
  Require(!vodoe::doe::DescribeLevelWordKind(w.kind).empty());
  const LevelWord again = ClassifyLevelWord(word);
  Require(again.kind == w.kind && (w.kind != LevelWordKind::kNumber || again.value == w.value));

  bool nonzero = false;
  const bool decimal = DecimalGrammar(word, nonzero);
  Require(decimal == (w.kind == LevelWordKind::kNumber || w.kind == LevelWordKind::kOutOfRange));

  // strtod stops at a NUL and skips leading blanks: compare with it only where it reads the word as written.
  const bool plain = word.find('\0') == std::string::npos &&
                     (word.empty() || !std::isspace(static_cast<unsigned char>(word[0])));
  if (plain) {
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(word.c_str(), &end);
    const bool range_error = errno == ERANGE;
    const bool whole = !word.empty() && end == word.c_str() + word.size();
    if (w.kind == LevelWordKind::kNumber) Require(whole && std::isfinite(w.value) && v == w.value);
    if (w.kind == LevelWordKind::kOutOfRange) Require(whole && (!std::isfinite(v) || (v == 0.0 && nonzero && range_error)));
    if (whole && !std::isfinite(v)) Require(w.kind != LevelWordKind::kNumber && w.kind != LevelWordKind::kName);
  }
  const std::string lower = Lower(word);
  if (w.kind == LevelWordKind::kNonFinite) {
    Require(lower.find("nan") != std::string::npos || lower.find("inf") != std::string::npos);
  }
  if (w.kind == LevelWordKind::kOtherNotation) Require(lower.find_first_of("xob_'") != std::string::npos);

  if (!word.empty() && word[0] != '+' && word[0] != '-') {
    const LevelWord negative = ClassifyLevelWord("-" + word);
    Require(negative.kind == w.kind);
    if (w.kind == LevelWordKind::kNumber) Require(negative.value == -w.value);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 512) return 0;  // a level word; longer inputs only repeat the same paths
  Check(std::string(reinterpret_cast<const char*>(data), size));
  return 0;
}
