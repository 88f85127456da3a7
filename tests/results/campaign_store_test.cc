#include "results/campaign_store.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>

#include <gtest/gtest.h>
#include <unistd.h>

// The test edits files behind the store's back (deletes a dataset, rewrites an attribute) with
// the HDF5 C API (tests/CMakeLists.txt links HDF5 into the results tests).
#include <hdf5.h>

#include "doe/design.h"
#include "results/flight_file.h"
#include "results/random_results.h"

namespace vodoe::results {
namespace {

namespace fs = std::filesystem;
using testing::ExpectSameResults;
using testing::RandomResults;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A 2^(4−1) design in two blocks, one centre run per block: runs of every kind,
// a fraction structure, block words and both factor kinds.
doe::Design TestDesign() {
  std::vector<doe::Factor> factors = {
      {.name = "height", .unit = "m", .kind = doe::FactorKind::kQuantitative, .values = {1, 2}, .labels = {"1", "2"}},
      {.name = "tav", .unit = "rad/s", .kind = doe::FactorKind::kQuantitative, .values = {0.2, 0.6}, .labels = {"0.2", "0.6"}},
      // BuildDesign reads values of every factor; the scenario loader gives qualitative ones NaN.
      {.name = "yf", .unit = "", .kind = doe::FactorKind::kQualitative, .values = {kNaN, kNaN}, .labels = {"no", "yes"}},
      {.name = "light", .unit = "lx", .kind = doe::FactorKind::kQuantitative, .values = {100, 500}, .labels = {"100", "500"}},
  };
  doe::DesignSpec spec;
  spec.type = doe::DesignType::kFractional;
  spec.fraction = 1;
  spec.replicates = 1;
  spec.blocks = 2;
  spec.center_points = 1;
  return doe::BuildDesign(factors, spec, 5);
}

class CampaignStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("vodoe_store_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
            std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    path_ = (dir_ / "results.h5").string();
  }
  void TearDown() override { fs::remove_all(dir_); }

  // The message of the CampaignFileError that reading `path` throws, and that nothing was printed.
  std::string ReadError(const std::string& path) {
    ::testing::internal::CaptureStderr();
    std::string message;
    try {
      ReadCampaignHdf5(path);
    } catch (const CampaignFileError& e) {
      message = e.what();
    }
    const std::string printed = ::testing::internal::GetCapturedStderr();
    EXPECT_EQ(printed, "") << "HDF5 printed its error stack";
    return message;
  }

  std::string MergeError(const std::vector<doe::CampaignResults>& shards) {
    try {
      MergeCampaignShards(shards, {"a.h5", "b.h5", "c.h5"});
    } catch (const CampaignFileError& e) {
      return e.what();
    }
    return "";
  }

  // The shards of `all` as `vodoe run --shard I/count` writes them: flight i (in (campaign,
  // run) order) in shard i % count, no ANOVA.
  static std::vector<doe::CampaignResults> Split(const doe::CampaignResults& all, int count) {
    std::vector<doe::CampaignResults> shards(count, all);
    for (int s = 0; s < count; ++s) {
      shards[s].flights.clear();
      shards[s].anova.clear();
      shards[s].anova_transforms.clear();
      shards[s].shard_index = s;
      shards[s].shard_count = count;
    }
    for (std::size_t i = 0; i < all.flights.size(); ++i) shards[i % count].flights.push_back(all.flights[i]);
    return shards;
  }

