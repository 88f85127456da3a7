// The `studies:` section: defaults for missing keys, every key read, unknown keys and bad values
// refused with file:line:column and the key.
#include <string>

#include <gtest/gtest.h>

#include "doe/study_spec.h"
#include "doe/yaml_reader.h"

namespace vodoe::doe {
namespace {

StudySpec Parse(const std::string& text) {
  const YamlReader root(ParseYaml(text, "s.yaml"), "", "s.yaml");
  return ParseStudySpec(root.Child("studies"));
}

std::string ErrorOf(const std::string& text) {
  try {
    Parse(text);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "no error";
}

TEST(StudySpec, ReadsEveryKeyOfThePowerStudy) {
  const StudySpec s = Parse(
      "studies:\n  power: {replicates: [2, 4], campaigns: 50, target: 0.9, responses: [N_x, e_max]}\n");
  ASSERT_TRUE(s.power.has_value());
  EXPECT_EQ(s.power->replicates, (std::vector<int>{2, 4}));
  EXPECT_EQ(s.power->campaigns, 50);
  EXPECT_EQ(s.power->target, 0.9);
  EXPECT_EQ(s.power->responses, (std::vector<std::string>{"N_x", "e_max"}));
}

TEST(StudySpec, MissingKeysKeepTheDefaults) {
  EXPECT_FALSE(Parse("studies: {}\n").power.has_value());
  const StudySpec s = Parse("studies:\n  power: {campaigns: 20}\n");
  ASSERT_TRUE(s.power.has_value());
  const PowerStudyOptions defaults;
  EXPECT_EQ(s.power->replicates, defaults.replicates);
  EXPECT_EQ(s.power->target, defaults.target);
  EXPECT_TRUE(s.power->responses.empty());
  EXPECT_EQ(s.power->campaigns, 20);
}

TEST(StudySpec, BadValuesNameTheFileLineAndKey) {
  EXPECT_NE(ErrorOf("studies:\n  power: {target: 1.5}\n").find("s.yaml:2:"), std::string::npos);
  EXPECT_NE(ErrorOf("studies:\n  power: {target: 1.5}\n").find("strictly between 0 and 1, found 1.5"), std::string::npos);
  EXPECT_NE(ErrorOf("studies:\n  power: {replicates: [1, 0]}\n").find("at least 1, found 0"), std::string::npos);
  EXPECT_NE(ErrorOf("studies:\n  power: {campaigns: 0}\n").find("campaigns"), std::string::npos);
  EXPECT_NE(ErrorOf("studies:\n  power: {replicas: [1]}\n").find("replicas"), std::string::npos);
  EXPECT_NE(ErrorOf("studies:\n  bias: {}\n").find("bias"), std::string::npos);
}

}  // namespace
}  // namespace vodoe::doe
