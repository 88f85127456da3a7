// Tests of the sweep study's expansion (doe/sweep.h): a grid and a zip of key paths give the
// variants in order with their values applied and loadable texts; quoted levels stay names; the
// seeds depend on the value indices only, so appending a value leaves the other variants
// unchanged; bad sections are one ScenarioError at the file, line and key; the sweep shards
// partition all flights into equal parts; error_model.noise.scale scales every term.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>

#include "doe/flight_setup.h"
#include "doe/scenario.h"
#include "doe/small_sweep.h"
#include "doe/sweep.h"
#include "doe/yaml_reader.h"
#include "sim/vo_error/noise_coefficients.h"

namespace vodoe::doe {
namespace {

// The sweep of the thesis scenario with a sweep section appended.
Sweep ThesisWith(const std::string& sweep) {
  const Scenario thesis = LoadEmbeddedScenario("thesis");
  return ExpandSweep(LoadScenarioText(thesis.text + sweep, "sweep.yaml"));
}

std::string ErrorOf(const std::string& text) {
  try {
    ExpandSweep(LoadScenarioText(text, "bad.yaml"));
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Sweep, GridCrossesTheAxesLastFastestAndAppliesTheValues) {
  const Sweep s = ExpandSweep(LoadScenarioText(testing::SmallSweepYaml(), "small_sweep.yaml"));
  ASSERT_EQ(s.variants.size(), 4u);
  EXPECT_FALSE(s.zip);
  ASSERT_EQ(s.axes.size(), 2u);
  EXPECT_EQ(s.axes[0].label, "laps");
  EXPECT_EQ(s.axes[1].label, "replicates");
  const char* names[] = {"laps-1_replicates-1", "laps-1_replicates-2", "laps-2_replicates-1", "laps-2_replicates-2"};
  for (std::size_t v = 0; v < 4; ++v) {
    const SweepVariant& variant = s.variants[v];
    EXPECT_EQ(variant.name, names[v]);
    EXPECT_EQ(variant.scenario.simulation.flight.trajectory.laps, v < 2 ? 1 : 2);
    EXPECT_EQ(variant.scenario.design.replicates, v % 2 == 0 ? 1 : 2);
    EXPECT_EQ(variant.design.runs.size(), v % 2 == 0 ? 4u : 8u);
    EXPECT_EQ(variant.scenario.name, "small/" + variant.name);
    // The text is a complete scenario without the sweep: loading it again gives the same variant.
    const Scenario again = LoadScenarioText(variant.scenario.text, "again.yaml");
    EXPECT_EQ(again.seed, variant.scenario.seed);
    EXPECT_EQ(again.simulation.flight.trajectory.laps, variant.scenario.simulation.flight.trajectory.laps);
    EXPECT_EQ(again.design.replicates, variant.scenario.design.replicates);
    EXPECT_EQ(variant.scenario.text.find("sweep:"), std::string::npos);
    // The base scenario's other settings are kept.
    EXPECT_EQ(again.simulation.flight.physics_rate, 250.0);
    EXPECT_EQ(again.simulation.error_model.cells.size(), 4u);
  }
}

TEST(Sweep, EveryVariantHasItsOwnSeedAndTheBaseRunOrder) {
  const Sweep s = ExpandSweep(LoadScenarioText(testing::SmallSweepYaml(), "small_sweep.yaml"));
  std::set<std::uint64_t> seeds;
  for (const SweepVariant& v : s.variants) {
    seeds.insert(v.scenario.seed);
    EXPECT_EQ(v.scenario.seed, VariantSeed(7, v.value_index));
    EXPECT_EQ(v.scenario.design.order_seed.value_or(0), 7u);  // the base scenario's seed 7
  }
  EXPECT_EQ(seeds.size(), 4u);
  // The two variants with one replicate per cell have the same run sheet.
  ASSERT_EQ(s.variants[0].design.runs.size(), s.variants[2].design.runs.size());
  for (std::size_t i = 0; i < s.variants[0].design.runs.size(); ++i) {
    EXPECT_EQ(s.variants[0].design.runs[i].design_point, s.variants[2].design.runs[i].design_point);
  }
}

TEST(Sweep, AppendingAValueLeavesTheOtherVariantsUnchanged) {
  const Sweep two = ThesisWith("sweep: [{key: flight.trajectory.laps, values: [2, 8]}, {key: error_model.noise.scale, values: [1]}]\n");
  const Sweep three = ThesisWith("sweep: [{key: flight.trajectory.laps, values: [2, 8, 4]}, {key: error_model.noise.scale, values: [1, 2]}]\n");
  ASSERT_EQ(two.variants.size(), 2u);
  ASSERT_EQ(three.variants.size(), 6u);
  // (laps 2, scale 1) and (laps 8, scale 1) are variants 0 and 2 of the larger sweep.
  EXPECT_EQ(two.variants[0].scenario.text, three.variants[0].scenario.text);
  EXPECT_EQ(two.variants[1].scenario.text, three.variants[2].scenario.text);
  EXPECT_NE(three.variants[0].scenario.seed, three.variants[1].scenario.seed);
}

TEST(Sweep, ZipPairsTheValuesAndQuotedLevelsStayNames) {
  const Sweep s = ThesisWith(
      "sweep:\n  zip: true\n  axes:\n    - {key: flight.vo.rate, values: [15, 30]}\n"
      "    - {key: analysis.anova.alpha, values: [0.05, 0.1]}\n");
  ASSERT_EQ(s.variants.size(), 2u);
  EXPECT_TRUE(s.zip);
  EXPECT_EQ(s.variants[1].name, "rate-30_alpha-0.1");
  EXPECT_EQ(s.variants[1].scenario.simulation.flight.vo.rate, 30.0);
  EXPECT_EQ(s.variants[1].scenario.analysis.anova.alpha, 0.1);
  EXPECT_EQ(s.variants[0].scenario.seed, VariantSeed(1, {0}));
  // yf's levels "no"/"yes" are quoted in the thesis file; re-emitted they must stay names.
  const Factor& yf = s.variants[0].scenario.factors[2];
  EXPECT_EQ(yf.name, "yf");
  EXPECT_FALSE(yf.IsQuantitative());
  EXPECT_EQ(yf.labels[1], "yes");
}

TEST(Sweep, ListItemsMappingsAndTheSeedItselfCanBeSwept) {
  const Sweep s = ThesisWith(
      "sweep:\n  - {key: seed, values: [5, 6]}\n  - {key: 'factors[1].levels', values: [[0.2, 0.4], [0.2, 0.8]]}\n"
      "  - {key: flight.vo, values: [{rate: 20, jitter: 0.001}]}\n");
  ASSERT_EQ(s.variants.size(), 4u);
  EXPECT_EQ(s.variants[0].scenario.seed, 5u);
  EXPECT_EQ(s.variants[3].scenario.seed, 6u);
  EXPECT_EQ(s.variants[1].scenario.factors[1].values[1], 0.8);
  EXPECT_EQ(s.variants[1].scenario.simulation.flight.vo.rate, 20.0);
  EXPECT_EQ(s.variants[1].scenario.simulation.flight.vo.jitter, 0.001);
}

TEST(Sweep, BadSectionsAreOneErrorAtTheFileLineAndKey) {
  const std::string base = LoadEmbeddedScenario("thesis").text;
  const int line = 1 + static_cast<int>(std::count(base.begin(), base.end(), '\n'));  // the sweep's first line
  const auto at = [&](int extra, int column) {
    return "bad.yaml:" + std::to_string(line + extra) + ":" + std::to_string(column) + ": ";
  };
  EXPECT_EQ(ErrorOf(base + "sweep:\n  - {key: flight.trajectory.lapz, values: [2, 8]}\n").rfind(
                at(1, 11) + "sweep[0].key: the scenario has no key 'flight.trajectory.lapz': flight.trajectory: unknown key 'lapz'", 0),
            0u)
      << ErrorOf(base + "sweep:\n  - {key: flight.trajectory.lapz, values: [2, 8]}\n");
  const std::string wrong_type = ErrorOf(base + "sweep:\n  - key: flight.trajectory.laps\n    values: [2, many]\n");
  EXPECT_EQ(wrong_type, at(2, 17) + "sweep[0].values[1]: the variant laps-many is not a valid scenario: "
                                    "flight.trajectory.laps: expected a number, found 'many'")
      << wrong_type;
  const std::string empty = ErrorOf(base + "sweep:\n  axes:\n    - {key: design.replicates, values: []}\n");
  EXPECT_NE(empty.find(at(2, 40) + "sweep.axes[0].values: the list of values of 'design.replicates' is empty"), std::string::npos)
      << empty;
  const std::string design = ErrorOf(base + "sweep:\n  - {key: design, values: [{type: fractional, fraction: 1, generators: [\"light = height*nope\"]}]}\n");
  EXPECT_NE(design.find(at(1, 28) + "sweep[0].values[0]: the variant design-"), std::string::npos) << design;
  EXPECT_NE(design.find("nope"), std::string::npos) << design;
  const std::string through = ErrorOf(base + "sweep:\n  - {key: seed.x, values: [1]}\n");
  EXPECT_NE(through.find(at(1, 11) + "sweep[0].key: the key path 'seed.x' does not fit the scenario: 'seed' is not a mapping"),
            std::string::npos)
      << through;
  const std::string zip = ErrorOf(base + "sweep:\n  zip: true\n  axes: [{key: seed, values: [1, 2]}, {key: flight.vo.rate, values: [15]}]\n");
  EXPECT_NE(zip.find("zip: true pairs the i-th values of every axis, but 'flight.vo.rate' has 1 values"), std::string::npos) << zip;
  EXPECT_NE(ErrorOf(base).find("bad.yaml: the scenario has no 'sweep:' section"), std::string::npos);
  EXPECT_NE(ErrorOf(base + "sweep: {axes: [], zip: maybe}\n").find("sweep.zip: expected true or false"), std::string::npos);
  EXPECT_NE(ErrorOf(base + "sweep: [{key: seed, values: [1, 1]}]\n").find("the value 1 of 'seed' is listed twice"), std::string::npos);
}

TEST(Sweep, ShardsPartitionAllFlightsOfAllVariantsIntoEqualParts) {
  const Sweep s = ExpandSweep(LoadScenarioText(testing::SmallSweepYaml(), "small_sweep.yaml"));
  const int campaigns = 3, count = 5;
  const std::vector<std::int64_t> offsets = VariantFlightOffsets(s, campaigns);
  ASSERT_EQ(offsets, (std::vector<std::int64_t>{0, 12, 36, 48}));
  std::vector<int> sizes(count, 0);
  for (std::size_t v = 0; v < s.variants.size(); ++v) {
    std::vector<int> holder(static_cast<std::size_t>(VariantFlightCount(s.variants[v], campaigns)), -1);
    for (int shard = 0; shard < count; ++shard) {
      const int k = VariantShardIndex(offsets[v], shard, count);
      for (std::size_t i = 0; i < holder.size(); ++i) {
        if (static_cast<int>(i % count) != k) continue;
        EXPECT_EQ(holder[i], -1) << "flight " << i << " of variant " << v << " in two shards";
        holder[i] = shard;
        EXPECT_EQ((offsets[v] + static_cast<std::int64_t>(i)) % count, shard);
        ++sizes[static_cast<std::size_t>(shard)];
      }
    }
    for (int h : holder) EXPECT_GE(h, 0);
  }
  for (int n : sizes) EXPECT_TRUE(n == 72 / count || n == 72 / count + 1) << n;
  EXPECT_EQ(sizes[0] + sizes[1] + sizes[2] + sizes[3] + sizes[4], 72);
}

TEST(NoiseScale, MultipliesTheAllanDeviationOfEveryTerm) {
  const Scenario base = LoadEmbeddedScenario("thesis");
  std::string text = base.text;
  const std::string policy = "non_positive_policy: thesis";
  text.replace(text.find(policy), policy.size(), policy + "\n    scale: 3");
  const Scenario scaled = LoadScenarioText(text, "scaled.yaml");
  const Design d = BuildScenarioDesign(base);
  for (const DesignRun& run : d.runs) {
    const sim::FlightSpec a = MakeFlightSpec(base, d, run), b = MakeFlightSpec(scaled, d, run);
    for (int axis = 0; axis < 3; ++axis) {
      const sim::NoiseCoefficients& x = a.error.noise[axis];
      const sim::NoiseCoefficients& y = b.error.noise[axis];
      EXPECT_NEAR(y.N, 3 * x.N, 1e-12 * y.N);
      EXPECT_NEAR(y.K, 3 * x.K, 1e-12 * y.K);
      EXPECT_NEAR(y.R, 3 * x.R, 1e-12 * y.R);
      EXPECT_DOUBLE_EQ(y.T_B, x.T_B);
      EXPECT_NEAR(y.Q_B, 9 * x.Q_B, 1e-12 * y.Q_B);
      for (double tau : {0.1, 1.0, 10.0}) {
        EXPECT_NEAR(sim::NoiseAllanVariance(y, tau), 9 * sim::NoiseAllanVariance(x, tau),
                    1e-11 * sim::NoiseAllanVariance(y, tau));
      }
    }
  }
  // Coefficients given per cell are scaled too.
  const std::string small = testing::SmallSweepYaml();
  const Scenario cells = LoadScenarioText(small.substr(0, small.find("sweep:")) + "    scale: 2\n", "cells.yaml");
  ASSERT_EQ(cells.simulation.error_model.cells.size(), 4u);
  EXPECT_EQ(cells.simulation.error_model.cells[1].coefficients[0].N, 1.2e-3);
  EXPECT_EQ(cells.simulation.error_model.cells[3].coefficients[2].K, 4.0e-2);
  text.replace(text.find("scale: 3"), 8, "scale: 0");
  try {
    LoadScenarioText(text, "scaled.yaml");
    ADD_FAILURE() << "scale 0 was accepted";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("error_model.noise.scale: expected a factor greater than 0"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace vodoe::doe