  fs::path dir_;
  std::string path_;
  std::mt19937_64 rng_{42};
  doe::Design design_ = TestDesign();
};

TEST_F(CampaignStoreTest, TestDesignHasEveryKindOfDesignField) {
  // Guards the round-trip tests below against a design that lost its interesting parts.
  ASSERT_TRUE(design_.fraction.has_value());
  EXPECT_TRUE(std::any_of(design_.runs.begin(), design_.runs.end(), [](const doe::DesignRun& r) { return r.center; }));
  EXPECT_FALSE(design_.block_words.empty());
}

TEST_F(CampaignStoreTest, RoundTripKeepsEveryFieldExactly) {
  const doe::CampaignResults results = RandomResults(rng_, design_, 3, /*stacked=*/true);
  WriteCampaignHdf5(path_, results);
  EXPECT_FALSE(fs::exists(path_ + ".partial"));
  EXPECT_EQ(ReadHdf5StringAttribute(path_, "/flights/ident", "layout"), "stacked");
  ExpectSameResults(results, ReadCampaignHdf5(path_));
}

TEST_F(CampaignStoreTest, RoundTripOfModelsOfDifferentOrdersUsesPerFlightGroups) {
  const doe::CampaignResults results = RandomResults(rng_, design_, 2, /*stacked=*/false);
  WriteCampaignHdf5(path_, results);
  EXPECT_EQ(ReadHdf5StringAttribute(path_, "/flights/ident", "layout"), "per_flight");
  ExpectSameResults(results, ReadCampaignHdf5(path_));
}

TEST_F(CampaignStoreTest, RoundTripOfAnEmptyShard) {
  doe::CampaignResults results = RandomResults(rng_, design_, 1, true);
  results.flights.clear();
  results.anova.clear();
  results.design.fraction.reset();
  results.shard_index = 3;
  results.shard_count = 4;
  WriteCampaignHdf5(path_, results);
  ExpectSameResults(results, ReadCampaignHdf5(path_));
}

estimation::ErrorStatistics AnyStatistics(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  return {.rmse = u(rng), .mean = u(rng), .median = u(rng), .std = u(rng), .min = u(rng), .max = u(rng),
          .count = static_cast<Eigen::Index>(rng() % 1000 + 2)};
}

void ExpectSameStatistics(const estimation::ErrorStatistics& a, const estimation::ErrorStatistics& b, const std::string& w) {
  for (auto [x, y] : {std::pair{a.rmse, b.rmse}, {a.mean, b.mean}, {a.median, b.median}, {a.std, b.std}, {a.min, b.min},
                      {a.max, b.max}}) {
    EXPECT_TRUE(testing::SameDouble(x, y)) << w << ": " << x << " vs " << y;
  }
  EXPECT_EQ(a.count, b.count) << w;
}

// The streamed writer (what `vodoe run` uses): the flights in uneven batches, the layout gathered
// in another order than the file's, make the file one write makes — in both model layouts.
TEST_F(CampaignStoreTest, FlightsWrittenInBatchesReadBackAsOneWrite) {
  for (const bool stacked : {true, false}) {
    fs::remove(path_);
    doe::CampaignResults results = RandomResults(rng_, design_, 3, stacked);
    for (std::size_t i = 0; i < results.flights.size(); i += 3) {
      results.flights[i].trajectory.computed = true;
      estimation::RelativeError e;
      e.length = 1.0 + static_cast<double>(i);
      results.flights[i].trajectory.rpe.resize(i % 4, e);
    }
    CampaignFileLayout layout;
    for (std::size_t i = results.flights.size(); i-- > 0;) layout.Add(results.flights[i]);
    {
      CampaignFileWriter file(path_, results, layout);
      std::size_t next = 0;
      for (const std::size_t batch : {std::size_t{1}, std::size_t{2}, std::size_t{5}, results.flights.size()}) {
        const std::size_t end = std::min(results.flights.size(), next + batch);
        file.AddFlights({results.flights.begin() + static_cast<std::ptrdiff_t>(next),
                         results.flights.begin() + static_cast<std::ptrdiff_t>(end)});
        next = end;
      }
      EXPECT_FALSE(fs::exists(path_)) << "the file appears only when it is finished";
      file.Finish(results.anova, results.anova_transform, results.anova_transforms);
    }
    EXPECT_FALSE(fs::exists(path_ + ".partial"));
    EXPECT_EQ(ReadHdf5StringAttribute(path_, "/flights/ident", "layout"), stacked ? "stacked" : "per_flight");
    const doe::CampaignResults back = ReadCampaignHdf5(path_);
    ExpectSameResults(results, back);
    for (std::size_t i = 0; i < results.flights.size(); ++i) {
      ASSERT_EQ(back.flights[i].trajectory.rpe.size(), results.flights[i].trajectory.rpe.size()) << i;
    }
    const std::string one = (dir_ / "one.h5").string();
    WriteCampaignHdf5(one, results);
    ExpectSameResults(ReadCampaignHdf5(one), back);
  }
}

// Flights out of order, more or fewer than the layout holds: an error naming the file, and
// neither the file nor its .partial is left behind.
TEST_F(CampaignStoreTest, StreamedWriterRefusesFlightsTheLayoutDoesNotHold) {
  const doe::CampaignResults results = RandomResults(rng_, design_, 2, true);
  CampaignFileLayout layout;
  for (const doe::FlightResult& f : results.flights) layout.Add(f);
  auto expect_error = [&](const std::function<void(CampaignFileWriter&)>& misuse, const std::string& part) {
    try {
      CampaignFileWriter file(path_, results, layout);
      misuse(file);
      ADD_FAILURE() << "no error; expected one with '" << part << "'";
    } catch (const CampaignFileError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path_), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(path_));
    EXPECT_FALSE(fs::exists(path_ + ".partial"));
  };
  expect_error([&](CampaignFileWriter& f) { f.AddFlights({results.flights[1], results.flights[0]}); },
               "out of (campaign, run) order");
  expect_error([&](CampaignFileWriter& f) {
    f.AddFlights(results.flights);
    f.AddFlights({results.flights.back()});
  }, "flights for a layout of");
  expect_error([&](CampaignFileWriter& f) {
    f.AddFlights({results.flights.front()});
    f.Finish(results.anova, results.anova_transform, results.anova_transforms);
  }, "flights were added");
  doe::CampaignResults larger = results;
  larger.flights[0].ident.A = Eigen::MatrixXd::Zero(7, 7);
  expect_error([&](CampaignFileWriter& f) { f.AddFlights(larger.flights); }, "does not have the shapes of the layout");
}

