#include "results/flight_journal.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "results/journal_line.h"
#include "results/random_results.h"

namespace vodoe::results {
namespace {

using testing::ExpectSameFlight;
using testing::RandomFlight;

namespace fs = std::filesystem;

class FlightJournalTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("vodoe_journal_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
            std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    path_ = (dir_ / "results.journal").string();
    header_ = {.scenario_name = "thesis", .scenario_hash = HashText("seed: 1\n"), .seed = 18446744073709551557ULL,
               .campaigns = 4, .shard_index = 1, .shard_count = 3, .analysis = "noise=nkgm anova=2way"};
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string ReadAll() const {
    std::ifstream in(path_, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }
  void WriteAll(const std::string& text) const {
    std::ofstream out(path_, std::ios::binary | std::ios::trunc);
    out << text;
  }
  std::string ErrorOfOpen(const JournalHeader& header, bool resume) const {
    try {
      FlightJournal::Open(path_, header, resume);
    } catch (const JournalError& e) {
      return e.what();
    }
    return "";
  }

  fs::path dir_;
  std::string path_;
  JournalHeader header_;
  std::mt19937_64 rng_{20261213};
};

TEST_F(FlightJournalTest, JsonLineRoundTripsEveryFieldExactly) {
  // Random bit patterns (subnormals, huge exponents, −0), NaN and ±inf in every double field.
  for (int i = 0; i < 200; ++i) {
    const doe::FlightResult f = RandomFlight(rng_, i % 4, i + 1, i % 5 == 0 ? 0 : 1 + i % 6);
    const std::string line = FlightResultToJsonLine(f);
    EXPECT_EQ(line.find('\n'), std::string::npos) << "a journal line must be one line";
    ExpectSameFlight(f, FlightResultFromJsonLine(line));
    if (HasFailure()) break;
  }
}

TEST_F(FlightJournalTest, NonFiniteValuesAreWrittenAsNamedStrings) {
  doe::FlightResult f = RandomFlight(rng_, 0, 1, 3);
  f.duration = std::numeric_limits<double>::quiet_NaN();
  f.tracking_rms = -std::numeric_limits<double>::infinity();
  const std::string line = FlightResultToJsonLine(f);
  EXPECT_NE(line.find("\"duration\":\"nan\""), std::string::npos) << line.substr(0, 300);
  EXPECT_NE(line.find("\"tracking_rms\":\"-inf\""), std::string::npos);
  EXPECT_EQ(line.find("null"), std::string::npos) << "nlohmann writes null for NaN, which would lose the value";
}

TEST_F(FlightJournalTest, BadLineNamesTheKey) {
  std::string line = FlightResultToJsonLine(RandomFlight(rng_, 0, 1, 3));
  const std::size_t at = line.find("\"vo_samples\":");
  ASSERT_NE(at, std::string::npos);
  line.replace(at, 13, "\"vo_sample\":");
  try {
    FlightResultFromJsonLine(line);
    FAIL() << "a missing key was accepted";
  } catch (const JournalError& e) {
    EXPECT_NE(std::string(e.what()).find("'vo_samples' is missing"), std::string::npos) << e.what();
  }
  EXPECT_THROW(FlightResultFromJsonLine("{\"campaign\": 0"), JournalError);
}

// Found by fuzz/journal_fuzzer (issue 14): a number beyond the range of a double (the fuzzer
// made "0.0004e0773819473992573") is an out_of_range, not a parse_error, in nlohmann's parser;
// it escaped the reader and ended `vodoe run --resume` in std::terminate.
TEST_F(FlightJournalTest, NumberBeyondTheDoubleRangeIsAJournalErrorNotACrash) {
  std::string line = FlightResultToJsonLine(RandomFlight(rng_, 0, 1, 3));
  const std::size_t at = line.find("\"duration\":");
  ASSERT_NE(at, std::string::npos);
  line.insert(at + 11, "0.0004e0773819473992573,\"x\":");
  try {
    FlightResultFromJsonLine(line);
    FAIL() << "a number beyond the double range was accepted";
  } catch (const JournalError& e) {
    EXPECT_NE(std::string(e.what()).find("the line is not valid JSON"), std::string::npos) << e.what();
  }
  // The same in the header line of a journal being resumed.
  {
    FlightJournal journal = FlightJournal::Open(path_, header_, false);
  }
  std::string text = ReadAll();
  text.insert(1, "\"big\":1e999,");
  WriteAll(text);
  EXPECT_EQ(ErrorOfOpen(header_, true).rfind(path_ + ":1: ", 0), 0u) << ErrorOfOpen(header_, true);
}

TEST_F(FlightJournalTest, AppendFromTwoThreadsKeepsEveryLineWhole) {
  const int per_thread = std::getenv("VODOE_TEST_QUICK") ? 40 : 150;
  std::vector<doe::FlightResult> flights;
  for (int i = 0; i < 2 * per_thread; ++i) flights.push_back(RandomFlight(rng_, i % 4, i / 4 + 1, 3));
  {
    FlightJournal journal = FlightJournal::Open(path_, header_, /*resume=*/false);
    EXPECT_TRUE(journal.Finished().empty());
    auto work = [&](int first) {
      for (int i = first; i < 2 * per_thread; i += 2) journal.Append(flights[i]);
    };
    std::thread a(work, 0), b(work, 1);
    a.join();
    b.join();
  }
  FlightJournal back = FlightJournal::Open(path_, header_, /*resume=*/true);
  ASSERT_EQ(back.Finished().size(), flights.size());
  // Lines of the two threads interleave in any order; each must be one flight, whole.
  for (const doe::FlightResult& f : back.Finished()) {
    const int i = (f.run - 1) * 4 + f.campaign;
    ASSERT_GE(i, 0);
    ASSERT_LT(i, static_cast<int>(flights.size()));
    ExpectSameFlight(flights[i], f);
  }
}

TEST_F(FlightJournalTest, ResumeReadsBackAndContinuesTheFile) {
  const doe::FlightResult f1 = RandomFlight(rng_, 0, 1, 3), f2 = RandomFlight(rng_, 0, 2, 0),
                          f3 = RandomFlight(rng_, 1, 1, 4);
  {
    FlightJournal journal = FlightJournal::Open(path_, header_, false);
    journal.Append(f1);
    journal.Append(f2);
  }
  {
    FlightJournal journal = FlightJournal::Open(path_, header_, true);
    ASSERT_EQ(journal.Finished().size(), 2u);
    ExpectSameFlight(f1, journal.Finished()[0]);
    ExpectSameFlight(f2, journal.Finished()[1]);
    journal.Append(f3);
  }
  FlightJournal journal = FlightJournal::Open(path_, header_, true);
  ASSERT_EQ(journal.Finished().size(), 3u);
  ExpectSameFlight(f3, journal.Finished()[2]);
  // Opening without resume starts over.
  EXPECT_TRUE(FlightJournal::Open(path_, header_, false).Finished().empty());
  EXPECT_TRUE(FlightJournal::Open(path_, header_, true).Finished().empty());
}

TEST_F(FlightJournalTest, TornLastLineIsDroppedAndTruncatedThenAppendWorks) {
  const doe::FlightResult f1 = RandomFlight(rng_, 0, 1, 3), f2 = RandomFlight(rng_, 0, 2, 3),
                          f3 = RandomFlight(rng_, 0, 3, 3);
  {
    FlightJournal journal = FlightJournal::Open(path_, header_, false);
    journal.Append(f1);
    journal.Append(f2);
  }
  const std::string whole = ReadAll();
  ASSERT_EQ(whole.back(), '\n');
  const std::size_t last_begin = whole.rfind('\n', whole.size() - 2) + 1;
  // The process died half-way through writing f2's line.
  const std::size_t cut = last_begin + (whole.size() - last_begin) / 2;
  WriteAll(whole.substr(0, cut));
  {
    FlightJournal journal = FlightJournal::Open(path_, header_, true);
    ASSERT_EQ(journal.Finished().size(), 1u);
    ExpectSameFlight(f1, journal.Finished()[0]);
    EXPECT_EQ(fs::file_size(path_), last_begin) << "the torn line must be truncated away";
    journal.Append(f2);
    journal.Append(f3);
  }
  FlightJournal journal = FlightJournal::Open(path_, header_, true);
  ASSERT_EQ(journal.Finished().size(), 3u);
  ExpectSameFlight(f2, journal.Finished()[1]);
  ExpectSameFlight(f3, journal.Finished()[2]);
}

TEST_F(FlightJournalTest, CompleteButDamagedLastLineIsDroppedToo) {
  {
    FlightJournal journal = FlightJournal::Open(path_, header_, false);
    journal.Append(RandomFlight(rng_, 0, 1, 3));
  }
  const std::size_t good = fs::file_size(path_);
  WriteAll(ReadAll() + "{\"campaign\":0,\"run\":2,\"desi\n");
  FlightJournal journal = FlightJournal::Open(path_, header_, true);
  EXPECT_EQ(journal.Finished().size(), 1u);
  EXPECT_EQ(fs::file_size(path_), good);
}

TEST_F(FlightJournalTest, DamagedMiddleLineIsAnErrorWithItsLineNumber) {
  {
    FlightJournal journal = FlightJournal::Open(path_, header_, false);
    for (int run = 1; run <= 3; ++run) journal.Append(RandomFlight(rng_, 0, run, 3));
  }
  std::string text = ReadAll();
  // Damage line 3 (the second flight): drop a character in the middle of it.
  std::size_t begin = 0;
  for (int line = 1; line < 3; ++line) begin = text.find('\n', begin) + 1;
  text.erase(begin + 20, 1);
  WriteAll(text);
  const std::string error = ErrorOfOpen(header_, true);
  EXPECT_EQ(error.rfind(path_ + ":3: ", 0), 0u) << error;
}

TEST_F(FlightJournalTest, FlightListedTwiceIsAnError) {
  const doe::FlightResult f = RandomFlight(rng_, 2, 5, 3);
  {
    FlightJournal journal = FlightJournal::Open(path_, header_, false);
    journal.Append(f);
    journal.Append(RandomFlight(rng_, 2, 6, 3));
    journal.Append(f);
  }
  const std::string error = ErrorOfOpen(header_, true);
  EXPECT_NE(error.find(path_ + ":4: "), std::string::npos) << error;
  EXPECT_NE(error.find("campaign 2, run 5 is listed twice (first on line 2)"), std::string::npos) << error;
}

TEST_F(FlightJournalTest, HeaderMismatchNamesTheFieldAndBothValues) {
  { FlightJournal::Open(path_, header_, false); }
  JournalHeader other = header_;
  other.seed = 7;
  std::string error = ErrorOfOpen(other, true);
  EXPECT_NE(error.find("seed 18446744073709551557, this run has 7"), std::string::npos) << error;
  EXPECT_NE(error.find("another --out"), std::string::npos) << error;

  other = header_;
  other.campaigns = 5;
  error = ErrorOfOpen(other, true);
  EXPECT_NE(error.find("campaigns 4, this run has 5"), std::string::npos) << error;

  other = header_;
  other.shard_index = 2;
  error = ErrorOfOpen(other, true);
  EXPECT_NE(error.find("shard 1/3, this run has 2/3"), std::string::npos) << error;

  other = header_;
  other.scenario_hash = HashText("seed: 2\n");
  error = ErrorOfOpen(other, true);
  EXPECT_NE(error.find("scenario text (hash)"), std::string::npos) << error;

  other = header_;
  other.analysis = "noise=nk anova=2way";
  error = ErrorOfOpen(other, true);
  EXPECT_NE(error.find("analysis 'noise=nkgm anova=2way', this run has 'noise=nk anova=2way'"), std::string::npos)
      << error;
}

TEST_F(FlightJournalTest, ResumeWithoutAJournalTellsToRunWithoutResume) {
  const std::string error = ErrorOfOpen(header_, true);
  EXPECT_NE(error.find("no journal '" + path_ + "' to resume; run without --resume"), std::string::npos) << error;
  EXPECT_FALSE(fs::exists(path_));
}

TEST_F(FlightJournalTest, TornHeaderOfThisRunStartsTheJournalAgain) {
  { FlightJournal::Open(path_, header_, false); }
  const std::string header_line = ReadAll();
  const doe::FlightResult f = RandomFlight(rng_, 0, 1, 3);
  WriteAll(header_line.substr(0, header_line.size() / 2));
  {
    FlightJournal journal = FlightJournal::Open(path_, header_, true);
    EXPECT_TRUE(journal.Finished().empty());
    journal.Append(f);
  }
  EXPECT_EQ(ReadAll().rfind(header_line, 0), 0u);
  ASSERT_EQ(FlightJournal::Open(path_, header_, true).Finished().size(), 1u);
  // Half of another run's header is not this run's: refused, not overwritten.
  JournalHeader other = header_;
  other.scenario_name = "another";
  { FlightJournal::Open(path_, other, false); }
  const std::string other_line = ReadAll();
  WriteAll(other_line.substr(0, other_line.size() - 1));
  EXPECT_EQ(ErrorOfOpen(header_, true).rfind(path_ + ":1: ", 0), 0u);
}

TEST_F(FlightJournalTest, NotAJournalIsRefusedOnResume) {
  WriteAll("replicate,t,ref_x\n1,0,0\n");
  const std::string error = ErrorOfOpen(header_, true);
  EXPECT_EQ(error.rfind(path_ + ":1: ", 0), 0u) << error;
}

// ---- the per-line checksum (issue 25) -------------------------------------------------------------

// The lines of the journal as text, each without its newline.
std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::string Joined(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& l : lines) text += l + "\n";
  return text;
}

// Changes one digit of the value of `key` on `line` (a digit of "tracking_rms": 0.0123… → 0.0124…).
std::string ChangeADigit(std::string line, const std::string& key) {
  const std::size_t at = line.find("\"" + key + "\":");
  EXPECT_NE(at, std::string::npos) << key;
  const std::size_t digit = line.find_first_of("123456789", at + key.size() + 3);
  line[digit] = line[digit] == '9' ? '8' : static_cast<char>(line[digit] + 1);
  return line;
}

TEST_F(FlightJournalTest, EveryLineCarriesItsChecksum) {
  {
    FlightJournal journal = FlightJournal::Open(path_, header_, false);
    journal.Append(RandomFlight(rng_, 0, 1, 3));
  }
  const std::vector<std::string> lines = Lines(ReadAll());
  ASSERT_EQ(lines.size(), 2u);
  for (const std::string& line : lines) EXPECT_EQ(UnframeJournalLine(line).state, JournalLineState::kVerified) << line;
  EXPECT_NE(lines[0].find("\"version\":3"), std::string::npos) << lines[0];
}

TEST_F(FlightJournalTest, AChangedDigitInAFinishedFlightIsRefusedNamingTheLine) {
  {
    FlightJournal journal = FlightJournal::Open(path_, header_, false);
    for (int run = 1; run <= 3; ++run) journal.Append(RandomFlight(rng_, 0, run, 3));
  }
  const std::vector<std::string> lines = Lines(ReadAll());
  for (const std::string key : {"tracking_rms", "vo_samples", "duration"}) {
    std::vector<std::string> damaged = lines;
    damaged[2] = ChangeADigit(damaged[2], key);  // the second flight: a middle line
    const std::string text = Joined(damaged);
    WriteAll(text);
    const std::string error = ErrorOfOpen(header_, true);
    EXPECT_EQ(error.rfind(path_ + ":3: the line's checksum (crc32 ", 0), 0u) << error;
    EXPECT_NE(error.find("does not match its content"), std::string::npos) << error;
    EXPECT_NE(error.find("remove that line to fly the flight again"), std::string::npos) << error;
    EXPECT_EQ(ReadAll(), text) << "a refused resume leaves the journal as it was";
  }
  // A changed status word too.
  std::vector<std::string> damaged = lines;
  const std::size_t status = damaged[1].find("\"status\":\"") + 10;
  damaged[1][status] = damaged[1][status] == 'x' ? 'y' : 'x';
  WriteAll(Joined(damaged));
  EXPECT_EQ(ErrorOfOpen(header_, true).rfind(path_ + ":2: the line's checksum", 0), 0u);
}

TEST_F(FlightJournalTest, AChangedDigitInTheLastLineIsFlownAgainLikeATornLine) {
  const doe::FlightResult f1 = RandomFlight(rng_, 0, 1, 3), f2 = RandomFlight(rng_, 0, 2, 3);
  {
    FlightJournal journal = FlightJournal::Open(path_, header_, false);
    journal.Append(f1);
    journal.Append(f2);
  }
  std::vector<std::string> lines = Lines(ReadAll());
  const std::size_t good = lines[0].size() + lines[1].size() + 2;
  lines[2] = ChangeADigit(lines[2], "tracking_rms");
  WriteAll(Joined(lines));
  FlightJournal journal = FlightJournal::Open(path_, header_, true);
  ASSERT_EQ(journal.Finished().size(), 1u);
  ExpectSameFlight(f1, journal.Finished()[0]);
  EXPECT_EQ(fs::file_size(path_), good);
}

TEST_F(FlightJournalTest, ALineWithoutChecksumIsRefused) {
  {
    FlightJournal journal = FlightJournal::Open(path_, header_, false);
    for (int run = 1; run <= 3; ++run) journal.Append(RandomFlight(rng_, 0, run, 3));
  }
  std::vector<std::string> lines = Lines(ReadAll());
  lines[1] = std::string(UnframeJournalLine(lines[1]).payload);
  WriteAll(Joined(lines));
  const std::string error = ErrorOfOpen(header_, true);
  EXPECT_EQ(error.rfind(path_ + ":2: the line has no checksum", 0), 0u) << error;
}

// Journals of an older vodoe (version 1: bare JSON lines; version 2: the checksums alone, never
// released) hold flights identified with another noise model: a resume refuses them in one line
// and leaves them as they were.
TEST_F(FlightJournalTest, AJournalOfAnOlderVersionIsRefusedOnResume) {
  const doe::FlightResult f1 = RandomFlight(rng_, 0, 1, 3);
  for (const int version : {1, 2}) {
    const nlohmann::json head = {{"format", "vodoe-journal"}, {"version", version},
                                 {"scenario_name", header_.scenario_name}, {"scenario_hash", header_.scenario_hash},
                                 {"seed", header_.seed}, {"campaigns", header_.campaigns},
                                 {"shard_index", header_.shard_index}, {"shard_count", header_.shard_count},
                                 {"analysis", header_.analysis}};
    const std::string old = head.dump() + "\n" + FlightResultToJsonLine(f1) + "\n";
    WriteAll(old);
    const std::string error = ErrorOfOpen(header_, true);
    EXPECT_NE(error.find("the journal version is " + std::to_string(version) + ", this vodoe reads version 3"),
              std::string::npos)
        << error;
    EXPECT_NE(error.find("run without --resume to start over"), std::string::npos) << error;
    EXPECT_EQ(ReadAll(), old);
  }
}

TEST_F(FlightJournalTest, HashTextIsFnv1a64) {
  // Reference values of FNV-1a 64 (Fowler, Noll, Vo test vectors).
  EXPECT_EQ(HashText(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(HashText("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(HashText("foobar"), 0x85944171f73967e8ULL);
}

}  // namespace
}  // namespace vodoe::results
