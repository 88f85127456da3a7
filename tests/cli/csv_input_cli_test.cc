// The CSV and log inputs of the commands end to end (issue 14's reader cases): a UTF-8
// byte-order mark and CRLF line ends are read as plain files are; a directory given as a CSV or
// log path is refused as "is a directory"; a 2 GiB file of NUL bytes fails on its first line in
// `allan` (also --stream), `ident`, `anova` and `regress` with memory far below its size;
// samples of ±1e308 make `allan` fail naming the column instead of printing inf.
#include <cmath>
#include <string>

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "cli/cli_test_support.h"

namespace vodoe::testing {
namespace {

// The largest resident set of any child process waited for so far, in bytes.
long PeakChildResidentBytes() {
  rusage usage{};
  getrusage(RUSAGE_CHILDREN, &usage);
  return usage.ru_maxrss * 1024L;
}

int ErrorLines(const CliResult& r) { return CountLines(r.err); }

// A small 2x2 replicated campaign table: height (1, 2) × yf (no, yes), response y.
std::string CampaignCsv(const std::string& newline) {
  const char* rows[] = {"1,no,1.0",  "2,no,2.1",  "1,yes,1.4", "2,yes,3.0",
                        "1,no,0.9",  "2,no,2.3",  "1,yes,1.6", "2,yes,2.8"};
  std::string text = "height,yf,y" + newline;
  for (const char* row : rows) text += std::string(row) + newline;
  return text;
}

std::string SeriesCsv(const std::string& header, int n) {
  std::string text = header + "\n";
  for (int i = 0; i < n; ++i) text += std::to_string(std::sin(0.7 * i * i) + 0.01 * i) + "\n";
  return text;
}

TEST(CsvInputCli, ByteOrderMarkIsStrippedFromTheFirstColumnName) {
  const std::string dir = ScratchDir("csv_input_bom");
  WriteFile(dir + "/bom.csv", "\xEF\xBB\xBF" + SeriesCsv("height", 400));
  WriteFile(dir + "/plain.csv", SeriesCsv("height", 400));
  const CliResult bom = RunVodoe("allan --csv '" + dir + "/bom.csv' --column height --rate 10 --format json", dir);
  const CliResult plain = RunVodoe("allan --csv '" + dir + "/plain.csv' --column height --rate 10 --format json", dir);
  EXPECT_EQ(bom.status, 0) << bom.err;
  EXPECT_EQ(bom.out, plain.out);
  WriteFile(dir + "/campaign.csv", "\xEF\xBB\xBF" + CampaignCsv("\n"));
  const CliResult anova = RunVodoe("anova --csv '" + dir + "/campaign.csv' --response y --factors height,yf", dir);
  EXPECT_EQ(anova.status, 0) << anova.err;
}

TEST(CsvInputCli, CrlfFilesGiveTheSameResultsAsLfFiles) {
  const std::string dir = ScratchDir("csv_input_crlf");
  WriteFile(dir + "/lf.csv", CampaignCsv("\n"));
  WriteFile(dir + "/crlf.csv", CampaignCsv("\r\n"));
  for (const std::string& command : {std::string("anova --response y --factors height,yf --format json"),
                                    std::string("regress --response y --terms height --by yf --format json")}) {
    const CliResult lf = RunVodoe(command + " --csv '" + dir + "/lf.csv'", dir);
    const CliResult crlf = RunVodoe(command + " --csv '" + dir + "/crlf.csv'", dir);
    EXPECT_EQ(lf.status, 0) << command << ": " << lf.err;
    EXPECT_EQ(crlf.status, 0) << command << ": " << crlf.err;
    EXPECT_EQ(crlf.out, lf.out) << command;
  }
}

TEST(CsvInputCli, DirectoryGivenAsCsvOrLogIsRefused) {
  const std::string dir = ScratchDir("csv_input_dir");
  ::mkdir((dir + "/data.csv").c_str(), 0755);
  for (const std::string& command :
       {std::string("allan --column y --rate 1"), std::string("allan --column y --rate 1 --stream"),
        std::string("anova --response y --factors a"), std::string("regress --response y --terms a"),
        std::string("ident --inputs u --outputs y")}) {
    const CliResult r = RunVodoe(command + " --csv '" + dir + "/data.csv'", dir);
    EXPECT_EQ(r.status, 1) << command;
    EXPECT_EQ(ErrorLines(r), 1) << command << ": " << r.err;
    EXPECT_NE(r.err.find(dir + "/data.csv: is a directory, not a CSV file"), std::string::npos) << command << ": " << r.err;
  }
  // A manifest whose first VO log is a directory.
  ::mkdir((dir + "/logs").c_str(), 0755);
  std::string manifest = ReadWholeFile(std::string(VODOE_SOURCE_DIR) + "/docs/example_manifest.yaml");
  const std::string from = "logs/run01_vo.txt";
  manifest.replace(manifest.find(from), from.size(), "logs");
  WriteFile(dir + "/campaign.yaml", manifest);
  const CliResult r = RunVodoe("analyze '" + dir + "/campaign.yaml' --out '" + dir + "/out'", dir);
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(ErrorLines(r), 1) << r.err;
  EXPECT_NE(r.err.find("/logs: is a directory, not a log file"), std::string::npos) << r.err;
}

TEST(CsvInputCli, TwoGigabytesOfNulBytesFailOnTheFirstLineInConstantMemory) {
  const std::string dir = ScratchDir("csv_input_nul");
  const std::string path = dir + "/nul.csv";
  const int fd = ::open(path.c_str(), O_CREAT | O_TRUNC | O_WRONLY, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::ftruncate(fd, off_t{2} << 30), 0);  // sparse: no disk space
  ::close(fd);
  for (const std::string& command :
       {std::string("allan --column y --rate 1"), std::string("allan --column y --rate 1 --stream"),
        std::string("anova --response y --factors a,b"), std::string("regress --response y --terms a"),
        std::string("ident --inputs u --outputs y")}) {
    const CliResult r = RunVodoe(command + " --csv '" + path + "'", dir);
    EXPECT_EQ(r.status, 1) << command;
    EXPECT_EQ(ErrorLines(r), 1) << command << ": " << r.err;
    EXPECT_NE(r.err.find(path + ":1:1: the CSV file holds a NUL byte"), std::string::npos) << command << ": " << r.err;
  }
  // Each process read one 1 MiB block of the 2 GiB; allow the executable and the sanitizers.
  EXPECT_LT(PeakChildResidentBytes(), 256L << 20);
  std::remove(path.c_str());
}

TEST(CsvInputCli, GarbageRowsFailOnTheirLine) {
  const std::string dir = ScratchDir("csv_input_garbage");
  std::string text = "u,y,a,b\n1,2,x,p\n";
  text += "\x01\x02garbage-without-commas\n";
  for (int i = 0; i < 20000; ++i) text += "1,2,x,p\n";
  WriteFile(dir + "/g.csv", text);
  for (const std::string& command :
       {std::string("allan --column y --rate 1"), std::string("allan --column y --rate 1 --stream"),
        std::string("anova --response y --factors a,b"), std::string("regress --response y --terms u"),
        std::string("ident --inputs u --outputs y")}) {
    const CliResult r = RunVodoe(command + " --csv '" + dir + "/g.csv'", dir);
    EXPECT_EQ(r.status, 1) << command;
    EXPECT_EQ(ErrorLines(r), 1) << command << ": " << r.err;
    EXPECT_NE(r.err.find(dir + "/g.csv:3: row has 1 fields but the header has 4"), std::string::npos) << command << ": " << r.err;
  }
}

TEST(CsvInputCli, AllanOfSamplesNearTheLargestDoubleFailsNamingTheColumn) {
  const std::string dir = ScratchDir("csv_input_huge");
  std::string text = "y\n";
  for (int i = 0; i < 200; ++i) text += (i % 3 == 0 ? "1e308\n" : "-1e308\n");
  WriteFile(dir + "/huge.csv", text);
  for (const std::string& extra : {std::string(""), std::string(" --fit nkgm"), std::string(" --stream")}) {
    const CliResult r = RunVodoe("allan --csv '" + dir + "/huge.csv' --column y --rate 1" + extra, dir);
    EXPECT_EQ(r.status, 1) << extra;
    EXPECT_EQ(ErrorLines(r), 1) << extra << ": " << r.err;
    EXPECT_NE(r.err.find("Column 'y' of " + dir + "/huge.csv: The Allan variance at tau = "), std::string::npos)
        << extra << ": " << r.err;
    EXPECT_EQ(r.out.find("inf"), std::string::npos) << extra << ": " << r.out;
  }
  WriteFile(dir + "/beyond.csv", "y\n1\n1e309\n");
  const CliResult beyond = RunVodoe("allan --csv '" + dir + "/beyond.csv' --column y --rate 1", dir);
  EXPECT_EQ(beyond.status, 1);
  EXPECT_NE(beyond.err.find("beyond.csv:3:1: column 'y' holds '1e309', which is beyond the range of a double"),
            std::string::npos)
      << beyond.err;
}

}  // namespace
}  // namespace vodoe::testing
