// The augmentation's new levels (doe/augment_cells.h, doe/pilot_augmentation.h) against closed
// forms, on synthetic pilots whose every cell has exactly the stated mean and sample variance (a
// fixed pattern of residuals), so that the pilot's fit is the truth.
//
// The cells: a new cell's mean is the fitted model evaluated at the new level's coded value
// z = 2t − 1 (checked against the model's coefficients directly), its variance log-linear inside
// the flown range and the nearest level's outside.
// A wider spacing: with a linear truth, the noncentrality of the factor's test in the combined
// campaign is s² Σ n_j (x_j − x̄)² / σ² (a one-way layout with the levels' values x_j; per level of
// the other factor) — the far level's flights multiply it, replicates add to it in proportion —
// and the planner picks flights at the far level, with fewer flights than any replicate candidate.
// A middle level under the line (curvature_sd 0): the same noncentrality is unchanged by flights at
// the centre (x_j = x̄), so they buy the main effect nothing; replicates at the ends do.
// A curvature prior on a flat pilot: the factor's 2-df test rejects when the middle mean departs
// from the ends' by more than h = σ √(2 F_crit N / (n_M (N − n_M))); the departure is δ plus the
// middle flights' noise plus the draw's uncertainty of the line, normal with variance
// curvature_sd² + σ²/n_M + σ²/N_pilot, so the assurance is 2Φ(−h / √(…)) — 0.01, 0.33, 0.61 at
// curvature_sd = 0, 1σ, 2σ.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>

#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/distributions/normal.hpp>

#include "doe/allocation_power.h"
#include "doe/augment_cells.h"
#include "doe/pilot_augmentation.h"

