// The CSV tables of `vodoe allan`, `anova`, `regress` and `ident` (results/csv_table.h) and the
// shared reader under them (doe/delimited_text.h): separators, quotes, comments, CRLF and a
// byte-order mark are read; every bad cell, row, header, directory and non-text file is an error
// naming the file, the line (and the column of a bad cell); a large file of garbage fails on its
// first line without reading on, in memory independent of its size; the streamed column equals
// the table's.
#include "results/csv_table.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "doe/delimited_text.h"
#include "estimation/allan/allan_variance.h"
#include "estimation/allan/streaming_allan.h"

namespace vodoe::results {
namespace {

std::string ErrorOfParse(const std::string& text, const CsvColumns& columns = {}) {
  try {
    (void)CsvTable::Parse(text, "d.csv", columns);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

std::string ScratchPath(const std::string& name) {
  return std::string(VODOE_BUILD_DIR) + "/csv_table_test_" + std::to_string(::getpid()) + "_" + name;
}

std::string WriteFile(const std::string& name, const std::string& text) {
  const std::string path = ScratchPath(name);
  std::ofstream out(path, std::ios::binary);
  out << text;
  return path;
}

// Peak resident memory of this process so far, in bytes.
long PeakResidentBytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss * 1024L;
}

TEST(CsvTable, ReadsCommaTabAndBlankSeparatedTablesWithCommentsAndQuotes) {
  const CsvTable comma = CsvTable::Parse("# run sheet\nh, \"yf\" ,y\n\n1,no,0.5\n2,\"yes\",-1e-3\n", "runs.csv");
  ASSERT_EQ(comma.Rows(), 2u);
  EXPECT_EQ(comma.Header(), (std::vector<std::string>{"h", "yf", "y"}));
  EXPECT_EQ(comma.Text("yf"), (std::vector<std::string>{"no", "yes"}));
  EXPECT_EQ(comma.Numeric("y")[1], -1e-3);
  EXPECT_EQ(comma.LineOfRow(0), 4u);
  EXPECT_EQ(comma.LineOfRow(1), 5u);
  const CsvTable tab = CsvTable::Parse("a\tb\n1\t\"x,y\"\n", "t.tsv");
  EXPECT_EQ(tab.Text("b")[0], "x,y");
  const CsvTable blanks = CsvTable::Parse("a   b\n  1  +2.5  \n", "b.txt");
  EXPECT_EQ(blanks.Numeric("b")[0], 2.5);
  const CsvTable quoted_comma = CsvTable::Parse("name,v\n\"a,b\",3\n", "q.csv", {.numeric = {"v"}, .text = {"name"}});
  EXPECT_EQ(quoted_comma.Text("name")[0], "a,b");
  EXPECT_EQ(quoted_comma.Numeric("v")[0], 3.0);
}

TEST(CsvTable, NamedColumnsAreParsedWhileReadingAndOthersSkipped) {
  const CsvTable t = CsvTable::Parse("t,ex,label\n0,1.5,a\n# gap\n0.1,nan,b\n0.2,-inf,c\n", "s.csv",
                                     {.numeric = {"ex"}, .text = {"label", "ex"}});
  ASSERT_EQ(t.Rows(), 3u);
  const Eigen::VectorXd ex = t.Numeric("ex", /*allow_non_finite=*/true);
  EXPECT_EQ(ex[0], 1.5);
  EXPECT_TRUE(std::isnan(ex[1]));
  EXPECT_EQ(ex[2], -INFINITY);
  EXPECT_EQ(t.Text("ex")[1], "nan");  // a column kept both ways
  EXPECT_EQ(t.LineOfRow(1), 4u);
  EXPECT_EQ(t.LineOfRow(2), 5u);
  try {
    (void)t.Numeric("ex");
    FAIL() << "a NaN was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()),
              "s.csv:4: column 'ex' holds the non-finite value 'nan'; remove or interpolate the sample");
  }
  EXPECT_THROW((void)t.Numeric("t"), std::logic_error);  // not kept
  EXPECT_THROW((void)t.Text("t"), std::logic_error);
}

TEST(CsvTable, BadCellsNameFileLineAndColumn) {
  const CsvColumns y{.numeric = {"y"}, .text = {}};
  EXPECT_EQ(ErrorOfParse("x,y\n1,2\n3, abc\n", y), "d.csv:3:4: column 'y' holds 'abc', which is not a number");
  EXPECT_EQ(ErrorOfParse("x,y\n1,\n", y), "d.csv:2:3: column 'y' is empty; expected a number");
  EXPECT_NE(ErrorOfParse("x,y\n1,1e309\n", y).find("d.csv:2:3: column 'y' holds '1e309', which is beyond the range of a double"),
            std::string::npos);
  EXPECT_EQ(ErrorOfParse("x,y\n1,2,3\n", y), "d.csv:2: row has 3 fields but the header has 2");
  EXPECT_EQ(ErrorOfParse("x,y\n1,2\n", {.numeric = {"z"}, .text = {}}), "d.csv:1: no column named 'z' (columns: x, y)");
  EXPECT_EQ(ErrorOfParse("x,,y\n"), "d.csv:1: header column 2 has no name");
  EXPECT_EQ(ErrorOfParse("# only a comment\n\n"), "d.csv: the file is empty (no header line)");
  // Columns kept as text are parsed on Numeric; the message still names the line.
  const CsvTable all = CsvTable::Parse("x,y\n1,2\n3,4x\n", "d.csv");
  try {
    (void)all.Numeric("y");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "d.csv:3: column 'y' holds '4x', which is not a number");
  }
  EXPECT_EQ(ErrorOfParse("x,y\n1,+-2\n", y), "d.csv:2:3: column 'y' holds '+-2', which is not a number");
}

TEST(CsvTable, ByteOrderMarkIsStrippedFromTheFirstColumnName) {
  const CsvTable t = CsvTable::Parse("\xEF\xBB\xBFheight,y\n1,2\n", "bom.csv", {.numeric = {"height"}, .text = {}});
  EXPECT_EQ(t.Header()[0], "height");
  EXPECT_EQ(t.Numeric("height")[0], 1.0);
  const std::string path = WriteFile("bom.csv", "\xEF\xBB\xBFheight\r\n3\r\n");
  EXPECT_EQ(CsvTable::Read(path, {.numeric = {"height"}, .text = {}}).Numeric("height")[0], 3.0);
  std::remove(path.c_str());
}

TEST(CsvTable, CrlfLineEndingsAreRead) {
  const CsvTable t = CsvTable::Parse("a,b\r\n1,x\r\n\r\n2,y\r\n", "crlf.csv", {.numeric = {"a"}, .text = {"b"}});
  ASSERT_EQ(t.Rows(), 2u);
  EXPECT_EQ(t.Text("b"), (std::vector<std::string>{"x", "y"}));
  EXPECT_EQ(t.Numeric("a")[1], 2.0);
  EXPECT_EQ(t.LineOfRow(1), 4u);
}

TEST(CsvTable, DirectoryAndMissingFileAreRefusedNamingThePath) {
  const std::string dir = ScratchPath("dir");
  ASSERT_EQ(::mkdir(dir.c_str(), 0755), 0);
  try {
    CsvTable::Read(dir);
    FAIL() << "a directory was read";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), dir + ": is a directory, not a CSV file; give the path of a file.");
  }
  ::rmdir(dir.c_str());
  try {
    CsvTable::Read("/nonexistent/runs.csv");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/runs.csv: cannot open the CSV file for reading"), std::string::npos);
  }
}

