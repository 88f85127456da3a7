// Tests of the planning study (doe/plan.h): the thesis' default candidates; candidates merged into
// the scenario; bad plan sections as one error at the file, line and key; the verdict's rule
// (cheapest candidate reaching the target, else the closest and its shortfall); and, on a synthetic
// scenario whose only true effect needs r = 2 replicates per cell to reach 80 % power analytically,
// that the plan flies the replicate candidates once (shared flights) and names the r = 2 candidate.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>

#include "doe/plan.h"
#include "doe/scenario.h"
#include "doe/yaml_reader.h"
#include "synthetic_plan.h"

namespace vodoe::doe {
namespace {

// The synthetic scenario of tests/doe/synthetic_plan.h: its only true effect needs r = 2 per cell
// (0.22, 0.96, 1.00 at r = 1, 2, 3), the answer the plan must give.
std::string SyntheticPlanYaml(const std::string& candidates) {
  return vodoe::testing::SyntheticPlanScenario("    campaigns: 40\n"
                                        "    responses: [N_x]\n" +
                                        candidates);
}

const char* const kReplicateCandidates =
    "    candidates:\n"
    "      - {name: r1, design: {replicates: 1}}\n"
    "      - {name: r2, design: {replicates: 2}}\n"
    "      - {name: r3, design: {replicates: 3}}\n";

std::string ErrorOf(const std::string& text) {
  try {
    ParsePlan(LoadScenarioText(text, "plan.yaml"));
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Plan, ThesisDefaultsAreTheReplicateCountsAndLongerFlights) {
  const Scenario thesis = LoadEmbeddedScenario("thesis");
  const PlanSpec spec = ParsePlan(thesis);
  ASSERT_EQ(spec.candidates.size(), 4u);
  EXPECT_EQ(spec.responses, (std::vector<std::string>{"N_x", "N_y"}));
  EXPECT_TRUE(spec.sources.empty());
  EXPECT_EQ(spec.candidates[0].design.runs.size(), 16u);
  EXPECT_EQ(spec.candidates[1].design.runs.size(), 32u);
  EXPECT_EQ(spec.candidates[2].design.runs.size(), 48u);
  EXPECT_EQ(spec.candidates[3].design.runs.size(), 16u);
  EXPECT_EQ(spec.candidates[3].scenario.simulation.flight.trajectory.laps, 6);
  EXPECT_EQ(spec.candidates[1].scenario.simulation.flight.trajectory.laps, 2);
  EXPECT_EQ(spec.candidates[2].scenario.seed, thesis.seed);  // common random numbers: one seed
  EXPECT_EQ(spec.candidates[0].name, "1 replicate per cell");
}

// The thesis scenario's text with its design's "  replicates: 1\n" and "  blocks: 1\n" lines replaced.
std::string ThesisDesign(const std::string& replicates, const std::string& blocks) {
  std::string text = LoadEmbeddedScenario("thesis").text;
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"  replicates: 1\n", replicates}, {"  blocks: 1\n", blocks}}) {
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
  }
  return text;
}

constexpr const char* kCellCounts = "  replicates:\n    default: 2\n    cells:\n      - {levels: {tav: 0.6}, replicates: 3}\n";

// A scenario of per-cell counts blocked by replicate (blocks = the largest count, 3): the default
// candidates are r runs in every cell, one block per replicate of r (the scenario's 3 blocks used
// to be kept, and every candidate was refused: "split by confounding into 2, 4, 8, … blocks").
TEST(Plan, DefaultCandidatesOfPerCellCountsBlockedByReplicateBlockByTheirOwnCount) {
  const Scenario s = LoadScenarioText(ThesisDesign(kCellCounts, "  blocks: 3\n"), "cells.yaml");
  ASSERT_TRUE(BlocksByReplicate(s));
  EXPECT_EQ(LargestCellCount(s, s.design), 3);
  const PlanSpec spec = ParsePlan(s);
  ASSERT_EQ(spec.candidates.size(), 4u);
  const int replicates[] = {1, 2, 3, 1};
  for (std::size_t k = 0; k < spec.candidates.size(); ++k) {
    SCOPED_TRACE(spec.candidates[k].name);
    const Design& d = spec.candidates[k].design;
    EXPECT_EQ(d.runs.size(), 16u * static_cast<std::size_t>(replicates[k]));
    for (const DesignRun& run : d.runs) EXPECT_EQ(run.block, run.replicate + 1);
  }
}