TEST_F(CampaignStoreTest, RoundTripKeepsNamesNotesAndTrajectoryErrors) {
  doe::CampaignResults results = RandomResults(rng_, design_, 2, true);
  // Logged flights with ATE and 0 … 4 RPE lengths, among simulated ones without.
  for (std::size_t i = 0; i < results.flights.size(); i += 2) {
    doe::FlightResult& f = results.flights[i];
    f.name = "flight_" + std::to_string(i);
    f.notes = "the VO log repeats 1 timestamp\nwarning: the VO log samples at 240 Hz";
    f.trajectory.computed = true;
    f.trajectory.ate = AnyStatistics(rng_);
    for (std::size_t j = 0; j < i % 5; ++j) {
      f.trajectory.rpe.push_back({.length = 0.5 * static_cast<double>(j + 1), .translation = AnyStatistics(rng_),
                                  .translation_percent = AnyStatistics(rng_), .rotation_deg = AnyStatistics(rng_)});
      f.trajectory.rpe.back().translation_percent.count = f.trajectory.rpe.back().rotation_deg.count =
          f.trajectory.rpe.back().translation.count;
    }
  }
  WriteCampaignHdf5(path_, results);
  const doe::CampaignResults back = ReadCampaignHdf5(path_);
  ExpectSameResults(results, back);
  ASSERT_EQ(back.flights.size(), results.flights.size());
  for (std::size_t i = 0; i < results.flights.size(); ++i) {
    const doe::FlightResult &a = results.flights[i], &b = back.flights[i];
    const std::string w = "flight " + std::to_string(i);
    EXPECT_EQ(b.name, doe::FlightName(a)) << w;  // simulated flights come back labelled c<campaign>-r<run>
    EXPECT_EQ(b.notes, a.notes) << w;
    EXPECT_EQ(b.trajectory.computed, a.trajectory.computed) << w;
    if (a.trajectory.computed) ExpectSameStatistics(a.trajectory.ate, b.trajectory.ate, w + " ate");
    ASSERT_EQ(b.trajectory.rpe.size(), a.trajectory.rpe.size()) << w;
    for (std::size_t j = 0; j < a.trajectory.rpe.size(); ++j) {
      EXPECT_EQ(b.trajectory.rpe[j].length, a.trajectory.rpe[j].length);
      ExpectSameStatistics(a.trajectory.rpe[j].translation, b.trajectory.rpe[j].translation, w + " rpe trans");
      ExpectSameStatistics(a.trajectory.rpe[j].translation_percent, b.trajectory.rpe[j].translation_percent, w + " rpe %");
      ExpectSameStatistics(a.trajectory.rpe[j].rotation_deg, b.trajectory.rpe[j].rotation_deg, w + " rpe rot");
    }
  }
  EXPECT_EQ(results.flights[1].name, "");
  EXPECT_EQ(back.flights[1].name, "c" + std::to_string(results.flights[1].campaign) + "-r" + std::to_string(results.flights[1].run));
  // The per-flight datasets h5py reads beside /flights/name.
  const Hdf5Dataset rmse = ReadHdf5Dataset(path_, "/flights/ate_rmse");
  ASSERT_EQ(rmse.dims, (std::vector<unsigned long long>{results.flights.size()}));
  EXPECT_TRUE(testing::SameDouble(rmse.values[2], results.flights[2].trajectory.ate.rmse));
  EXPECT_TRUE(std::isnan(rmse.values[1]));
  const Hdf5Dataset length = ReadHdf5Dataset(path_, "/flights/rpe/length");
  ASSERT_EQ(length.dims, (std::vector<unsigned long long>{results.flights.size(), 4}));
  EXPECT_EQ(length.values[4 * 4 + 3], 2.0);
}

