// The classification of factor-level words (doe/level_word.h): every word a YAML dialect reads
// as a number is either a finite decimal number or one of the refused kinds, never a name.
#include "doe/level_word.h"

#include <string>

#include <gtest/gtest.h>

namespace vodoe::doe {
namespace {

LevelWordKind KindOf(const std::string& word) { return ClassifyLevelWord(word).kind; }

TEST(LevelWord, DecimalNumbersReadAsTheirValue) {
  for (const auto& [word, value] : std::vector<std::pair<std::string, double>>{
           {"100", 100.0}, {"-2", -2.0}, {"+0.25", 0.25}, {".5", 0.5}, {"5.", 5.0}, {"1e3", 1000.0}, {"2.5E-2", 0.025},
           {"0", 0.0}, {"0e999", 0.0}, {"1.7e308", 1.7e308}}) {
    const LevelWord w = ClassifyLevelWord(word);
    EXPECT_EQ(w.kind, LevelWordKind::kNumber) << word;
    EXPECT_EQ(w.value, value) << word;
  }
}

TEST(LevelWord, NonFiniteWordsInEverySpellingAreRefusedKinds) {
  for (const std::string word : {"NaN", "nan", "NAN", "-nan", "inf", "-inf", "+inf", "Infinity", "-Infinity", "INF",
                                 ".nan", ".NaN", ".inf", "-.Inf", "+.INF", "nan(1)", "NaN(abc_2)"}) {
    EXPECT_EQ(KindOf(word), LevelWordKind::kNonFinite) << word;
  }
}

TEST(LevelWord, NumbersBeyondADoubleAreOutOfRange) {
  for (const std::string word : {"1e400", "-1e400", "1e-400", "2e308", "0.1e-330"}) {
    EXPECT_EQ(KindOf(word), LevelWordKind::kOutOfRange) << word;
  }
  // A subnormal is still the number written.
  EXPECT_EQ(KindOf("1e-310"), LevelWordKind::kNumber);
}

TEST(LevelWord, OtherNotationsAreNeitherNumbersNorNames) {
  for (const std::string word : {"0x1F", "0x1p3", "-0x10", "0o17", "0b101", "1_000", "1'000", "1_000.5"}) {
    EXPECT_EQ(KindOf(word), LevelWordKind::kOtherNotation) << word;
  }
}

// fuzz/level_word_fuzzer's first finding: a separator before the sign or the first digit made
// "_-1E2" another notation while "-_-1E2" was a name; separators go after a digit only.
TEST(LevelWord, SeparatorsOnlyAfterADigitMakeAnotherNotation) {
  for (const std::string word : {"_-1E2", "-_-1E2", "-_1", "_1", "'5", "1e_5"}) {
    EXPECT_EQ(KindOf(word), LevelWordKind::kName) << word;
  }
  for (const std::string word : {"1__0", "1_", "-1_000", "1_0.5_5"}) {
    EXPECT_EQ(KindOf(word), LevelWordKind::kOtherNotation) << word;
  }
}

TEST(LevelWord, NamesStayNames) {
  for (const std::string word : {"no", "yes", "low", "1a", "e5", "1e", "", "-", ".", "nano", "info", "0xg", "0b2",
                                 "_", "a_b", "1.2.3", "0x"}) {
    EXPECT_EQ(KindOf(word), LevelWordKind::kName) << word;
  }
}

}  // namespace
}  // namespace vodoe::doe