// The same scenario with listed candidates: a design that sets replicates but not blocks is
// blocked by its own replicates, as the default candidates are (3 blocks were kept, and every
// such candidate refused: "split by confounding into 2, 4, 8, … blocks, not 3"); a candidate that
// sets its blocks keeps them. On plain counts blocked by replicate (2 in 2 blocks), r = 4 used to
// become 2 blocks by confounding, silently another blocking than the scenario's.
TEST(Plan, ListedCandidatesOfAScenarioBlockedByReplicateBlockByTheirOwnCount) {
  const std::string candidates =
      "studies:\n  plan:\n    candidates:\n"
      "      - {name: two, design: {replicates: 2}}\n"
      "      - {name: four, design: {replicates: 4}}\n"
      "      - {name: default four, design: {replicates: {default: 4}}}\n"
      "      - {name: one block, design: {replicates: 2, blocks: 1}}\n"
      "      - {name: longer, flight: {trajectory: {laps: 4}}}\n";
  const PlanSpec spec = ParsePlan(LoadScenarioText(ThesisDesign(kCellCounts, "  blocks: 3\n") + candidates, "cells.yaml"));
  ASSERT_EQ(spec.candidates.size(), 5u);
  // Runs: 16 cells × r; "default four" keeps the rule (3 at TAV 0.6) over a default of 4; "longer"
  // is the scenario's design (2, 3 at TAV 0.6: 8 × 2 + 8 × 3).
  const std::size_t runs[] = {32, 64, 8 * 4 + 8 * 3, 32, 8 * 2 + 8 * 3};
  const int blocks[] = {2, 4, 4, 1, 3};
  for (std::size_t k = 0; k < spec.candidates.size(); ++k) {
    SCOPED_TRACE(spec.candidates[k].name);
    const Design& d = spec.candidates[k].design;
    EXPECT_EQ(d.runs.size(), runs[k]);
    EXPECT_EQ(spec.candidates[k].scenario.design.blocks, blocks[k]);
    if (blocks[k] > 1) {
      for (const DesignRun& run : d.runs) EXPECT_EQ(run.block, run.replicate + 1);
    }
  }
  const PlanSpec four = ParsePlan(LoadScenarioText(ThesisDesign("  replicates: 2\n", "  blocks: 2\n") + "studies:\n  plan:\n    candidates:\n"
                                                         "      - {name: four, design: {replicates: 4}}\n", "two.yaml"));
  EXPECT_EQ(four.candidates[0].scenario.design.blocks, 4);
  for (const DesignRun& run : four.candidates[0].design.runs) EXPECT_EQ(run.block, run.replicate + 1);
}

TEST(Plan, CandidatesAreMergedIntoTheScenario) {
  const PlanSpec spec = ParsePlan(LoadScenarioText(SyntheticPlanYaml(
      "    target: 0.9\n    sources: [height]\n    candidates:\n"
      "      - {name: long, design: {replicates: 2}, flight: {trajectory: {laps: 2}}}\n"
      "      - name: two factors\n"
      "        factors: [{name: height, unit: m, levels: [1, 2]}, {name: cam, levels: ['a', 'b']}]\n"
      "        design: {replicates: 2}\n"), "plan.yaml"));
  ASSERT_EQ(spec.candidates.size(), 2u);
  EXPECT_EQ(spec.target, 0.9);
  EXPECT_EQ(spec.campaigns, 40);
  EXPECT_EQ(spec.sources, (std::vector<std::string>{"height"}));
  const Scenario& a = spec.candidates[0].scenario;
  EXPECT_EQ(a.simulation.flight.trajectory.laps, 2);
  EXPECT_EQ(a.simulation.flight.trajectory.hover_time, 0.5);  // merged, not replaced
  EXPECT_EQ(a.design.replicates, 2);
  EXPECT_EQ(spec.candidates[0].design.runs.size(), 8u);
  EXPECT_EQ(spec.candidates[1].scenario.factors.size(), 2u);
  EXPECT_EQ(spec.candidates[1].design.runs.size(), 8u);
  EXPECT_EQ(spec.candidates[1].scenario.name, "synthetic/two factors");
}

TEST(Plan, BadPlanSectionsAreOneErrorAtTheFileLineAndKey) {
  const std::string unknown = ErrorOf(SyntheticPlanYaml("    candidates:\n      - {name: a, desing: {replicates: 2}}\n"));
  EXPECT_NE(unknown.find("plan.yaml:26:19: studies.plan.candidates[0]: unknown key 'desing'"), std::string::npos) << unknown;
  const std::string twice = ErrorOf(SyntheticPlanYaml("    candidates:\n      - {name: a}\n      - {name: a}\n"));
  EXPECT_NE(twice.find("studies.plan.candidates[1].name: the candidate name 'a' is given twice"), std::string::npos) << twice;
  const std::string bad_design = ErrorOf(SyntheticPlanYaml(
      "    candidates:\n      - {name: half, design: {type: fractional, fraction: 1, generators: ['height = cam']}}\n"));
  EXPECT_NE(bad_design.find("plan.yaml:26:9: studies.plan.candidates[0]: the candidate 'half' is not a valid campaign: design"),
            std::string::npos)
      << bad_design;
  const std::string empty = ErrorOf(SyntheticPlanYaml("    candidates: []\n"));
  EXPECT_NE(empty.find("studies.plan.candidates: expected a list of one or more candidates"), std::string::npos) << empty;
  const std::string response = ErrorOf(SyntheticPlanYaml("    target: 1.5\n"));
  EXPECT_NE(response.find("studies.plan.target: expected a power strictly between 0 and 1"), std::string::npos) << response;
}