TEST_F(CampaignStoreTest, StackedLayoutIsWhatH5pyUsersIndex) {
  const doe::CampaignResults results = RandomResults(rng_, design_, 2, true);
  WriteCampaignHdf5(path_, results);
  const Hdf5Dataset fit = ReadHdf5Dataset(path_, "/flights/noise/fit");
  const unsigned long long n = results.flights.size();
  ASSERT_EQ(fit.dims, (std::vector<unsigned long long>{n, 3, 5}));
  // flight 5, axis y, term T_B
  EXPECT_TRUE(testing::SameDouble(fit.values[(5 * 3 + 1) * 5 + 2], results.flights[5].noise[1].fit.t_b));
  std::size_t model = 0;
  while (results.flights[model].ident.A.size() == 0) ++model;
  const Hdf5Dataset a = ReadHdf5Dataset(path_, "/flights/ident/A");
  ASSERT_EQ(a.dims, (std::vector<unsigned long long>{n, 3, 3}));
  EXPECT_TRUE(testing::SameDouble(a.values[model * 9 + 1 * 3 + 2], results.flights[model].ident.A(1, 2)));
  const Hdf5Dataset start = ReadHdf5Dataset(path_, "/flights/allan/start");
  const Hdf5Dataset tau = ReadHdf5Dataset(path_, "/flights/allan/tau");
  const auto& want = results.flights[7].noise[2].tau;
  const std::size_t s = static_cast<std::size_t>(start.values[7 * 3 + 2]);
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_TRUE(testing::SameDouble(tau.values[s + i], want[i]));
}

TEST_F(CampaignStoreTest, TruncatedFileIsAnErrorNamingThePath) {
  WriteCampaignHdf5(path_, RandomResults(rng_, design_, 2, true));
  fs::resize_file(path_, fs::file_size(path_) / 2);
  const std::string error = ReadError(path_);
  EXPECT_NE(error.find("'" + path_ + "'"), std::string::npos) << error;
  EXPECT_NE(error.find("truncated"), std::string::npos) << error;
}

TEST_F(CampaignStoreTest, FileThatIsNotHdf5IsAnError) {
  { std::ofstream(path_) << "campaign,run\n0,1\n"; }
  EXPECT_NE(ReadError(path_).find("'" + path_ + "' is not an HDF5 file"), std::string::npos) << ReadError(path_);
  EXPECT_NE(ReadError(path_ + ".none").find("does not exist"), std::string::npos);
}

TEST_F(CampaignStoreTest, FlightFileIsRefusedByItsFormat) {
  FlightFileInfo info;
  info.scenario_name = "thesis";
  info.run = 1;
  WriteFlightHdf5(path_, {}, info);
  const std::string error = ReadError(path_);
  EXPECT_NE(error.find("has the format 'vodoe-flight', not 'vodoe-campaign'"), std::string::npos) << error;
}

