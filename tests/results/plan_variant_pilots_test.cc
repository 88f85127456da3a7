// The planner's section on the design search's flight variants (results/plan_variant_pilots.h),
// on a search written by hand: per variant its name (escaped), what it changes, the sentence, and
// per cell the settings, the mean minutes, the pilot flights it holds (own or shared with the
// variant that flies them) and each response's cell mean and standard deviation; the search's
// page carries it, and a search without flight variants has no such section.
#include "results/plan_variant_pilots.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

#include "results/plan_report.h"

namespace vodoe::results {
namespace {

// A 2^1 search (height 1 or 2 m), N_x, 8 pilot flights per cell; variant 1 changes the 2 m cell only.
doe::DesignSearch Search() {
  doe::DesignSearch s;
  s.scenario = "hand";
  s.pilot_flights = 8;
  doe::SearchPilot p;
  p.factors = {"height"};
  p.level_labels = {{"1", "2"}};
  p.levels = {{0}, {1}};
  p.responses = {"N_x"};
  p.minutes = {0.5, 0.75};
  p.means = {{1.0e-4, 1.25e-4}};
  p.variances = {{4.0e-12, 9.0e-12}};
  p.counts = {{8, 8}};
  doe::SearchPilot q = p;
  q.minutes[1] = 2.25;
  q.means[0][1] = 1.3e-4;
  q.variances[0][1] = 1.0e-12;
  q.counts[0][1] = 6;  // two fits failed
  s.pilot = p;
  s.variant_pilots = {p, q};
  doe::FlightVariantOutcome a, b;
  a.name = "the scenario's flight";
  a.cell_settings = {"", ""};
  a.same_as = {0, 0};
  a.summary = "With the scenario's flight, the cheapest design is 'x'.";
  b.name = "6 laps <at> 2 m";
  b.changes = {"trajectory.laps: 6 at height 2 (1 of 2 cells)"};
  b.cell_settings = {"", "trajectory.laps: 6"};
  b.same_as = {0, 1};
  b.summary = "Its cheapest design costs 60 % less.";
  s.variant_outcomes = {a, b};
  return s;
}

TEST(PlanVariantPilots, EachVariantsPilotPerCellWithItsSharedFlights) {
  std::ostringstream h;
  WriteFlightVariantPilots(h, Search());
  const std::string page = h.str();
  EXPECT_NE(page.find("<h2>Flight variants and their pilots</h2>"), std::string::npos);
  EXPECT_NE(page.find("from a pilot of 8 flights per cell"), std::string::npos);
  EXPECT_NE(page.find("<h3>Variant 0: the scenario's flight</h3>"), std::string::npos);
  EXPECT_NE(page.find("<h3>Variant 1: 6 laps &lt;at&gt; 2 m</h3>"), std::string::npos) << page;
  EXPECT_NE(page.find("Flies the scenario's flight section and <code>flight.cells</code> as written."), std::string::npos);
  EXPECT_NE(page.find("Changes: trajectory.laps: 6 at height 2 (1 of 2 cells)."), std::string::npos);
  EXPECT_NE(page.find("Its cheapest design costs 60 % less."), std::string::npos);
  // Variant 1's 1 m cell holds variant 0's flights; its 2 m cell flies its own, longer, and is shaded.
  EXPECT_NE(page.find("<td class=\"text\">height 1</td><td class=\"text\">—</td><td>0.5</td><td class=\"text\">8, shared "
                      "with 'the scenario's flight'</td><td>0.0001</td><td>2e-06</td>"),
            std::string::npos)
      << page;
  EXPECT_NE(page.find("<tr style=\"background: #fdf3d8\"><td class=\"text\">height 2</td><td class=\"text\">trajectory.laps: "
                      "6</td><td>2.25</td><td class=\"text\">8, own</td><td>0.00013 (6 values)</td><td>1e-06</td>"),
            std::string::npos)
      << page;
  // Variant 0's cells are its own, none shaded.
  EXPECT_NE(page.find("<td class=\"text\">height 2</td><td class=\"text\">—</td><td>0.75</td><td class=\"text\">8, own</td>"
                      "<td>0.000125</td><td>3e-06</td>"),
            std::string::npos);
  std::size_t shaded = 0;
  for (std::size_t at = page.find("background: #fdf3d8"); at != std::string::npos; at = page.find("background: #fdf3d8", at + 1)) {
    ++shaded;
  }
  EXPECT_EQ(shaded, 1u);
}

TEST(PlanVariantPilots, TheSearchPageCarriesItOnlyWithFlightVariants) {
  const std::filesystem::path dir = std::filesystem::path(testing::BuildDir()) / "test-scratch" / "plan_variant_pilots";
  std::filesystem::remove_all(dir);
  const auto page_of = [&](const doe::DesignSearch& s, const std::string& name) {
    std::ifstream in(WritePlanSearchReport(s, (dir / name).string(), /*gnuplot=*/""));
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  doe::DesignSearch with = Search();
  EXPECT_NE(page_of(with, "with").find("Flight variants and their pilots"), std::string::npos);
  doe::DesignSearch without = Search();
  without.variant_pilots.clear();
  without.variant_outcomes.clear();
  const std::string plain = page_of(without, "without");
  EXPECT_EQ(plain.find("Flight variants"), std::string::npos);
  EXPECT_NE(plain.find("Pareto front (analytic)"), std::string::npos);
  std::ostringstream nothing;
  WriteFlightVariantPilots(nothing, without);
  EXPECT_TRUE(nothing.str().empty());
}

}  // namespace
}  // namespace vodoe::results