namespace vodoe::doe {
namespace {

bool Quick() { return std::getenv("VODOE_TEST_QUICK") != nullptr; }

// Factor 0 (quantitative, values `x`) and B (lo, hi); `per_cell` flights per cell whose sample mean
// is exactly mean(x, b) and sample variance exactly 1.
PilotData ExactPilot(const std::string& factor, const std::vector<double>& x, const std::vector<std::string>& labels,
                     const std::function<double(double, int)>& mean, int per_cell) {
  PilotData p;
  p.factors = {factor, "B"};
  p.level_labels = {labels, {"lo", "hi"}};
  p.responses = {"y"};
  p.values.assign(1, {});
  // e_i = (i − (n − 1)/2) / √(n(n + 1)/12): mean 0, sample variance 1.
  const double scale = std::sqrt(per_cell * (per_cell + 1) / 12.0);
  for (int i = 0; i < per_cell; ++i) {
    for (int c = 0; c < 4; ++c) {
      p.cells.push_back(c);
      p.minutes.push_back(1.0);
      p.values[0].push_back(mean(x[static_cast<std::size_t>(c & 1)], c >> 1) + (i - (per_cell - 1) / 2.0) / scale);
    }
  }
  p.source = "pilot";
  return p;
}

AugmentLevelSet Level(const std::string& factor, double low, double high, double value, const std::string& label) {
  AugmentLevelSet s;
  s.factor = 0;
  s.values = {value};
  s.labels = {label};
  s.low = low;
  s.high = high;
  s.name = factor + " " + label;
  return s;
}

AugmentSpec Spec(int draws, int per_draw, int max_added) {
  AugmentSpec s;
  s.draws = draws;
  s.campaigns_per_draw = per_draw;
  s.max_added = max_added;
  s.cost_per_flight = 1.0;
  s.cost_per_minute = 0.0;
  s.target = 0.8;
  s.seed = 5;
  s.threads = 2;
  return s;
}

const AugmentCandidate* Find(const Augmentation& a, const std::string& name) {
  for (const AugmentCandidate& c : a.candidates) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

// λ of factor 0 in the combined campaign by doe/allocation_power.h on the new level's cells, with
// the fit's means extended along the line.
double FactorNoncentrality(const PilotData& pilot, const AugmentCells& cells, const std::vector<int>& added) {
  const PilotFit fit = FitPilot(pilot, 0, "2way");
  const Eigen::VectorXd fitted = fit.coded * fit.beta;
  std::vector<int> counts = added;
  for (int c : pilot.cells) ++counts[static_cast<std::size_t>(cells.pilot_cell[static_cast<std::size_t>(c)])];
  const std::vector<TermPowerApprox> p =
      AllocationPower({.levels = cells.levels, .counts = counts, .terms = estimation::ModelTerms::TwoWay(2),
                       .means = ExtendLinearly(cells, std::vector<double>(fitted.data(), fitted.data() + fitted.size())),
                       .variances = std::vector<double>(cells.levels.size(), 1.0), .pilot_counts = {}, .alpha = 0.05});
  return p[0].lambda;  // terms: factor 0, B, factor 0 × B
}

// s² Σ_B Σ_j n_j (x_j − x̄)² with σ = 1: the one-way noncentrality of a linear truth of slope s.
double LinearNoncentrality(double s, const std::vector<double>& x, const std::vector<int>& n) {
  double total = 0.0, sum = 0.0;
  for (std::size_t j = 0; j < x.size(); ++j) {
    total += n[j];
    sum += n[j] * x[j];
  }
  double ss = 0.0;
  for (std::size_t j = 0; j < x.size(); ++j) ss += n[j] * (x[j] - sum / total) * (x[j] - sum / total);
  return 2.0 * s * s * ss;  // two levels of B, the same counts at each
}

TEST(AugmentNewLevel, ANewCellIsTheFittedModelAtTheCodedValueOfItsLevel) {
  // A truth with an interaction, so that the line differs per level of B.
  const PilotData pilot = ExactPilot("light", {100, 110}, {"100", "110"},
                                     [](double x, int b) { return 3.0 + 0.1 * x + (b ? 0.05 * x : -0.2); }, 6);
  const AugmentCells cells = NewLevelCells(pilot, Level("light", 100, 110, 400, "400"));
  ASSERT_EQ(cells.levels.size(), 6u);  // 3 × 2
  const PilotFit fit = FitPilot(pilot, 0, "2way");
  const Eigen::VectorXd fitted = fit.coded * fit.beta;
  const std::vector<double> base(fitted.data(), fitted.data() + fitted.size());
  const std::vector<double> means = ExtendLinearly(cells, base);
  const double z = 2.0 * (400.0 - 100.0) / (110.0 - 100.0) - 1.0;  // t = 30
  for (std::size_t c = 0; c < cells.levels.size(); ++c) {
    const int b = cells.levels[c][1];
    if (cells.new_level[c] < 0) {
      EXPECT_EQ(cells.stream_keys[c], static_cast<std::uint32_t>(cells.levels[c][0] | (b << 1)));
      EXPECT_DOUBLE_EQ(means[c], base[cells.stream_keys[c]]);
      continue;
    }
    EXPECT_GE(cells.stream_keys[c], 4u);  // a key no 2^k cell has
    const double sb = b ? 1.0 : -1.0;     // row (1, z, b, z·b) of the 2way model
    const double model = fit.beta(0) + fit.beta(1) * z + fit.beta(2) * sb + fit.beta(3) * z * sb;
    EXPECT_NEAR(means[c], model, 1e-9 * std::abs(model));
    EXPECT_NEAR(means[c], 3.0 + 0.1 * 400 + (b ? 0.05 * 400 : -0.2), 1e-8);  // the truth is linear
  }
  // Variances: the nearest flown level's outside the range, log-linear inside.
  const std::vector<double> v = ExtendVariances(cells, {1.0, 4.0, 2.0, 8.0});
  for (std::size_t c = 0; c < cells.levels.size(); ++c) {
    if (cells.new_level[c] >= 0) EXPECT_DOUBLE_EQ(v[c], cells.levels[c][1] ? 8.0 : 4.0);
  }
  const AugmentCells middle = NewLevelCells(pilot, Level("light", 100, 110, 105, "105"));
  const std::vector<double> w = ExtendVariances(middle, {1.0, 4.0, 2.0, 8.0});
  for (std::size_t c = 0; c < middle.levels.size(); ++c) {
    if (middle.new_level[c] >= 0) EXPECT_NEAR(w[c], middle.levels[c][1] ? 4.0 : 2.0, 1e-12);  // √(1·4), √(2·8)
  }
}

TEST(AugmentNewLevel, AWiderSpacingReachesTheTargetWithFewerFlightsThanReplicates) {
  // Light levels 10 lx apart; the pilot's light contrast 0.45 σ (F = 2.0 on 36 df: not significant).
  const double slope = 0.045;
  const PilotData pilot = ExactPilot("light", {100, 110}, {"100", "110"},
                                     [&](double x, int) { return 10.0 + slope * (x - 105.0); }, 10);
  const AugmentLevelSet far = Level("light", 100, 110, 400, "400");
  const AugmentCells cells = NewLevelCells(pilot, far);
  // The closed form of the noncentrality: far flights multiply it, replicates add in proportion.
  for (int a : {1, 2, 4}) {
    std::vector<int> added(cells.levels.size(), 0);
    for (std::size_t c = 0; c < added.size(); ++c) added[c] = cells.new_level[c] >= 0 ? a : 0;
    EXPECT_NEAR(FactorNoncentrality(pilot, cells, added), LinearNoncentrality(slope, {100, 110, 400}, {10, 10, a}),
                1e-8 * LinearNoncentrality(slope, {100, 110, 400}, {10, 10, a}));
  }
  const double pilot_lambda = LinearNoncentrality(slope, {100, 110}, {10, 10});
  EXPECT_NEAR(pilot_lambda, 2.0 * 0.45 * 0.45 * 5.0, 1e-12);                          // 2.03
  EXPECT_GT(LinearNoncentrality(slope, {100, 110, 400}, {10, 10, 1}), 40 * pilot_lambda);  // 1 far flight per B level
  EXPECT_NEAR(LinearNoncentrality(slope, {100, 110}, {14, 14}), 1.4 * pilot_lambda, 1e-12);  // 4 more per cell

  AugmentSpec spec = Spec(Quick() ? 80 : 200, 8, 4);
  spec.level_sets = {far};
  const Augmentation a = PlanAugmentation(pilot, {{"y", "light"}}, spec);
  EXPECT_FALSE(a.pilot_significant[0]);
  ASSERT_GE(a.chosen, 0) << a.verdict;
  const AugmentCandidate& chosen = a.candidates[static_cast<std::size_t>(a.chosen)];
  EXPECT_EQ(chosen.kind, "new level") << a.verdict;
  EXPECT_EQ(chosen.level_set, 0);
  EXPECT_LE(chosen.flights, 4);
  EXPECT_NE(a.verdict.find("'light 400' assumes the pilot's model linear in light"), std::string::npos) << a.verdict;
  EXPECT_NE(a.added_runs_yaml.find("{levels: {light: 400, B: \"lo\"}"), std::string::npos) << a.added_runs_yaml;
  // Measured: 1 flight in each of the 2 cells at 400 lx, assurance 0.95; 1 … 4 more in every
  // pilot cell (4 … 16 flights) 0.04, 0.16, 0.24, 0.31.
  for (const AugmentCandidate& c : a.candidates) {
    if (c.kind != "replicates") continue;
    EXPECT_LT(c.assurance, spec.target) << c.name;  // no replicate candidate reaches it
    EXPECT_LT(chosen.flights, c.flights) << c.name;
    EXPECT_LT(c.assurance + 0.3, chosen.assurance) << c.name;
  }
  // The light term of the combined campaign has 2 df and a valid size (equal variances).
  EXPECT_EQ(chosen.model, "2way");
  EXPECT_TRUE(chosen.valid);
  EXPECT_NEAR(chosen.target_size[0], 0.05, 1e-6);
}

TEST(AugmentNewLevel, AMiddleLevelOnTheLineBuysTheMainEffectNothing) {
  // Heights 1 and 2, a linear truth of 0.45 σ over the range; the middle 1.5 under curvature_sd 0.
  const PilotData pilot = ExactPilot("height", {1, 2}, {"1", "2"}, [](double h, int) { return 10.0 + 0.45 * (h - 1.5); }, 10);
  const AugmentLevelSet mid = Level("height", 1, 2, 1.5, "1.5");
  const AugmentCells cells = NewLevelCells(pilot, mid);
  for (int a : {2, 6}) {
    std::vector<int> added(cells.levels.size(), 0);
    for (std::size_t c = 0; c < added.size(); ++c) added[c] = cells.new_level[c] >= 0 ? a : 0;
    // Flights at x̄ leave Σ n (x − x̄)² where it was.
    EXPECT_NEAR(FactorNoncentrality(pilot, cells, added), LinearNoncentrality(0.45, {1, 2}, {10, 10}), 1e-9);
  }
  AugmentSpec spec = Spec(Quick() ? 80 : 200, 8, 6);
  spec.level_sets = {mid};
  const Augmentation a = PlanAugmentation(pilot, {{"y", "height"}}, spec);
  // Conditional on a pilot of 40 flights a few more move little (1 more per cell: 0.04), so the
  // comparison is at 8 and 12 added flights: 4 at each of the 2 middle cells against 2 more in
  // each of the 4 cells; 6 against 3. The middle flights alone stay where the pilot leaves the
  // test (about 0.05), the replicates climb (0.16, 0.24).
  for (const auto& [middle, replicate] : {std::pair{4, 2}, std::pair{6, 3}}) {
    const AugmentCandidate* m = Find(a, "height 1.5: add " + std::to_string(middle) + " in each of its 2 new cells");
    const AugmentCandidate* r = Find(a, "2^2: add " + std::to_string(replicate) + " per cell");
    ASSERT_TRUE(m != nullptr && r != nullptr);
    EXPECT_EQ(m->flights, r->flights);
    EXPECT_LT(m->assurance + 0.05, r->assurance) << m->name << " " << m->assurance << " vs " << r->assurance;
  }
  for (int middle = 1; middle <= 6; ++middle) {
    const AugmentCandidate* m = Find(a, "height 1.5: add " + std::to_string(middle) + " in each of its 2 new cells");
    ASSERT_NE(m, nullptr);
    EXPECT_LT(m->assurance, 0.1) << m->name;
  }
  if (a.chosen >= 0) EXPECT_NE(a.candidates[static_cast<std::size_t>(a.chosen)].kind, "new level") << a.verdict;
}

TEST(AugmentNewLevel, TheCurvaturePriorMovesTheAssuranceOfTheFactorsTestAsItsClosedForm) {
  // A flat pilot (25 flights per cell), 3 flights at each middle cell: n_M = 6 of N = 106.
  const PilotData pilot = ExactPilot("height", {1, 2}, {"1", "2"}, [](double, int) { return 10.0; }, 25);
  const int n_middle = 6, pilot_flights = 100, total = 106, error_df = total - 6;
  const double critical = boost::math::quantile(boost::math::complement(boost::math::fisher_f_distribution<double>(2, error_df), 0.05));
  const double h = std::sqrt(2.0 * critical * total / (n_middle * (total - n_middle)));
  const boost::math::normal_distribution<double> normal;
  double previous = -1.0;
  for (double sd : {0.0, 1.0, 2.0}) {
    AugmentSpec spec = Spec(Quick() ? 200 : 500, 4, 3);
    spec.level_sets = {Level("height", 1, 2, 1.5, "1.5")};
    spec.curvature_sd = {sd};
    const Augmentation a = PlanAugmentation(pilot, {{"y", "height"}}, spec);
    const AugmentCandidate* c = Find(a, "height 1.5: add 3 in each of its 2 new cells");
    ASSERT_NE(c, nullptr);
    const double expected = 2.0 * boost::math::cdf(normal, -h / std::sqrt(sd * sd + 1.0 / n_middle + 1.0 / pilot_flights));
    // Measured: 0.012, 0.343, 0.611 (500 draws × 4) against 0.013, 0.336, 0.609.
    EXPECT_NEAR(c->assurance, expected, std::max(0.03, 3.0 * c->assurance_se)) << "curvature_sd " << sd;
    EXPECT_GT(c->assurance, previous);
    previous = c->assurance;
    // The curvature is at the new level only: the candidates on the pilot's cells do not see it.
    const AugmentCandidate* r = Find(a, "2^2: add 3 per cell");
    ASSERT_NE(r, nullptr);
    EXPECT_LT(r->assurance, 0.1);
  }
}

TEST(AugmentNewLevel, LevelSetsLeaveTheOtherCandidatesAsTheyWere) {
  const PilotData pilot = ExactPilot("height", {1, 2}, {"1", "2"}, [](double h, int b) { return 10.0 + 0.5 * h + 0.2 * b; }, 4);
  AugmentSpec spec = Spec(30, 4, 2);
  const Augmentation without = PlanAugmentation(pilot, {{"y", "height"}}, spec);
  spec.level_sets = {Level("height", 1, 2, 3, "3")};
  spec.curvature_sd = {0.5};
  const Augmentation with = PlanAugmentation(pilot, {{"y", "height"}}, spec);
  std::size_t fresh = 0;
  for (const AugmentCandidate& c : with.candidates) {
    if (c.level_set >= 0) {
      ++fresh;
      continue;
    }
    const AugmentCandidate* same = Find(without, c.name);
    ASSERT_NE(same, nullptr) << c.name;
    EXPECT_EQ(c.added, same->added);
    EXPECT_EQ(c.assurance, same->assurance) << c.name;
    EXPECT_EQ(c.target_size, same->target_size) << c.name;
  }
  EXPECT_EQ(fresh, 2u * 3u);  // a = 1, 2 × r = 0, 1, 2
  EXPECT_EQ(with.candidates.size(), without.candidates.size() + fresh);
}

}  // namespace
}  // namespace vodoe::doe
