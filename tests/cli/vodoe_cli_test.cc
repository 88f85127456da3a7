// End-to-end: the `vodoe` dispatcher itself — help, version, unknown commands.
#include <gtest/gtest.h>

#include "cli/cli_test_support.h"

namespace vodoe::testing {
namespace {

TEST(VodoeCli, HelpListsEveryCommand) {
  const CliResult r = RunVodoe("--help");
  ASSERT_EQ(r.status, 0);
  for (const char* command : {"design", "simulate", "allan", "anova", "regress", "ident"}) {
    EXPECT_NE(r.out.find(std::string("  ") + command + " "), std::string::npos) << command << " missing in:\n" << r.out;
  }
}

TEST(VodoeCli, NoCommandOrAnUnknownOneIsAUsageError) {
  const CliResult none = RunVodoe("");
  EXPECT_EQ(none.status, 2);
  EXPECT_NE(none.err.find("usage: vodoe COMMAND"), std::string::npos);
  const CliResult unknown = RunVodoe("desing");
  EXPECT_EQ(unknown.status, 2);
  EXPECT_EQ(CountLines(unknown.err), 1);
  EXPECT_NE(unknown.err.find("unknown command 'desing'"), std::string::npos) << unknown.err;
}

TEST(VodoeCli, EveryCommandAnswersHelp) {
  for (const char* command : {"design", "simulate", "allan", "anova", "regress", "ident"}) {
    const CliResult r = RunVodoe(std::string(command) + " --help");
    EXPECT_EQ(r.status, 0) << command << ": " << r.err;
    EXPECT_NE(r.out.find("--help"), std::string::npos) << command;
  }
}

TEST(VodoeCli, UnknownOptionIsAUsageErrorNamingIt) {
  const CliResult r = RunVodoe("design --colour red");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(CountLines(r.err), 1);
  EXPECT_NE(r.err.find("colour"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace vodoe::testing