TEST(CsvTable, NulBytesAndEndlessLinesAreRefusedOnTheirLine) {
  EXPECT_EQ(ErrorOfParse(std::string("y\n1\n2\0\n", 7)),
            "d.csv:3:2: the CSV file holds a NUL byte, so it is not text (a binary or damaged file?); give a text file.");
  const std::string endless(5u << 20, 'x');
  EXPECT_EQ(ErrorOfParse("y\n1\n" + endless),
            "d.csv:3: the line is longer than 4194304 bytes, so this is not a CSV file of text lines (a binary or "
            "damaged file?).");
}

TEST(CsvTable, TwoGigabytesOfNulBytesFailOnTheFirstLineInConstantMemory) {
  // A sparse file: 2 GiB of NUL bytes on no disk space.
  const std::string path = ScratchPath("nul.csv");
  const int fd = ::open(path.c_str(), O_CREAT | O_TRUNC | O_WRONLY, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::ftruncate(fd, off_t{2} << 30), 0);
  ::close(fd);
  const long before = PeakResidentBytes();
  for (const bool stream : {false, true}) {
    try {
      if (stream) {
        StreamCsvColumn(path, "y", 1024, [](const double*, std::size_t) {});
      } else {
        CsvTable::Read(path, {.numeric = {"y"}, .text = {}});
      }
      FAIL() << "a file of NUL bytes was read";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(path + ":1:1: the CSV file holds a NUL byte"), std::string::npos) << e.what();
    }
  }
  // The reader holds one 1 MiB block; allow for the allocator and the sanitizers.
  EXPECT_LT(PeakResidentBytes() - before, 64L << 20);
  std::remove(path.c_str());
}

TEST(CsvTable, GarbageAfterAGoodHeaderFailsOnItsFirstLine) {
  std::string text = "t,y\n0,1\n";
  text += "zzzz,qqqq\n";
  for (int i = 0; i < 100000; ++i) text += "1,2\n";
  EXPECT_EQ(ErrorOfParse(text, {.numeric = {"t", "y"}, .text = {}}), "d.csv:3:1: column 't' holds 'zzzz', which is not a number");
}

