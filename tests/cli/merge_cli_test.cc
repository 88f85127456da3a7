// End-to-end tests of `vodoe merge`: shard files as `vodoe run --shard I/N` writes them (here
// random results of the thesis design, written with the store), merged by the executable.
#include <filesystem>

#include <gtest/gtest.h>

#include "cli/cli_test_support.h"
#include "doe/anova_transforms.h"
#include "doe/campaign_runner.h"
#include "doe/scenario.h"
#include "results/campaign_store.h"
#include "results/random_results.h"

namespace vodoe {
namespace {

using testing::CliResult;
using testing::RunVodoe;
using testing::ScratchDir;

class MergeCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ScratchDir(std::string("merge_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    scenario_ = doe::LoadEmbeddedScenario("thesis");
    std::mt19937_64 rng(11);
    all_ = results::testing::RandomResults(rng, doe::BuildScenarioDesign(scenario_), 2, true);
    all_.scenario_name = scenario_.name;
    all_.scenario_text = scenario_.text;
    all_.noise_model = scenario_.analysis.noise_model;
    all_.anova.clear();
    for (int s = 0; s < 2; ++s) {
      doe::CampaignResults shard = all_;
      shard.flights.clear();
      shard.shard_index = s;
      shard.shard_count = 2;
      for (std::size_t i = s; i < all_.flights.size(); i += 2) shard.flights.push_back(all_.flights[i]);
      shards_.push_back(dir_ + "/shard" + std::to_string(s) + ".h5");
      results::WriteCampaignHdf5(shards_.back(), shard);
    }
  }

  std::string dir_;
  doe::Scenario scenario_;
  doe::CampaignResults all_;
  std::vector<std::string> shards_;
};

TEST_F(MergeCliTest, MergedFileHoldsEveryFlightAndTheRecomputedAnova) {
  const std::string out = dir_ + "/merged.h5";
  const CliResult r = RunVodoe("merge '" + shards_[1] + "' '" + shards_[0] + "' --out '" + out + "' --no-report");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("merged 32 flights of 2 campaigns from 2 shard files"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(dir_ + "/report.html"));
  doe::CampaignResults want = all_;
  want.anova = doe::AnalyzeCampaigns(scenario_, want.design, want.flights);
  want.anova_transform = "none";
  want.anova_transforms = doe::AnalyzeEveryTransform(scenario_, want.design, want.flights);
  ASSERT_EQ(want.anova.size(), 2u);
  results::testing::ExpectSameResults(want, results::ReadCampaignHdf5(out));
}

TEST_F(MergeCliTest, MissingShardIsAnErrorNamingTheFlights) {
  const CliResult r = RunVodoe("merge '" + shards_[0] + "' --out '" + dir_ + "/merged.h5' --no-report");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("16 of 32 flights are missing: (campaign 0, run 2) of shard 2/2"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ + "/merged.h5"));
}

TEST_F(MergeCliTest, ShardGivenTwiceIsAnError) {
  const CliResult r = RunVodoe("merge '" + shards_[0] + "' '" + shards_[1] + "' '" + shards_[0] + "' --out '" + dir_ +
                               "/merged.h5' --no-report");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("the shard file '" + shards_[0] + "' is given twice"), std::string::npos) << r.err;
}

TEST_F(MergeCliTest, ShardsOfTwoRunsHoldingTheSameFlightAreAnError) {
  // A copy of shard 0 under another name: the files differ, the flights do not.
  const std::string copy = dir_ + "/copy.h5";
  std::filesystem::copy_file(shards_[0], copy);
  const CliResult r = RunVodoe("merge '" + shards_[0] + "' '" + shards_[1] + "' '" + copy + "' --out '" + dir_ +
                               "/merged.h5' --no-report");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("(campaign 0, run 1) is in both '" + shards_[0] + "' and '" + copy + "'"), std::string::npos)
      << r.err;
}

TEST_F(MergeCliTest, OutThatIsAShardAndNoShardsAreUsageErrors) {
  CliResult r = RunVodoe("merge '" + shards_[0] + "' '" + shards_[1] + "' --out '" + shards_[0] + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("is one of the shard files"), std::string::npos) << r.err;
  r = RunVodoe("merge --out '" + dir_ + "/merged.h5'");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("give the results files of the shards"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace vodoe
