// Every dataset of a results file says its units: a randomly filled campaign with every optional
// group the store can write — a fractional design with centre runs, logged-flight ATE and RPE,
// state-space truth, identification variants, ANOVAs under transforms, the stacked and the
// per-flight model layouts — is written and walked with the HDF5 C API (H5Ovisit), and a dataset
// without a `units` attribute fails the test by name. The simulate file and a results file of a
// real run are walked by tests/cli/file_conventions_check.py.
#include "results/dataset_units.h"

#include <unistd.h>

#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <hdf5.h>

#include "random_results.h"
#include "results/campaign_store.h"
#include "results/flight_file.h"

namespace vodoe::results {
namespace {

namespace fs = std::filesystem;

// A 2^(4−1) design in two blocks with a centre run per block (the store test's).
doe::Design FractionalDesign() {
  const double nan = std::nan("");
  std::vector<doe::Factor> factors = {
      {.name = "height", .unit = "m", .kind = doe::FactorKind::kQuantitative, .values = {1, 2}, .labels = {"1", "2"}},
      {.name = "tav", .unit = "rad/s", .kind = doe::FactorKind::kQuantitative, .values = {0.2, 0.6}, .labels = {"0.2", "0.6"}},
      {.name = "yf", .unit = "", .kind = doe::FactorKind::kQualitative, .values = {nan, nan}, .labels = {"no", "yes"}},
      {.name = "light", .unit = "lx", .kind = doe::FactorKind::kQuantitative, .values = {100, 500}, .labels = {"100", "500"}},
  };
  doe::DesignSpec spec;
  spec.type = doe::DesignType::kFractional;
  spec.fraction = 1;
  spec.blocks = 2;
  spec.center_points = 1;
  return doe::BuildDesign(factors, spec, 5);
}

struct Walk {
  std::vector<std::string> datasets, without_units, without_frame;
};

herr_t Visit(hid_t object, const char* name, const H5O_info_t* info, void* data) {
  if (info->type != H5O_TYPE_DATASET) return 0;
  Walk& walk = *static_cast<Walk*>(data);
  walk.datasets.emplace_back(name);
  if (H5Aexists_by_name(object, name, "units", H5P_DEFAULT) <= 0) walk.without_units.emplace_back(name);
  return 0;
}

Walk WalkFile(const std::string& path) {
  Walk walk;
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GE(file, 0) << path;
  if (file < 0) return walk;
  H5Ovisit2(file, H5_INDEX_NAME, H5_ITER_NATIVE, Visit, &walk, H5O_INFO_BASIC);
  H5Fclose(file);
  return walk;
}

class DatasetUnits : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("vodoe_units_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Random results with every optional group; logged-flight trajectory errors on every flight.
  doe::CampaignResults Everything(bool stacked) {
    std::mt19937_64 rng(11);
    doe::CampaignResults r = testing::RandomResults(rng, FractionalDesign(), 2, stacked);
    for (doe::FlightResult& f : r.flights) {
      f.trajectory.computed = true;
      f.trajectory.ate = {.rmse = 0.1, .mean = 0.09, .median = 0.08, .std = 0.02, .min = 0.0, .max = 0.3, .count = 100};
      estimation::RelativeError e;
      e.length = 1.0;
      e.translation.count = 10;
      f.trajectory.rpe = {e, e};
    }
    return r;
  }

  fs::path dir_;
};

TEST_F(DatasetUnits, EveryDatasetOfAResultsFileHasUnits) {
  for (const bool stacked : {true, false}) {
    SCOPED_TRACE(stacked ? "stacked models" : "per-flight models");
    const std::string path = (dir_ / (stacked ? "stacked.h5" : "per_flight.h5")).string();
    WriteCampaignHdf5(path, Everything(stacked));
    const Walk walk = WalkFile(path);
    EXPECT_GT(walk.datasets.size(), 150u);
    for (const std::string& name : walk.without_units) ADD_FAILURE() << "/" << name << " has no units attribute";
    for (const char* group : {"design/fraction/", "flights/rpe/", "flights/state_space_truth/", "flights/ident_variants/",
                              "anova_transforms/", stacked ? "flights/ident/A" : "flights/ident/models/"}) {
      bool found = false;
      for (const std::string& name : walk.datasets) found = found || name.rfind(group, 0) == 0;
      EXPECT_TRUE(found) << "the test file has no " << group << " datasets to check";
    }
  }
}

TEST_F(DatasetUnits, TheSchemaGivesUnitsAndFramesOfTheDesignAndTheFits) {
  const std::vector<std::string> names = {"height", "yf"}, units = {"m", ""};
  EXPECT_EQ(CampaignDatasetUnits("/design/level_value", names, units)->units, "m,1");
  EXPECT_EQ(CampaignDatasetUnits("/design/factors/height/values", names, units)->units, "m");
  EXPECT_EQ(CampaignDatasetUnits("/design/factors/yf/values", names, units)->units, "1");
  const auto fit = CampaignDatasetUnits("/flights/noise/fit", names, units);
  EXPECT_EQ(fit->units, kNoiseTermUnits);
  EXPECT_EQ(fit->frame, "world");
  EXPECT_EQ(CampaignDatasetUnits("/flights/ident_variants/po-moesp.vo_position/innovation_cov", names, units)->units, "m^2");
  EXPECT_EQ(CampaignDatasetUnits("/flights/rpe/rot_deg_rmse", names, units)->units, "deg");
  EXPECT_EQ(CampaignDatasetUnits("/flights/rpe/trans_perc_mean", names, units)->units, "%");
  EXPECT_FALSE(CampaignDatasetUnits("/flights/no_such_dataset", names, units));
  EXPECT_EQ(FlightFileDatasetUnits("generator/state_space/seen_from_true_position/innovation_covariance")->units, "m^2");
  EXPECT_EQ(FlightFileDatasetUnits("mocap/attitude")->frame, "body->world");
  EXPECT_FALSE(FlightFileDatasetUnits("vo/no_such_dataset"));
}

}  // namespace
}  // namespace vodoe::results
