// ParseYaml's checks at parse time (doe/yaml_reader.h): a key given twice in one mapping at any
// depth is an error naming both lines, the same key in different mappings is not; bytes that
// are not UTF-8 (stray Latin-1, overlong forms, surrogates, beyond U+10FFFF, a sequence cut off
// at the end) are errors with line and column; a second document is an error.
#include <string>

#include <gtest/gtest.h>

#include "doe/yaml_reader.h"

namespace vodoe::doe {
namespace {

std::string ErrorOf(const std::string& text) {
  try {
    ParseYaml(text, "f.yaml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(YamlReaderDuplicates, KeyTwiceAtTheTopNamesBothLines) {
  EXPECT_EQ(ErrorOf("seed: 1\nname: x\nseed: 2\n"),
            "f.yaml:3:1: the key 'seed' is given twice (first on line 1, again on line 3); give each key once");
}

TEST(YamlReaderDuplicates, KeyTwiceInsideListsAndFlowMappingsNamesThePath) {
  EXPECT_EQ(ErrorOf("a:\n  - {x: 1}\n  - b:\n      c: 1\n      \"c\": 2\n"),
            "f.yaml:5:7: a[1].b: the key 'c' is given twice (first on line 4, again on line 5); give each key once");
  EXPECT_NE(ErrorOf("m: {k: 1, k: 2}\n").find("f.yaml:1:11: m: the key 'k' is given twice"), std::string::npos);
}

TEST(YamlReaderDuplicates, SameKeyInDifferentMappingsAndAliasesAreFine) {
  EXPECT_EQ(ErrorOf("a: {k: 1}\nb: {k: 1}\nl: [{k: 1}, {k: 2}]\n"), "");
  EXPECT_EQ(ErrorOf("base: &b {k: 1}\nuse: *b\nagain: *b\n"), "");
  EXPECT_EQ(ErrorOf("? [1, 2]\n: a\n? [1, 2]\n: b\n"), "");  // complex keys are not compared
  EXPECT_EQ(ErrorOf(""), "");
}

TEST(YamlReaderDuplicates, SecondDocumentIsAnError) {
  EXPECT_NE(ErrorOf("a: 1\n---\nb: 2\n").find("f.yaml:2:1: a second YAML document"), std::string::npos);
}

TEST(YamlReaderUtf8, ValidMultibyteTextPasses) {
  EXPECT_EQ(ErrorOf("name: \"Höhe σ ≥ 😀\"\n"), "");
}

TEST(YamlReaderUtf8, InvalidSequencesAreRefusedWithLineAndColumn) {
  EXPECT_EQ(ErrorOf("a: 1\nname: caf\xe9\n"), "f.yaml:2:10: the byte 0xE9 is not UTF-8 text; save the file as UTF-8");
  EXPECT_NE(ErrorOf("n: \xc0\xaf\n").find("f.yaml:1:4: the byte 0xC0"), std::string::npos);          // overlong '/'
  EXPECT_NE(ErrorOf("n: \xed\xa0\x80\n").find("f.yaml:1:4: the byte 0xED"), std::string::npos);      // surrogate
  EXPECT_NE(ErrorOf("n: \xf4\x90\x80\x80\n").find("f.yaml:1:4: the byte 0xF4"), std::string::npos);  // > U+10FFFF
  EXPECT_NE(ErrorOf("n: σ\xe2\x82").find("f.yaml:1:5: the byte 0xE2"), std::string::npos);           // cut off
  EXPECT_NE(ErrorOf("n: \x80\n").find("f.yaml:1:4: the byte 0x80"), std::string::npos);             // lone continuation
}

}  // namespace
}  // namespace vodoe::doe