TEST_F(CampaignStoreTest, MissingDatasetIsNamed) {
  WriteCampaignHdf5(path_, RandomResults(rng_, design_, 1, true));
  {
    const hid_t file = H5Fopen(path_.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(file, 0);
    ASSERT_GE(H5Ldelete(file, "/flights/noise/se", H5P_DEFAULT), 0);
    H5Fclose(file);
  }
  const std::string error = ReadError(path_);
  EXPECT_NE(error.find("'" + path_ + "' has no dataset '/flights/noise/se'"), std::string::npos) << error;
}

TEST_F(CampaignStoreTest, WrongShapeIsNamed) {
  WriteCampaignHdf5(path_, RandomResults(rng_, design_, 1, true));
  {
    const hid_t file = H5Fopen(path_.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(file, 0);
    ASSERT_GE(H5Ldelete(file, "/flights/duration", H5P_DEFAULT), 0);
    const hsize_t n = 3;
    const hid_t space = H5Screate_simple(1, &n, nullptr);
    const hid_t set = H5Dcreate2(file, "/flights/duration", H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    ASSERT_GE(set, 0);
    H5Dclose(set);
    H5Sclose(space);
    H5Fclose(file);
  }
  const std::string error = ReadError(path_);
  EXPECT_NE(error.find("'/flights/duration' of shape 3, expected " + std::to_string(design_.runs.size())),
            std::string::npos)
      << error;
}

TEST_F(CampaignStoreTest, WriteIntoAMissingDirectoryNamesThePath) {
  const std::string path = (dir_ / "no" / "results.h5").string();
  try {
    WriteCampaignHdf5(path, RandomResults(rng_, design_, 1, true));
    FAIL() << "wrote into a directory that does not exist";
  } catch (const CampaignFileError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ".partial"), std::string::npos) << e.what();
  }
}

TEST_F(CampaignStoreTest, MergeOfShardsEqualsTheUnshardedResults) {
  doe::CampaignResults all = RandomResults(rng_, design_, 3, true);
  std::vector<doe::CampaignResults> shards = Split(all, 2);
  ASSERT_FALSE(shards[0].flights.empty());
  ASSERT_FALSE(shards[1].flights.empty());
  // Through the files, as `vodoe merge` does; the order of the shards does not matter.
  for (int s = 0; s < 2; ++s) {
    const std::string p = (dir_ / ("shard" + std::to_string(s) + ".h5")).string();
    WriteCampaignHdf5(p, shards[s]);
    shards[s] = ReadCampaignHdf5(p);
  }
  const doe::CampaignResults merged = MergeCampaignShards({shards[1], shards[0]});
  all.anova.clear();  // recomputed by the caller, with its transforms
  all.anova_transforms.clear();
  ExpectSameResults(all, merged);
}

TEST_F(CampaignStoreTest, MergeRefusesAFlightHeldTwice) {
  const doe::CampaignResults all = RandomResults(rng_, design_, 2, true);
  std::vector<doe::CampaignResults> shards = Split(all, 2);
  shards[1].flights.push_back(shards[0].flights[3]);
  const doe::FlightResult& f = shards[0].flights[3];
  const std::string error = MergeError(shards);
  EXPECT_NE(error.find("(campaign " + std::to_string(f.campaign) + ", run " + std::to_string(f.run) +
                       ") is in both 'a.h5' and 'b.h5'"),
            std::string::npos)
      << error;
}

TEST_F(CampaignStoreTest, MergeNamesTheMissingFlightsAndTheirShard) {
  const doe::CampaignResults all = RandomResults(rng_, design_, 2, true);
  std::vector<doe::CampaignResults> shards = Split(all, 3);
  shards.pop_back();  // the last shard, 3/3 (1-based, as --shard counts), not given
  const std::string error = MergeError(shards);
  // Flight 2 in (campaign, run) order is campaign 1, run sheet index 2: shard 3 of 3.
  const std::size_t flights = 2 * design_.runs.size(), missing = flights / 3;  // i % 3 == 2
  EXPECT_NE(error.find(std::to_string(missing) + " of " + std::to_string(flights) +
                       " flights are missing: (campaign 0, run " + std::to_string(design_.runs[2].run) + ") of shard 3/3"),
            std::string::npos)
      << error;
}

TEST_F(CampaignStoreTest, MergeRefusesShardsOfAnotherRun) {
  const doe::CampaignResults all = RandomResults(rng_, design_, 1, true);
  std::vector<doe::CampaignResults> shards = Split(all, 2);
  shards[1].seed = 3;
  std::string error = MergeError(shards);
  EXPECT_NE(error.find("'b.h5' has seed 3 but 'a.h5' has 18446744073709551557"), std::string::npos) << error;
  shards = Split(all, 2);
  shards[1].scenario_text += "# edited\n";
  error = MergeError(shards);
  EXPECT_NE(error.find("'b.h5' was run from another scenario text than 'a.h5'"), std::string::npos) << error;
  EXPECT_NE(MergeError({}).find("No shard files"), std::string::npos);
}

}  // namespace
}  // namespace vodoe::results
