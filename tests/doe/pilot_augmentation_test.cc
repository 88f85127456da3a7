// The augmentation planner (doe/pilot_augmentation.h) against known truths.
//
// Calibration. The assurance is a predictive probability: averaged over pilots it equals the rate
// at which the recommended campaigns succeed when the truths the pilots are flown from are drawn
// from the prior its bootstrap assumes (flat in the cell means, flat in log σ: the reference prior
// of doe/pilot_bootstrap.h). So each pilot here is flown from its own truth — the A effect
// uniform on (−2, 2), each cell's log σ uniform on (log ¼, log 4), wide against what a pilot of 6
// flights per cell resolves — the planner recommends, the recommended runs are flown from that
// truth 200 times with the pilot's own flights, and the mean difference realised − predicted over
// the pilots must be within 3 standard errors of 0: a planner that took the pilot's estimates as
// the truth (no bootstrap), or re-drew the pilot, fails it. Under one fixed truth the same average
// is not an identity (a predictive power averaged over pilots is pulled toward the middle, as
// every Bayesian predictive power is); measured: 0.92 predicted for 0.94 realised at δ = 1,
// σ = 1 | 2, and 0.94 for 0.89 at δ = 0.7 (README, "Augmenting a flown pilot").
//
// Where the variance is. A pilot whose cells at B = hi vary four times as much (exactly: values
// built with those sample variances): the pooled F test's power is highest with the flights added
// at B = lo — because the test then turns liberal (its size above 1.5 alpha) — so those candidates
// are flagged and never recommended.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <random>

#include "doe/pilot_augmentation.h"

