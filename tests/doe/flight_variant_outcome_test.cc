// What each flight variant of the design search buys (doe/flight_variant_outcome.h), on screened
// designs written by hand: its best design is the cheapest whose analytic lower bound reaches the
// target (or the strongest when none does), the scenario's flight's best allocation is priced
// under it, and the sentence quotes both with the right relative costs.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "doe/design_search.h"
#include "doe/flight_variant.h"
#include "doe/flight_variant_outcome.h"

namespace vodoe::doe {
namespace {

SearchDesign Design(const std::string& name, int variant, double cost, int flights, double low, double high,
                    std::vector<int> counts) {
  SearchDesign d;
  d.name = name;
  d.variant = variant;
  d.cost = cost;
  d.flights = flights;
  d.joint_low = low;
  d.joint_high = high;
  d.counts = std::move(counts);
  return d;
}

std::vector<FlightVariant> Variants() {
  std::vector<FlightVariant> v(3);
  v[0].name = "the scenario's flight";
  v[1].name = "6 laps";
  v[1].changes = {"trajectory.laps: 6 in every cell (over the flight section)"};
  v[1].cell_settings = {"trajectory.laps: 6", "trajectory.laps: 6"};
  v[1].same_as = {1, 1};
  v[2].name = "short";
  return v;
}

std::vector<SearchDesign> Screened() {
  return {Design("A", 0, 10.0, 10, 0.50, 0.60, {2, 3}),  Design("B", 0, 20.0, 10, 0.85, 0.90, {5, 5}),
          Design("B2", 0, 20.0, 12, 0.88, 0.90, {6, 6}), Design("C", 0, 30.0, 16, 0.95, 0.97, {8, 8}),
          Design("F", 1, 7.0, 4, 0.70, 0.75, {2, 2}),    Design("D", 1, 8.0, 4, 0.82, 0.86, {2, 2}),
          Design("E", 1, 25.0, 10, 0.97, 0.99, {5, 5}),  Design("G", 2, 5.0, 4, 0.30, 0.35, {2, 2}),
          Design("H", 2, 40.0, 10, 0.60, 0.65, {5, 5})};
}

TEST(FlightVariantOutcome, BestIsTheCheapestReachingDesignOrTheStrongest) {
  const std::vector<FlightVariantOutcome> out = SummariseFlightVariants(Variants(), Screened(), 0.8);
  ASSERT_EQ(out.size(), 3u);
  // Variant 0: B and B2 cost the same; B has fewer flights.
  EXPECT_EQ(out[0].best.name, "B");
  EXPECT_TRUE(out[0].best.reaches);
  EXPECT_FALSE(out[0].base_design.found);
  EXPECT_EQ(out[1].best.name, "D");  // F is cheaper but short of the target
  EXPECT_EQ(out[1].changes, Variants()[1].changes);
  EXPECT_EQ(out[1].same_as, (std::vector<int>{1, 1}));
  // B's allocation (5 per cell) under variant 1 is E.
  EXPECT_EQ(out[1].base_design.name, "E");
  // Variant 2 reaches nothing: its strongest, H, at B's allocation too.
  EXPECT_EQ(out[2].best.name, "H");
  EXPECT_FALSE(out[2].best.reaches);
  EXPECT_EQ(out[2].base_design.name, "H");
}

TEST(FlightVariantOutcome, SummarySaysWhatTheVariantChangesInCostAndPower) {
  const std::vector<FlightVariantOutcome> out = SummariseFlightVariants(Variants(), Screened(), 0.8);
  EXPECT_EQ(out[0].summary,
            "With the scenario's flight, the cheapest design whose analytic joint power reaches 0.80 is 'B' (10 flights, "
            "cost 20.0, joint power 0.85–0.90).");
  // 8 against 20: 60 % less; B's allocation costs 25 under it (25 % more) with power 0.97–0.99.
  EXPECT_EQ(out[1].summary,
            "Its cheapest design whose analytic joint power reaches 0.80, 'D' (4 flights, cost 8.0, joint power 0.82–0.86), "
            "costs 60 % less than the scenario's flight's, 'B' (10 flights, cost 20.0, joint power 0.85–0.90). Flown under "
            "this variant, the scenario's flight's design costs 25.0 (25 % more than its 20.0), and its joint power is "
            "0.97–0.99 instead of 0.85–0.90.");
  EXPECT_NE(out[2].summary.find("No design of this variant reaches a joint power of 0.80 analytically (the strongest is 'H'"),
            std::string::npos)
      << out[2].summary;
  // H is B's allocation: said once, with its power.
  EXPECT_NE(out[2].summary.find("It is the scenario's flight's allocation, flown under this variant: its joint power is "
                                "0.60–0.65 instead of 0.85–0.90."),
            std::string::npos)
      << out[2].summary;
}

TEST(FlightVariantOutcome, TheBaseAllocationAsTheVariantsBestIsSaidOnce) {
  // Variant 1's best is B's allocation itself, at the same power.
  std::vector<SearchDesign> screened = {Design("B", 0, 20.0, 10, 0.85, 0.85, {5, 5}),
                                        Design("E", 1, 25.0, 10, 0.85, 0.85, {5, 5})};
  const std::vector<FlightVariantOutcome> out = SummariseFlightVariants(Variants(), screened, 0.8);
  EXPECT_NE(out[1].summary.find("costs 25 % more than the scenario's flight's, 'B' (10 flights, cost 20.0, joint power 0.85)."),
            std::string::npos)
      << out[1].summary;
  EXPECT_NE(out[1].summary.find("It is the scenario's flight's allocation, flown under this variant: its joint power stays 0.85."),
            std::string::npos)
      << out[1].summary;
}

TEST(FlightVariantOutcome, WithoutAReachingBaseTheSentenceSaysSo) {
  std::vector<SearchDesign> screened = {Design("A", 0, 10.0, 10, 0.50, 0.60, {2, 3}),
                                        Design("D", 1, 8.0, 4, 0.82, 0.86, {2, 2})};
  const std::vector<FlightVariantOutcome> out = SummariseFlightVariants(Variants(), screened, 0.8);
  EXPECT_NE(out[0].summary.find("no design reaches a joint power of 0.80 analytically; the strongest is 'A'"),
            std::string::npos)
      << out[0].summary;
  EXPECT_NE(out[1].summary.find("with the scenario's flight no design reaches it (the strongest is 'A'"), std::string::npos)
      << out[1].summary;
  EXPECT_FALSE(out[1].base_design.found);  // A's allocation {2, 3} is not among variant 1's
  EXPECT_EQ(out[2].summary, "This variant has no screened design to compare.");
}

}  // namespace
}  // namespace vodoe::doe
