// Tests of MODELS.json (results/models_file.h): entries read with the file's defaults of method
// and input, the external answer's keys (matrices as arrays of rows, a bare number 1 × 1, "nan"
// strings kept for the checks to name), "error" entries; and every malformed file is one sentence
// naming the file, the entry and its flight.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "cli/cli_test_support.h"
#include "results/models_file.h"

namespace vodoe::results {
namespace {

class ModelsFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::ScratchDir(std::string("models_file_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  std::string Write(const std::string& text) const {
    const std::string path = dir_ + "/models.json";
    testing::WriteFile(path, text);
    return path;
  }
  std::string ErrorOf(const std::string& text) const {
    try {
      ReadModelsFile(Write(text));
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "no error";
  }
  std::string dir_;
};

TEST_F(ModelsFileTest, EntriesTakeTheFilesDefaultsAndTheExternalAnswersKeys) {
  const std::string path = Write(
      R"({"format": "vodoe-models", "version": 1, "method": "mine", "input": "vo_position", "models": [
           {"flight": "c0-r1", "A": [[0.5, 0.1], [0, 0.25]], "B": [[1, 0, 0], [0, 1, 0]], "C": [[1, 0], [0, 1], [1, 1]],
            "K": [[0.1, 0, 0], [0, 0.1, 0]], "innovation_cov": [[1, 0, 0], [0, 1, 0], [0, 0, "nan"]], "x0": [3, 4]},
           {"flight": "c0-r2", "method": "other", "input": "true_position", "error": "no stable gain"},
           {"flight": "c0-r3", "error": {"code": 7}}]})");
  const std::vector<doe::OfflineModel> m = ReadModelsFile(path);
  ASSERT_EQ(m.size(), 3u);
  EXPECT_EQ(m[0].flight, "c0-r1");
  EXPECT_EQ(m[0].method, "mine");
  EXPECT_EQ(m[0].input, "vo_position");
  EXPECT_EQ(m[0].where, "'" + path + "', models[0]");
  ASSERT_TRUE(m[0].model.has_value());
  EXPECT_EQ(m[0].model->A(0, 1), 0.1);
  EXPECT_EQ(m[0].model->A(1, 1), 0.25);
  EXPECT_EQ(m[0].model->B.cols(), 3);
  EXPECT_EQ(m[0].model->C(2, 1), 1.0);
  EXPECT_TRUE(std::isnan(m[0].model->innovation_cov(2, 2)));
  EXPECT_EQ(m[0].model->predictor_x0, Eigen::Vector2d(3, 4));
  EXPECT_EQ(m[0].model->D.size(), 0);
  EXPECT_EQ(m[1].method, "other");
  EXPECT_EQ(m[1].input, "true_position");
  EXPECT_FALSE(m[1].model.has_value());
  EXPECT_EQ(m[1].error, "no stable gain");
  EXPECT_EQ(m[2].error, "{\"code\":7}");
}

TEST_F(ModelsFileTest, MalformedFilesAreOneSentenceNamingTheEntryAndItsFlight) {
  const std::string p = dir_ + "/models.json";
  const std::string head = R"({"format": "vodoe-models", "version": 1, "models": [)";
  const std::string ok = R"("A": 1, "B": [[1, 1, 1]], "C": [[1], [1], [1]], "K": [[1, 1, 1]], "innovation_cov": 1)";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"{\"format\": \"vodoe-models\", ", "The models file '" + p + "' is not JSON: "},
      {R"({"format": "vodoe-answers", "version": 1, "models": []})",
       "The models file '" + p + "' is not an object with \"format\": \"vodoe-models\""},
      {R"({"format": "vodoe-models", "version": 2, "models": []})",
       "The models file '" + p + "' has \"version\" 2; this vodoe reads version 1."},
      {R"({"format": "vodoe-models", "version": 1})", "The models file '" + p + "' has no array \"models\"."},
      {head + R"({"method": "m", "input": "vo_position", )" + ok + "}]}",
       "The models file '" + p + "', models[0] has no \"flight\" (e.g. \"c0-r3\")."},
      {head + R"({"flight": "c0-r1", "input": "vo_position", )" + ok + "}]}",
       "The models file '" + p + "', models[0] (flight c0-r1) has no \"method\", and the file gives none for every entry."},
      {head + R"({"flight": "c0-r1", "method": 3, "input": "vo_position", )" + ok + "}]}",
       "The models file '" + p + "', models[0] (flight c0-r1): \"method\" is 3; expected a non-empty string."},
      {head + R"({"flight": "c0-r1", "method": "m", "input": "vo_position", "A": [[1, 2], [3]], "B": 1, "C": 1, "K": 1, "innovation_cov": 1}]})",
       "The models file '" + p + "', models[0] (flight c0-r1): \"A\" row 1 does not have the length of row 0 (2)."},
      {head + R"({"flight": "c0-r1", "method": "m", "input": "vo_position", "A": [[1]], "B": 1, "C": 1, "innovation_cov": 1}]})",
       "The models file '" + p + "', models[0] (flight c0-r1): the answer has no \"K\"."},
      {head + R"({"flight": "c0-r1", "method": "m", "input": "vo_position", "A": [[NaN]], "B": 1, "C": 1, "K": 1, "innovation_cov": 1}]})",
       "(NaN and Infinity, which Python's json writes, are not JSON)"},
  };
  for (const auto& [text, expected] : cases) {
    const std::string e = ErrorOf(text);
    EXPECT_NE(e.find(expected), std::string::npos) << "got: " << e << "\nexpected: " << expected;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
  EXPECT_EQ(ErrorOf("x").find("The models file '"), 0u);
  try {
    ReadModelsFile(dir_ + "/none.json");
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "The models file '" + dir_ + "/none.json' cannot be opened.");
  }
}

}  // namespace
}  // namespace vodoe::results