PlanCandidateResult Candidate(const std::string& name, double minutes, double worst, bool reaches) {
  PlanCandidateResult c;
  c.name = name;
  c.flights = 16;
  c.flight_minutes = minutes;
  c.worst_power = worst;
  c.worst_source = "N_x: light";
  c.reaches_target = reaches;
  return c;
}

TEST(Plan, VerdictIsTheCheapestCandidateReachingTheTargetElseTheClosest) {
  PlanStudy plan;
  plan.target = 0.8;
  plan.candidates = {Candidate("a", 30, 0.5, false), Candidate("b", 60, 0.9, true), Candidate("c", 45, 0.85, true)};
  DecidePlan(plan);
  EXPECT_EQ(plan.chosen, 2);
  EXPECT_NE(plan.verdict.find("Fly 'c'"), std::string::npos) << plan.verdict;
  plan.candidates = {Candidate("a", 30, 0.5, false), Candidate("b", 60, 0.7, false)};
  DecidePlan(plan);
  EXPECT_EQ(plan.chosen, -1);
  EXPECT_EQ(plan.verdict, "No candidate reaches 0.80 for every named source; the closest is 'b', where N_x: light has "
                          "power 0.70, short by 0.10.");
}

TEST(Plan, TheVerdictStatesTheChosenDesignsSpuriousEffectRisk) {
  PlanStudy plan;
  plan.target = 0.8;
  plan.candidates = {Candidate("a", 30, 0.9, true)};
  PlanCandidateResult& c = plan.candidates[0];
  c.any_null = {.analysed = 100, .rejected = 41};
  c.any_null_rate = 0.41;
  c.any_null_low = 0.32;
  c.any_null_high = 0.51;
  PlanSourceResult tav;
  tav.response = "N_x";
  tav.source = "tav";
  tav.mc_power = 0.27;
  tav.null_check.computed = true;
  tav.null_check.flagged = true;
  tav.null_check.cause = NullSourceCause::kArtefact;
  PlanSourceResult cam = tav;
  cam.source = "cam";
  cam.mc_power = 0.05;
  cam.null_check.flagged = false;
  cam.null_check.cause = NullSourceCause::kNone;
  c.sources = {tav, cam};
  DecidePlan(plan);
  EXPECT_NE(plan.verdict.find("Its spurious-effect risk: P(at least one null source significant) = 0.41 [0.32, 0.51]; "
                              "null sources rejected more (or less) often than alpha 0.05: N_x: tav 0.27 (estimator artefact)."),
            std::string::npos)
      << plan.verdict;
  EXPECT_EQ(plan.verdict.find("cam"), std::string::npos) << plan.verdict;  // within MC error: not listed
}

TEST(Plan, SyntheticScenarioNeedsTwoReplicatesAndThePlanSaysSo) {
  const Scenario s = LoadScenarioText(SyntheticPlanYaml(kReplicateCandidates), "synthetic.yaml");
  PlanSpec spec = ParsePlan(s);
  if (std::getenv("VODOE_TEST_QUICK")) spec.campaigns = 20;  // the sanitizer build
  spec.threads = 2;
  // The three candidates differ only in their replicates: one study, the 12 flights per campaign
  // of r = 3 shared (24 would be flown without sharing).
  EXPECT_EQ(PlanFlightCount(spec), static_cast<std::size_t>(12 * spec.campaigns));
  const PlanStudy plan = RunPlanStudy(s, spec, nullptr);
  EXPECT_EQ(plan.flights_flown, static_cast<std::size_t>(12 * spec.campaigns));
  ASSERT_EQ(plan.candidates.size(), 3u);
  for (const PlanCandidateResult& c : plan.candidates) {
    EXPECT_EQ(c.group, 0);
    ASSERT_FALSE(c.sources.empty()) << c.name;
    EXPECT_EQ(c.sources[0].source, "height");
    EXPECT_TRUE(c.sources[0].named);
    EXPECT_EQ(c.sources[0].truth, TrueEffect::kYes);
    ASSERT_EQ(c.terms.size(), 1u);
    EXPECT_EQ(c.terms[0].response, "N_x");
    EXPECT_GT(c.terms[0].flights, 0);
    EXPECT_TRUE(std::isfinite(c.terms[0].rel_rmse));
  }
  // The construction: not reachable at r = 1, reached analytically at r = 2.
  const PlanSourceResult& r1 = plan.candidates[0].sources[0];
  const PlanSourceResult& r2 = plan.candidates[1].sources[0];
  EXPECT_FALSE(r1.analytic_power >= 0.8) << r1.analytic_power;
  EXPECT_GE(r2.analytic_power, 0.8);
  EXPECT_GE(r2.mc_power, 0.8);
  EXPECT_NEAR(plan.candidates[1].flight_minutes, 2 * plan.candidates[0].flight_minutes, 1e-9);
  EXPECT_EQ(plan.chosen, 1) << plan.verdict;
  EXPECT_NE(plan.verdict.find("Fly 'r2'"), std::string::npos) << plan.verdict;
}

}  // namespace
}  // namespace vodoe::doe