TEST(CsvTable, ReadsLargeFilesAcrossBlockBoundaries) {
  std::string text = "t,v\n";
  char line[64];
  for (int i = 0; i < 300000; ++i) {
    std::snprintf(line, sizeof line, "%d,%.17g\n", i, std::sin(0.001 * i) * 1e-3);
    text += line;
    if (i % 50000 == 0) text += "# checkpoint\n";
  }
  const std::string path = WriteFile("large.csv", text);
  const CsvTable t = CsvTable::Read(path, {.numeric = {"t", "v"}, .text = {}});
  ASSERT_EQ(t.Rows(), 300000u);
  const Eigen::VectorXd v = t.Numeric("v");
  const Eigen::VectorXd k = t.Numeric("t");
  for (int i = 0; i < 300000; i += 997) {
    EXPECT_EQ(k[i], i);
    EXPECT_EQ(v[i], std::sin(0.001 * i) * 1e-3);
  }
  EXPECT_EQ(t.LineOfRow(0), 2u);
  EXPECT_EQ(t.LineOfRow(1), 4u);          // after the first checkpoint comment
  EXPECT_EQ(t.LineOfRow(299999), 300000u + 1u + 6u);
  std::vector<double> streamed;
  const std::int64_t count = StreamCsvColumn(path, "v", 4096, [&](const double* p, std::size_t n) {
    EXPECT_LE(n, 4096u);
    streamed.insert(streamed.end(), p, p + n);
  });
  ASSERT_EQ(count, 300000);
  ASSERT_EQ(streamed.size(), 300000u);
  for (std::size_t i = 0; i < streamed.size(); ++i) ASSERT_EQ(streamed[i], v[static_cast<Eigen::Index>(i)]) << i;
  std::remove(path.c_str());
}

TEST(CsvTable, StreamedColumnNamesBadAndNonFiniteCells) {
  const std::string path = WriteFile("stream_bad.csv", "a,y\n1,2\n2,nan\n");
  try {
    StreamCsvColumn(path, "y", 16, [](const double*, std::size_t) {});
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), path + ":3:3: column 'y' holds the non-finite value 'nan'; remove or interpolate the sample");
  }
  EXPECT_THROW(StreamCsvColumn(path, "q", 16, [](const double*, std::size_t) {}), std::runtime_error);
  std::remove(path.c_str());
}

TEST(CsvTable, StreamedColumnFeedsTheStreamingAllanVarianceAsTheTableFeedsTheBatchOne) {
  std::string text = "# comment\r\nt,ex\r\n";
  char line[64];
  for (int i = 0; i < 5000; ++i) {
    std::snprintf(line, sizeof line, "%d,%.17g\r\n", i, std::sin(0.3 * i * i) + 1e-3 * i);
    text += line;
  }
  const std::string path = WriteFile("stream_allan.csv", text);
  estimation::StreamingAllanVariance stream(10.0);
  StreamCsvColumn(path, "ex", 777, [&](const double* v, std::size_t n) { stream.Add(v, static_cast<std::int64_t>(n)); });
  const estimation::AllanResult streamed = stream.Result();
  const estimation::AllanResult batch =
      estimation::ComputeAllanVariance(CsvTable::Read(path, {.numeric = {"ex"}, .text = {}}).Numeric("ex"), 10.0);
  ASSERT_EQ(streamed.m, batch.m);
  for (std::size_t i = 0; i < batch.m.size(); ++i) EXPECT_NEAR(streamed.avar[i] / batch.avar[i], 1.0, 1e-12);
  std::remove(path.c_str());
}

TEST(DelimitedText, SplitsFieldsAndParsesNumbersAsDocumented) {
  std::vector<std::string_view> f;
  doe::SplitFields("1.0 2,\t3 ,,4", doe::FieldSeparator::kBlanksOrComma, f);
  EXPECT_EQ(f, (std::vector<std::string_view>{"1.0", "2", "3", "4"}));
  doe::SplitFields("a,,\"b\" ,", doe::FieldSeparator::kComma, f);
  EXPECT_EQ(f, (std::vector<std::string_view>{"a", "", "b", ""}));
  double v = 0.0;
  EXPECT_EQ(doe::ParseNumber("+3e2", v), doe::NumberParse::kOk);
  EXPECT_EQ(v, 300.0);
  EXPECT_EQ(doe::ParseNumber("NaN", v), doe::NumberParse::kOk);
  EXPECT_TRUE(std::isnan(v));
  EXPECT_EQ(doe::ParseNumber("1e-400", v), doe::NumberParse::kOutOfRange);
  EXPECT_EQ(doe::ParseNumber("0x10", v), doe::NumberParse::kNotANumber);
  EXPECT_EQ(doe::ParseNumber("1 ", v), doe::NumberParse::kNotANumber);
  EXPECT_EQ(doe::ParseNumber("", v), doe::NumberParse::kNotANumber);
  EXPECT_EQ(doe::DetectSeparator("a b\tc"), doe::FieldSeparator::kTab);
}

}  // namespace
}  // namespace vodoe::results