namespace vodoe::doe {
namespace {

bool Quick() { return std::getenv("VODOE_TEST_QUICK") != nullptr; }

struct Truth {
  double effect = 0.0;                 // A, on the ±1 coding
  std::vector<double> sd = std::vector<double>(4, 1.0);
  double Mean(int cell) const { return 10.0 + ((cell & 1) ? effect : -effect); }
};

PilotData FlyPilot(const Truth& truth, int per_cell, std::mt19937_64& gen) {
  std::normal_distribution<double> z;
  PilotData p;
  p.factors = {"A", "B"};
  p.level_labels = {{"lo", "hi"}, {"lo", "hi"}};
  p.responses = {"y"};
  p.values.assign(1, {});
  for (int r = 0; r < per_cell; ++r) {
    for (int c = 0; c < 4; ++c) {
      p.cells.push_back(c);
      p.minutes.push_back(1.0);
      p.values[0].push_back(truth.Mean(c) + truth.sd[static_cast<std::size_t>(c)] * z(gen));
    }
  }
  p.source = "pilot";
  return p;
}

AugmentSpec Spec() {
  AugmentSpec s;
  s.draws = Quick() ? 60 : 150;
  s.campaigns_per_draw = 8;
  s.max_added = 6;
  s.cost_per_flight = 1.0;
  s.cost_per_minute = 0.0;
  s.target = 0.8;
  s.seed = 17;
  s.threads = 2;
  return s;
}

TEST(PilotAugmentation, PredictedAssuranceMatchesTheRealisedJointPowerOverPilots) {
  const int pilots = Quick() ? 40 : 150, realised_campaigns = 200;
  AugmentSpec spec = Spec();
  spec.max_added = 4;
  const std::vector<AugmentTarget> targets = {{"y", "A"}};
  std::mt19937_64 gen(2026);
  std::uniform_real_distribution<double> effect(-0.75, 0.75), log_sd(std::log(0.25), std::log(4.0));
  double predicted = 0.0, realised = 0.0, d_sum = 0.0, d_ss = 0.0;
  int recommended = 0;
  for (int i = 0; i < pilots; ++i) {
    Truth truth;
    truth.effect = effect(gen);
    for (double& sd : truth.sd) sd = std::exp(log_sd(gen));
    const PilotData pilot = FlyPilot(truth, 10, gen);
    const Augmentation a = PlanAugmentation(pilot, targets, spec);
    if (a.chosen < 0) continue;
    ++recommended;
    const AugmentCandidate& c = a.candidates[static_cast<std::size_t>(a.chosen)];
    TruthDraw known;
    for (int cell = 0; cell < 4; ++cell) {
      known.means.push_back(truth.Mean(cell));
      known.variances.push_back(truth.sd[static_cast<std::size_t>(cell)] * truth.sd[static_cast<std::size_t>(cell)]);
    }
    // Flown from the truth with streams the planner never used (another seed).
    const AugmentedCampaign campaign(pilot, c.added, targets, spec);
    const AugmentedCampaign::Outcome o = campaign.Simulate({known}, 99, static_cast<std::uint32_t>(i), realised_campaigns);
    const double r = static_cast<double>(o.joint) / o.campaigns, d = r - c.assurance;
    predicted += c.assurance;
    realised += r;
    d_sum += d;
    d_ss += d * d;
  }
  ASSERT_GE(recommended, pilots / 4);
  const double n = recommended, mean_d = d_sum / n, sd_d = std::sqrt((d_ss - n * mean_d * mean_d) / (n - 1));
  std::cout << "mean predicted assurance " << predicted / n << ", realised joint power " << realised / n << " over "
            << recommended << " pilots with a recommendation (difference " << mean_d << ", s.e. " << sd_d / std::sqrt(n)
            << ")\n";
  EXPECT_LT(std::abs(mean_d), 3.0 * sd_d / std::sqrt(n));
}

TEST(PilotAugmentation, AllocationsThatMakeTheTestLiberalAreNotRecommended) {
  // Five flights per cell with sample variance exactly 1 (B lo) and 4 (B hi) around the true means.
  std::vector<double> z = {-1.2, -0.5, 0.0, 0.5, 1.2};
  double ss = 0.0;
  for (double x : z) ss += x * x;
  for (double& x : z) x /= std::sqrt(ss / 4.0);
  Truth truth;
  truth.effect = 0.5;
  truth.sd = {1.0, 1.0, 2.0, 2.0};
  PilotData p;
  p.factors = {"A", "B"};
  p.level_labels = {{"lo", "hi"}, {"lo", "hi"}};
  p.responses = {"y"};
  p.values.assign(1, {});
  for (double x : z) {
    for (int c = 0; c < 4; ++c) {
      p.cells.push_back(c);
      p.minutes.push_back(1.0);
      p.values[0].push_back(truth.Mean(c) + truth.sd[static_cast<std::size_t>(c)] * x);
    }
  }
  p.source = "pilot";
  AugmentSpec spec = Spec();
  spec.max_added = 8;
  const Augmentation a = PlanAugmentation(p, {{"y", "A"}}, spec);
  std::cout << a.verdict << "\n";
  // The pooled F test of A with more flights at B lo is liberal (its size above 1.5 alpha), with
  // more at B hi conservative; the liberal ones are never recommended.
  bool quiet = false, loud = false;
  for (const AugmentCandidate& c : a.candidates) {
    if (c.name == "2^2: add 0 at B hi, 8 at B lo") {
      quiet = true;
      EXPECT_FALSE(c.valid);
      EXPECT_GT(c.target_size[0], 0.075);
      EXPECT_NE(c.note.find("liberal"), std::string::npos);
      std::cout << c.name << ": size " << c.target_size[0] << "\n";
    }
    if (c.name == "2^2: add 8 at B hi, 0 at B lo") {
      loud = true;
      EXPECT_TRUE(c.valid);
      EXPECT_LT(c.target_size[0], 0.05);
    }
    if (c.kind == "replicates") {
      EXPECT_NEAR(c.target_size[0], 0.05, 0.01) << c.name;  // balanced: nearly exact
    }
  }
  EXPECT_TRUE(quiet && loud);
  const int pick = a.chosen >= 0 ? a.chosen : a.best;
  ASSERT_GE(pick, 0);
  EXPECT_TRUE(a.candidates[static_cast<std::size_t>(pick)].valid);
}

TEST(PilotAugmentation, AHalfFractionPilotIsOfferedItsFoldOversWhichDeAlias) {
  PilotData p;
  p.factors = {"A", "B", "C"};
  p.level_labels = {{"-", "+"}, {"-", "+"}, {"-", "+"}};
  p.responses = {"y"};
  p.values.assign(1, {});
  std::mt19937_64 gen(3);
  std::normal_distribution<double> z;
  const std::vector<int> half = {0b001, 0b010, 0b100, 0b111};  // I = ABC: the cells with an even number of low levels
  for (int r = 0; r < 3; ++r) {
    for (int c : half) {
      p.cells.push_back(c);
      p.minutes.push_back(2.0);
      p.values[0].push_back(((c & 1) ? 1.0 : 0.0) + z(gen));
    }
  }
  p.source = "half";
  const PilotFit fit = FitPilot(p, 0, "auto");
  EXPECT_EQ(fit.model, "main");  // the fraction aliases the two-way terms
  const std::vector<AugmentCandidate> cands = AugmentationCandidates(p, 2);
  bool whole = false;
  for (const AugmentCandidate& c : cands) {
    if (c.name != "fold-over of every factor: add 1 per cell") continue;
    whole = true;
    EXPECT_EQ(c.kind, "fold-over");
    for (int cell = 0; cell < 8; ++cell) {
      const bool flown = std::find(half.begin(), half.end(), cell) != half.end();
      EXPECT_EQ(c.added[static_cast<std::size_t>(cell)], flown ? 0 : 1) << cell;
    }
    // With the fold-over the combined campaign is the full 2^3: the two-way model is estimable.
    AugmentSpec spec;
    const AugmentedCampaign combined(p, c.added, {{"y", "A*B"}}, spec);
    EXPECT_EQ(combined.Model(), "2way");
    EXPECT_TRUE(combined.TargetsInModel());
  }
  EXPECT_TRUE(whole);
  // The interaction the fraction aliases is not in the pilot's model: the verdict says so.
  AugmentSpec quick;
  quick.draws = 10;
  quick.campaigns_per_draw = 2;
  quick.max_added = 1;
  const Augmentation planned = PlanAugmentation(p, {{"y", "A*B"}}, quick);
  EXPECT_NE(planned.verdict.find("The pilot's model could not hold y: A*B (main fit)"), std::string::npos) << planned.verdict;
  // Without a fold-over the pilot's cells stay a fraction, analysed with main effects.
  AugmentSpec spec;
  std::vector<int> more(8, 0);
  for (int c : half) more[static_cast<std::size_t>(c)] = 1;
  const AugmentedCampaign aliased(p, more, {{"y", "A*B"}}, spec);
  EXPECT_EQ(aliased.Model(), "main");
  EXPECT_FALSE(aliased.TargetsInModel());
}

TEST(PilotAugmentation, TheSameOnOneAndTwoThreads) {
  std::mt19937_64 gen(5);
  const PilotData pilot = FlyPilot(Truth{.effect = 0.7, .sd = {1.0, 1.0, 2.0, 2.0}}, 3, gen);
  AugmentSpec spec = Spec();
  spec.draws = 40;
  spec.max_added = 3;
  spec.threads = 1;
  const Augmentation one = PlanAugmentation(pilot, {{"y", "A"}}, spec);
  spec.threads = 2;
  const Augmentation two = PlanAugmentation(pilot, {{"y", "A"}}, spec);
  ASSERT_EQ(one.candidates.size(), two.candidates.size());
  for (std::size_t i = 0; i < one.candidates.size(); ++i) {
    EXPECT_EQ(one.candidates[i].name, two.candidates[i].name);
    EXPECT_EQ(one.candidates[i].assurance, two.candidates[i].assurance);
    EXPECT_EQ(one.candidates[i].power_p10, two.candidates[i].power_p10);
  }
  EXPECT_EQ(one.verdict, two.verdict);
}

TEST(PilotAugmentation, ASourceThatIsNotATermIsOneSentence) {
  std::mt19937_64 gen(5);
  const PilotData pilot = FlyPilot(Truth{}, 2, gen);
  try {
    PlanAugmentation(pilot, {{"y", "height"}}, Spec());
    FAIL() << "an unknown source planned";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "The named source 'height' is not a main effect or two-factor interaction of the pilot's "
                                     "factors; name sources such as A or A*B.");
  }
  EXPECT_THROW(PlanAugmentation(pilot, {}, Spec()), std::invalid_argument);
  EXPECT_THROW(PlanAugmentation(pilot, {{"z", "A"}}, Spec()), std::invalid_argument);
}

}  // namespace
}  // namespace vodoe::doe
