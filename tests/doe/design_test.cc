// Factorial designs: the thesis run sheet, minimum-aberration fractions against the published
// catalogue, user generators, aliases, mixed levels, replicates, centre points, blocks, and
// the randomised run order.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <set>

#include "doe/design.h"
#include "doe/scenario.h"
#include "test_paths.h"

namespace vodoe::doe {
namespace {

std::vector<Factor> TwoLevelFactors(int k) {
  std::vector<Factor> factors;
  for (int i = 0; i < k; ++i) {
    factors.push_back({.name = std::string(1, FactorLetter(i)), .unit = "", .kind = FactorKind::kQuantitative,
                       .values = {-1, 1}, .labels = {"-1", "1"}});
  }
  return factors;
}

DesignSpec Fraction(int p, std::vector<std::string> generators = {}) {
  DesignSpec spec;
  spec.type = DesignType::kFractional;
  spec.fraction = p;
  spec.generators = std::move(generators);
  return spec;
}

int Coded(const DesignRun& run, int factor) { return run.levels[static_cast<std::size_t>(factor)].level_index == 1 ? 1 : -1; }

TEST(ThesisDesign, ListsTheSixteenRunsOfTable11InStandardOrder) {
  const YAML::Node truth = YAML::LoadFile(vodoe::testing::Fixture("thesis/thesis_models.yaml"))["runs"];
  const Scenario s = LoadEmbeddedScenario("thesis");
  const Design d = BuildDesign(s.factors, s.design, s.seed);
  ASSERT_EQ(d.runs.size(), truth.size());
  ASSERT_EQ(d.runs.size(), 16u);
  for (std::size_t i = 0; i < d.runs.size(); ++i) {
    const DesignRun& run = d.runs[i];
    EXPECT_EQ(run.run, truth[i][0].as<int>());
    EXPECT_EQ(run.std_order, truth[i][0].as<int>());
    EXPECT_DOUBLE_EQ(run.levels[0].value, truth[i][1].as<double>()) << "height of run " << run.run;
    EXPECT_DOUBLE_EQ(run.levels[1].value, truth[i][2].as<double>()) << "tav of run " << run.run;
    EXPECT_EQ(run.levels[2].label, truth[i][3].as<std::string>()) << "yf of run " << run.run;
    EXPECT_DOUBLE_EQ(run.levels[3].value, truth[i][4].as<double>()) << "light of run " << run.run;
  }
  EXPECT_FALSE(d.fraction.has_value());
  EXPECT_EQ(d.design_points, 16);
}

// Word-length patterns (A3, A4, …) of the minimum-aberration 16- and 32-run designs in the
// catalogue of Chen, Sun & Wu (1993), Table 1 (also Montgomery, Table 8.14 for resolution).
struct PublishedDesign {
  int k, p, resolution;
  std::vector<int> wlp;
};

class MinimumAberration : public ::testing::TestWithParam<PublishedDesign> {};

TEST_P(MinimumAberration, MatchesThePublishedWordLengthPattern) {
  const PublishedDesign& pub = GetParam();
  const FractionStructure s = AnalyzeFraction(pub.k, MinimumAberrationGenerators(pub.k, pub.p));
  EXPECT_EQ(s.resolution, pub.resolution);
  std::vector<int> wlp = s.wordlength_pattern;
  wlp.resize(pub.wlp.size());
  EXPECT_EQ(wlp, pub.wlp) << "2^(" << pub.k << "-" << pub.p << ")";
  EXPECT_EQ(s.defining_relation.size(), (1u << pub.p) - 1);
}

INSTANTIATE_TEST_SUITE_P(
    ChenSunWu1993, MinimumAberration,
    ::testing::Values(PublishedDesign{5, 1, 5, {0, 0, 1}}, PublishedDesign{5, 2, 3, {2, 1, 0}},
                      PublishedDesign{6, 2, 4, {0, 3, 0, 0}}, PublishedDesign{6, 3, 3, {4, 3, 0, 0}},
                      PublishedDesign{7, 3, 4, {0, 7, 0, 0, 0}}, PublishedDesign{7, 4, 3, {7, 7, 0, 0, 1}},
                      PublishedDesign{8, 4, 4, {0, 14, 0, 0, 0, 1}}, PublishedDesign{9, 5, 3, {4, 14, 8, 0, 4, 1, 0}},
                      PublishedDesign{6, 1, 6, {0, 0, 0, 1}}, PublishedDesign{7, 2, 4, {0, 1, 2, 0, 0}},
                      PublishedDesign{8, 3, 4, {0, 3, 4, 0, 0, 0}}, PublishedDesign{9, 4, 4, {0, 6, 8, 0, 0, 1, 0}},
                      PublishedDesign{10, 5, 4, {0, 10, 16, 0, 0, 5, 0, 0}},
                      PublishedDesign{8, 2, 5, {0, 0, 2, 1, 0, 0}}));

TEST(FractionalDesign, SevenFactorsInSixteenRunsIsResolutionFourWithSevenWordsOfLengthFour) {
  const Design d = BuildDesign(TwoLevelFactors(7), Fraction(3), 1);
  ASSERT_TRUE(d.fraction);
  EXPECT_EQ(d.runs.size(), 16u);
  EXPECT_EQ(d.fraction->resolution, 4);
  EXPECT_EQ(d.fraction->wordlength_pattern, (std::vector<int>{0, 7, 0, 0, 0}));
}

TEST(FractionalDesign, FiveFactorsInSixteenRunsIsResolutionFive) {
  const Design d = BuildDesign(TwoLevelFactors(5), Fraction(1), 1);
  EXPECT_EQ(d.fraction->resolution, 5);
  EXPECT_EQ(d.fraction->defining_relation, std::vector<std::string>{"ABCDE"});
}

TEST(FractionalDesign, MainEffectColumnsAreBalancedAndOrthogonal) {
  for (auto [k, p] : {std::pair{7, 3}, std::pair{9, 4}, std::pair{11, 5}}) {
    const Design d = BuildDesign(TwoLevelFactors(k), Fraction(p), 1);
    ASSERT_EQ(d.runs.size(), std::size_t{1} << (k - p));
    for (int a = 0; a < k; ++a) {
      int sum = 0;
      for (const auto& r : d.runs) sum += Coded(r, a);
      EXPECT_EQ(sum, 0) << "factor " << a;
      for (int b = a + 1; b < k; ++b) {
        int dot = 0;
        for (const auto& r : d.runs) dot += Coded(r, a) * Coded(r, b);
        EXPECT_EQ(dot, 0) << "factors " << a << ", " << b;
      }
    }
  }
}

TEST(FractionalDesign, UserGeneratorsAreHonouredInLettersNamesAndSign) {
  const Design letters = BuildDesign(TwoLevelFactors(5), Fraction(1, {"E = ABC"}), 1);
  for (const auto& r : letters.runs) EXPECT_EQ(Coded(r, 4), Coded(r, 0) * Coded(r, 1) * Coded(r, 2));
  EXPECT_EQ(letters.fraction->resolution, 4);
  EXPECT_EQ(letters.fraction->defining_relation, std::vector<std::string>{"ABCE"});

  std::vector<Factor> named = TwoLevelFactors(4);
  const char* names[] = {"height", "tav", "yf", "light"};
  for (int i = 0; i < 4; ++i) named[static_cast<std::size_t>(i)].name = names[i];
  const Design by_name = BuildDesign(named, Fraction(1, {"light = -height*tav*yf"}), 1);
  ASSERT_EQ(by_name.runs.size(), 8u);
  for (const auto& r : by_name.runs) EXPECT_EQ(Coded(r, 3), -Coded(r, 0) * Coded(r, 1) * Coded(r, 2));
  EXPECT_EQ(by_name.fraction->defining_relation, std::vector<std::string>{"-ABCD"});
}

TEST(FractionalDesign, AliasesOfEveryEffectAreItsProductsWithTheDefiningWords) {
  const Design d = BuildDesign(TwoLevelFactors(7), Fraction(3, {"E = ABC", "F = BCD", "G = ACD"}), 1);
  const auto& aliases = d.fraction->aliases;
  ASSERT_EQ(aliases.size(), 7u + 21u);
  EXPECT_EQ(aliases.at("A").size(), 7u);
  // A·ABCE = BCE, the shortest alias of A (Montgomery Example 8.x structure).
  EXPECT_NE(std::find(aliases.at("A").begin(), aliases.at("A").end(), "BCE"), aliases.at("A").end());
  // Resolution IV: two-factor interactions are aliased with each other (AB = CE).
  EXPECT_NE(std::find(aliases.at("AB").begin(), aliases.at("AB").end(), "CE"), aliases.at("AB").end());
  for (const auto& [effect, list] : aliases) {
    for (const auto& a : list) EXPECT_GE(a.size() + effect.size(), 4u) << effect << " = " << a;
  }
}

TEST(FractionalDesign, ImpossibleFractionsAreRejected) {
  EXPECT_THROW(BuildDesign(TwoLevelFactors(8), Fraction(5), 1), std::invalid_argument);   // 8 runs hold 7
  EXPECT_THROW(BuildDesign(TwoLevelFactors(4), Fraction(2), 1), std::invalid_argument);   // base of 2
  EXPECT_THROW(BuildDesign(TwoLevelFactors(5), Fraction(1, {"E = ABX"}), 1), std::invalid_argument);
  EXPECT_THROW(BuildDesign(TwoLevelFactors(5), Fraction(1, {"E = A"}), 1), std::invalid_argument);
  EXPECT_THROW(BuildDesign(TwoLevelFactors(5), Fraction(2, {"D = ABC", "E = ABD"}), 1), std::invalid_argument);
  try {
    BuildDesign(TwoLevelFactors(5), Fraction(1, {"E = ABQ"}), 1);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("design.generators[0]"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'Q'"), std::string::npos) << e.what();
  }
}

TEST(FullDesign, MixedLevelsRunInStandardOrderFirstFactorFastest) {
  std::vector<Factor> f = {
      {.name = "a", .unit = "", .kind = FactorKind::kQuantitative, .values = {1, 2, 3}, .labels = {"1", "2", "3"}},
      {.name = "b", .unit = "", .kind = FactorKind::kQualitative, .values = {NAN, NAN}, .labels = {"x", "y"}},
      {.name = "c", .unit = "", .kind = FactorKind::kQuantitative, .values = {0, 1, 2, 3}, .labels = {"0", "1", "2", "3"}}};
  const Design d = BuildDesign(f, DesignSpec{}, 1);
  ASSERT_EQ(d.runs.size(), 24u);
  for (std::size_t i = 0; i < d.runs.size(); ++i) {
    EXPECT_EQ(d.runs[i].levels[0].level_index, static_cast<int>(i % 3));
    EXPECT_EQ(d.runs[i].levels[1].level_index, static_cast<int>((i / 3) % 2));
    EXPECT_EQ(d.runs[i].levels[2].level_index, static_cast<int>(i / 6));
  }
}

TEST(FullDesign, AFactorWithoutAValuePerLevelIsRefusedNamingIt) {
  // A hand-built qualitative factor without its NaN values once crashed the run-sheet builder.
  const std::vector<Factor> f = {
      {.name = "a", .unit = "", .kind = FactorKind::kQuantitative, .values = {1, 2}, .labels = {"1", "2"}},
      {.name = "yf", .unit = "", .kind = FactorKind::kQualitative, .values = {}, .labels = {"no", "yes"}}};
  try {
    BuildDesign(f, DesignSpec{}, 1);
    FAIL() << "a factor without values was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("factor yf has 2 level labels but 0 level values"), std::string::npos)
        << e.what();
  }
}

TEST(FullDesign, ReplicatesRepeatEveryCellAndCentrePointsSitAtMidRange) {
  const Scenario thesis = LoadEmbeddedScenario("thesis");
  DesignSpec spec = thesis.design;
  spec.replicates = 3;
  spec.center_points = 2;
  const Design d = BuildDesign(thesis.factors, spec, 1);
  // 16 cells x 3 replicates + 2 centre runs x 2 yf levels x 3 replicates.
  ASSERT_EQ(d.runs.size(), 48u + 12u);
  EXPECT_EQ(d.design_points, 16 + 2);
  std::map<int, int> per_cell;
  for (const auto& r : d.runs) ++per_cell[r.design_point];
  for (int c = 0; c < 16; ++c) EXPECT_EQ(per_cell[c], 3);
  EXPECT_EQ(per_cell[16], 6);
  for (const auto& r : d.runs) {
    if (!r.center) continue;
    EXPECT_DOUBLE_EQ(r.levels[0].value, 1.5);
    EXPECT_DOUBLE_EQ(r.levels[1].value, 0.4);
    EXPECT_DOUBLE_EQ(r.levels[3].value, 175.0);
    EXPECT_GE(r.levels[2].level_index, 0);  // qualitative yf keeps a real level
  }
  std::set<std::pair<int, int>> keys;
  for (const auto& r : d.runs) EXPECT_TRUE(keys.insert({r.design_point, r.replicate}).second) << "duplicate stream key";
}

TEST(UnequalAllocation, CellRulesSetEachCellsReplicatesTheLaterRuleWinning) {
  const Scenario thesis = LoadEmbeddedScenario("thesis");  // height, tav, yf, light
  DesignSpec spec = thesis.design;
  spec.replicates = 2;
  spec.cell_replicates = {{.levels = {{1, 1}}, .replicates = 5},            // tav 0.6: 5
                          {.levels = {{1, 1}, {0, 0}}, .replicates = 3}};   // tav 0.6 and height 1: 3
  const Design d = BuildDesign(thesis.factors, spec, 1);
  std::map<int, int> per_cell;
  std::map<int, std::set<int>> replicates;
  for (const auto& r : d.runs) {
    ++per_cell[r.design_point];
    replicates[r.design_point].insert(r.replicate);
  }
  ASSERT_EQ(per_cell.size(), 16u);
  int total = 0;
  for (const auto& [c, n] : per_cell) {
    const DesignRun& any = *std::find_if(d.runs.begin(), d.runs.end(), [&](const DesignRun& r) { return r.design_point == c; });
    const int tav = any.levels[1].level_index, height = any.levels[0].level_index;
    const int want = tav == 1 ? (height == 0 ? 3 : 5) : 2;
    EXPECT_EQ(n, want) << "cell " << c;
    // The replicates of a cell are 0 … n−1: the stream keys of the equal design with n per cell.
    EXPECT_EQ(*replicates[c].rbegin(), n - 1);
    EXPECT_EQ(static_cast<int>(replicates[c].size()), n);
    total += n;
  }
  EXPECT_EQ(total, 8 * 2 + 4 * 3 + 4 * 5);
  EXPECT_EQ(static_cast<int>(d.runs.size()), total);
}

TEST(UnequalAllocation, FractionsTakeCellRulesAndARuleMatchingNoCellIsRefused) {
  DesignSpec spec = Fraction(1);  // 2^(4−1), D = ABC
  spec.cell_replicates = {{.levels = {{0, 1}}, .replicates = 3}};
  const Design d = BuildDesign(TwoLevelFactors(4), spec, 1);
  EXPECT_EQ(d.runs.size(), 4u * 1u + 4u * 3u);
  spec.cell_replicates = {{.levels = {{0, 1}, {1, 1}, {2, 1}, {3, 0}}, .replicates = 2}};  // D = ABC: no such cell
  try {
    BuildDesign(TwoLevelFactors(4), spec, 1);
    FAIL() << "a rule matching no cell of the fraction was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("design.replicates.cells[0]: its levels match no cell"), std::string::npos) << e.what();
  }
}

TEST(UnequalAllocation, BlocksAreOnePerReplicateOfTheLargestCount) {
  DesignSpec spec;
  spec.replicates = 1;
  spec.cell_replicates = {{.levels = {{0, 1}}, .replicates = 3}};
  spec.blocks = 3;
  const Design d = BuildDesign(TwoLevelFactors(3), spec, 1);
  for (const DesignRun& r : d.runs) EXPECT_EQ(r.block, r.replicate + 1);
  spec.blocks = 2;
  EXPECT_THROW(BuildDesign(TwoLevelFactors(3), spec, 1), std::invalid_argument);
}

TEST(Blocking, TwoBlocksConfoundTheHighestInteraction) {
  DesignSpec spec;
  spec.blocks = 2;
  const Design d = BuildDesign(TwoLevelFactors(4), spec, 1);
  EXPECT_EQ(d.block_words, std::vector<std::string>{"ABCD"});
  for (const auto& r : d.runs) {
    const int abcd = Coded(r, 0) * Coded(r, 1) * Coded(r, 2) * Coded(r, 3);
    EXPECT_EQ(r.block, abcd > 0 ? 2 : 1);
  }
}

TEST(Blocking, FourBlocksKeepEveryConfoundedWordAsLongAsPossible) {
  DesignSpec spec;
  spec.blocks = 4;
  const Design d = BuildDesign(TwoLevelFactors(4), spec, 1);
  ASSERT_EQ(d.block_words.size(), 3u);
  std::vector<std::size_t> lengths;
  for (const auto& w : d.block_words) lengths.push_back(w.size());
  std::sort(lengths.begin(), lengths.end());
  EXPECT_EQ(lengths, (std::vector<std::size_t>{2, 3, 3}));  // Montgomery Table 7.8: ABC, ACD, BD
  std::map<int, int> sizes;
  for (const auto& r : d.runs) ++sizes[r.block];
  for (int b = 1; b <= 4; ++b) EXPECT_EQ(sizes[b], 4);
}

TEST(Blocking, ChosenBlockGeneratorsAreHonouredAndMainEffectsAreRefused) {
  DesignSpec spec;
  spec.blocks = 2;
  spec.block_generators = {"AB"};
  const Design d = BuildDesign(TwoLevelFactors(3), spec, 1);
  EXPECT_EQ(d.block_words, std::vector<std::string>{"AB"});
  spec.block_generators = {"A"};
  EXPECT_THROW(BuildDesign(TwoLevelFactors(3), spec, 1), std::invalid_argument);
}

TEST(RunOrder, IsAPermutationWithinBlocksReproducibleAndSeeded) {
  DesignSpec spec;
  spec.replicates = 2;
  spec.blocks = 2;  // each replicate a block
  const Scenario thesis = LoadEmbeddedScenario("thesis");
  const Design a = BuildDesign(thesis.factors, spec, 7);
  const Design b = BuildDesign(thesis.factors, spec, 7);
  spec.order_seed = 8;
  const Design c = BuildDesign(thesis.factors, spec, 7);
  std::vector<int> order_a, order_c;
  for (std::size_t i = 0; i < a.runs.size(); ++i) {
    EXPECT_EQ(a.runs[i].order, b.runs[i].order);
    order_a.push_back(a.runs[i].order);
    order_c.push_back(c.runs[i].order);
    // Block 1 (replicate 1) runs before block 2.
    if (a.runs[i].block == 1) EXPECT_LE(a.runs[i].order, 16);
    else EXPECT_GT(a.runs[i].order, 16);
  }
  EXPECT_NE(order_a, order_c);
  std::vector<int> sorted = order_a;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < sorted.size(); ++i) EXPECT_EQ(sorted[i], static_cast<int>(i + 1));
  spec.randomize = false;
  const Design plain = BuildDesign(thesis.factors, spec, 7);
  for (const auto& r : plain.runs) EXPECT_EQ(r.order, r.std_order);
}

}  // namespace
}  // namespace vodoe::doe
