// The reading of one unquoted factor-level word of a scenario or manifest: a decimal number, a
// name, or a word that reads as a number but is not a usable one (NaN, infinite, beyond a
// double's range, or written in a notation vodoe does not take as a level value).
//
//   LevelWord w = ClassifyLevelWord("1e400");   // w.kind == LevelWordKind::kOutOfRange
//   LevelWord v = ClassifyLevelWord("0.25");    // kNumber, v.value == 0.25
//
// Why it exists: a level list such as [100, NaN] used to make a qualitative factor silently (the
// YAML reader takes NaN for a name), and the campaign then flew light "NaN". A level that looks
// like a number must be one — finite and in range — and a list that mixes numbers and names must
// say which it means (`kind:`); doe/scenario.cc applies those rules with this classification.
#pragma once

#include <string>

namespace vodoe::doe {

enum class LevelWordKind {
  kNumber,         // a finite decimal number: [+-]digits[.digits][(e|E)[+-]digits], or .5, 5.
  kName,           // anything else that is not one of the kinds below: "low", "yes", "1a"
  kNonFinite,      // nan, NaN, nan(1), inf, -Infinity, .nan, -.Inf … (any case, optional sign)
  kOutOfRange,     // a decimal number whose value overflows a double (1e400) or underflows to 0 (1e-400)
  kOtherNotation,  // an integer or float in hex, octal or binary (0x1F, 0x1p3, 0o17, 0b101) or with
                   // digit separators (1_000, 1'000): YAML dialects read them as numbers, vodoe does not
};

struct LevelWord {
  LevelWordKind kind = LevelWordKind::kName;
  double value = 0.0;  // for kNumber
};

// Classifies `word` exactly as written (no surrounding blanks are trimmed: YAML has done that).
LevelWord ClassifyLevelWord(const std::string& word);

// "a NaN", "infinite", "beyond a double's range", … for an error message about a word of `kind`
// (kNonFinite, kOutOfRange or kOtherNotation).
std::string DescribeLevelWordKind(LevelWordKind kind);

}  // namespace vodoe::doe
