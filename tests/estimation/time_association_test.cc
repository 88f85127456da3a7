// Time association of VO with MOCAP (estimation/ingest/time_association.h) and the sample-timing
// check (sample_timing.h): interpolation is exact on a linear path and within a·h²/8 on a circle,
// with the clock offset applied to the VO times; VO times outside the MOCAP span or inside a
// MOCAP gap are dropped and counted; nearest association follows TUM associate.py (greedy,
// strict max_difference, each sample used once); the timing check finds a dropped frame, and
// resampling onto a uniform grid keeps samples that lie on it.
#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "estimation/ingest/sample_timing.h"
#include "estimation/ingest/time_association.h"

namespace vodoe::estimation {
namespace {

constexpr double kMocapRate = 240.0;

Eigen::VectorXd Grid(double t0, double rate, int n) {
  Eigen::VectorXd t(n);
  for (int i = 0; i < n; ++i) t[i] = t0 + i / rate;
  return t;
}

// A circle of radius r at angular speed w, climbing linearly.
Eigen::MatrixX3d Circle(const Eigen::VectorXd& t, double r, double w) {
  Eigen::MatrixX3d p(t.size(), 3);
  for (Eigen::Index i = 0; i < t.size(); ++i) p.row(i) << r * std::cos(w * t[i]), r * std::sin(w * t[i]), 0.1 * t[i];
  return p;
}

TEST(TimeAssociation, InterpolationIsWithinTheChordBoundAndAppliesTheOffset) {
  const Eigen::VectorXd mocap_t = Grid(0.0, kMocapRate, 2401);  // 10 s
  const double r = 1.0, w = 0.6, offset = 0.0123;
  const Eigen::MatrixX3d mocap = Circle(mocap_t, r, w);
  // VO on its own clock: VO time + offset = MOCAP time, at 15 Hz off the MOCAP grid.
  Eigen::VectorXd vo_t = Grid(0.5 + 0.001, 15.0, 120).array() - offset;
  const Association a = AssociateTimes(vo_t, mocap_t, mocap, {.time_offset = offset});
  ASSERT_EQ(a.Kept(), 120);
  EXPECT_EQ(a.Dropped(), 0);
  const double h = 1.0 / kMocapRate;
  const double chord_bound = r * w * w * h * h / 8.0 * (1.0 + 1e-6) + 1e-15;  // a h²/8, a = r w²
  const Eigen::MatrixX3d truth = Circle(a.t, r, w);
  for (Eigen::Index k = 0; k < a.Kept(); ++k) {
    EXPECT_NEAR(a.t[k], vo_t[a.vo_index[static_cast<std::size_t>(k)]] + offset, 1e-15);
    EXPECT_LE((a.mocap.row(k) - truth.row(k)).norm(), chord_bound) << "sample " << k;
  }
  // The bound is not vacuous: without the offset the positions are off by speed × offset.
  const Association wrong = AssociateTimes(vo_t, mocap_t, mocap, {});
  ASSERT_EQ(wrong.Kept(), 120);
  EXPECT_GT((wrong.mocap.row(10) - truth.row(10)).norm(), 0.5 * r * w * offset);
}

TEST(TimeAssociation, RowAndWeightReproduceTheInterpolatedPosition) {
  const Eigen::VectorXd mocap_t = Grid(0.0, 240.0, 481);
  const Eigen::MatrixX3d mocap = Circle(mocap_t, 1.0, 0.5);
  const Eigen::VectorXd vo_t = Grid(0.013, 15.0, 25);
  for (AssociationMethod method : {AssociationMethod::kInterpolate, AssociationMethod::kNearest}) {
    const Association a = AssociateTimes(vo_t, mocap_t, mocap, {.method = method});
    ASSERT_EQ(a.mocap_row.size(), a.vo_index.size());
    ASSERT_EQ(a.mocap_weight.size(), a.vo_index.size());
    for (std::size_t k = 0; k < a.vo_index.size(); ++k) {
      const Eigen::Index j = a.mocap_row[k];
      const double w = a.mocap_weight[k];
      ASSERT_GE(w, 0.0);
      ASSERT_LT(w, 1.0);
      const Eigen::RowVector3d p = w == 0.0 ? Eigen::RowVector3d(mocap.row(j))
                                            : Eigen::RowVector3d((1.0 - w) * mocap.row(j) + w * mocap.row(j + 1));
      EXPECT_LT((p - a.mocap.row(static_cast<Eigen::Index>(k))).norm(), 1e-15);
      if (method == AssociationMethod::kNearest) EXPECT_EQ(w, 0.0);
    }
  }
}

TEST(TimeAssociation, DropsVoTimesOutsideTheSpanAndInGaps) {
  // MOCAP over [1, 3] s with the markers lost over (2.0, 2.5).
  Eigen::VectorXd full = Grid(1.0, kMocapRate, 481);
  std::vector<double> kept;
  for (Eigen::Index i = 0; i < full.size(); ++i) {
    if (!(full[i] > 2.0 + 1e-9 && full[i] < 2.5 - 1e-9)) kept.push_back(full[i]);
  }
  const Eigen::VectorXd mocap_t = Eigen::Map<Eigen::VectorXd>(kept.data(), static_cast<Eigen::Index>(kept.size()));
  Eigen::MatrixX3d mocap(mocap_t.size(), 3);
  mocap.col(0) = mocap_t;
  mocap.col(1) = 2.0 * mocap_t;
  mocap.col(2).setZero();
  const Eigen::VectorXd vo_t = Grid(0.0, 10.0, 41);  // 0, 0.1, … 4.0
  const Association a = AssociateTimes(vo_t, mocap_t, mocap, {.max_gap = 0.1});
  // Outside: 0.0 … 0.9 (10) and 3.1 … 4.0 (10); 1.0 and 3.0 are on the end samples.
  EXPECT_EQ(a.dropped_outside, 20);
  // In the gap (2.0, 2.5): 2.1, 2.2, 2.3, 2.4; 2.0 and 2.5 are samples of their own.
  EXPECT_EQ(a.dropped_in_gap, 4);
  EXPECT_EQ(a.Kept(), 41 - 24);
  EXPECT_NEAR(a.largest_mocap_interval, 0.5, 1e-9);
  for (Eigen::Index k = 0; k < a.Kept(); ++k) {
    EXPECT_NEAR(a.mocap(k, 0), a.t[k], 1e-12);  // x = t is linear: interpolation is exact
    EXPECT_NEAR(a.mocap(k, 1), 2.0 * a.t[k], 1e-12);
  }
  // A longer max_gap bridges the gap.
  EXPECT_EQ(AssociateTimes(vo_t, mocap_t, mocap, {.max_gap = 1.0}).dropped_in_gap, 0);
}

TEST(TimeAssociation, NearestFollowsTumAssociateSemantics) {
  // MOCAP at 0, 0.1, 0.2, 0.3; VO at 0.004, 0.006 (both nearest to 0), 0.15 (0.05 from both
  // neighbours: no partner under max_difference 0.02), 0.2195 (nearest 0.2 within 0.0195).
  Eigen::VectorXd mocap_t(4);
  mocap_t << 0.0, 0.1, 0.2, 0.3;
  Eigen::MatrixX3d mocap(4, 3);
  for (int i = 0; i < 4; ++i) mocap.row(i) << i, 10 * i, 100 * i;
  Eigen::VectorXd vo_t(4);
  vo_t << 0.004, 0.006, 0.15, 0.2195;
  const Association a = AssociateTimes(vo_t, mocap_t, mocap, {.method = AssociationMethod::kNearest});
  // 0.004 takes MOCAP 0 (difference 0.004 < 0.006); 0.006 finds it used and has no other
  // partner within 0.02; 0.15 has none; 0.2195 takes MOCAP 0.2.
  ASSERT_EQ(a.Kept(), 2);
  EXPECT_EQ(a.vo_index[0], 0);
  EXPECT_EQ(a.vo_index[1], 3);
  EXPECT_EQ(a.mocap(0, 1), 0.0);
  EXPECT_EQ(a.mocap(1, 1), 20.0);
  EXPECT_EQ(a.dropped_unmatched, 2);
  // The comparison is strict, as in associate.py: a difference of exactly max_difference fails.
  Eigen::VectorXd on_edge(1);
  on_edge << 0.03125;  // binary-exact: the difference is exactly max_difference
  EXPECT_EQ(AssociateTimes(on_edge, mocap_t, mocap, {.method = AssociationMethod::kNearest, .max_difference = 0.03125})
                .Kept(),
            0);
  // The offset moves the VO clock: 0.15 − 0.05 = 0.1 is then exactly on a MOCAP sample.
  const Association shifted =
      AssociateTimes(vo_t, mocap_t, mocap, {.method = AssociationMethod::kNearest, .time_offset = -0.05});
  ASSERT_GE(shifted.Kept(), 1);
  bool found = false;
  for (std::size_t k = 0; k < shifted.vo_index.size(); ++k) found = found || shifted.vo_index[k] == 2;
  EXPECT_TRUE(found);
}

// associate.py's rule as it is written: every candidate listed, sorted, taken greedily. The
// association keeps one candidate per VO sample instead (issue 25, item 9); it must pick the
// very same pairs, ties and repeated times included.
std::vector<std::pair<Eigen::Index, Eigen::Index>> ListedNearest(const Eigen::VectorXd& vo_t, const Eigen::VectorXd& mocap_t,
                                                                 double offset, double max_difference) {
  std::vector<std::tuple<double, Eigen::Index, Eigen::Index>> candidates;
  for (Eigen::Index i = 0; i < vo_t.size(); ++i) {
    const double t = vo_t[i] + offset;
    for (Eigen::Index j = 0; j < mocap_t.size(); ++j) {
      if (mocap_t[j] <= t - max_difference || !(mocap_t[j] < t + max_difference)) continue;
      const double d = std::abs(mocap_t[j] - t);
      if (d < max_difference) candidates.emplace_back(d, j, i);
    }
  }
  std::sort(candidates.begin(), candidates.end());
  std::vector<Eigen::Index> partner(static_cast<std::size_t>(vo_t.size()), -1);
  std::vector<bool> used(static_cast<std::size_t>(mocap_t.size()), false);
  for (const auto& [d, j, i] : candidates) {
    if (partner[static_cast<std::size_t>(i)] >= 0 || used[static_cast<std::size_t>(j)]) continue;
    partner[static_cast<std::size_t>(i)] = j;
    used[static_cast<std::size_t>(j)] = true;
  }
  std::vector<std::pair<Eigen::Index, Eigen::Index>> pairs;
  for (Eigen::Index i = 0; i < vo_t.size(); ++i) {
    if (partner[static_cast<std::size_t>(i)] >= 0) pairs.emplace_back(i, partner[static_cast<std::size_t>(i)]);
  }
  return pairs;
}

TEST(TimeAssociation, NearestPicksTheListedGreedyPairsWithoutListingThem) {
  std::mt19937 rng(25);
  for (int trial = 0; trial < 400; ++trial) {
    // Times on a coarse grid (many exact ties in the difference, repeated times in both logs),
    // VO as dense as or denser than MOCAP in some trials, tolerances from tiny to the whole log.
    std::uniform_int_distribution<int> count(1, 60), tick(0, 3);
    auto times = [&](int n) {
      Eigen::VectorXd t(n);
      double at = 0.0;
      for (int k = 0; k < n; ++k) t[k] = at += 0.25 * tick(rng);
      return t;
    };
    const Eigen::VectorXd vo_t = times(count(rng)), mocap_t = times(count(rng));
    const double max_difference = std::vector<double>{0.1, 0.25, 0.3, 0.5, 1.0, 1e9}[trial % 6];
    const double offset = std::vector<double>{0.0, 0.125, -0.5}[trial % 3];
    const Eigen::MatrixX3d mocap = Circle(mocap_t, 1.0, 0.5);
    const Association a = AssociateTimes(vo_t, mocap_t, mocap,
                                         {.method = AssociationMethod::kNearest, .time_offset = offset,
                                          .max_difference = max_difference, .allow_repeated_times = true});
    const auto expected = ListedNearest(vo_t, mocap_t, offset, max_difference);
    ASSERT_EQ(a.Kept(), static_cast<Eigen::Index>(expected.size())) << "trial " << trial;
    for (std::size_t k = 0; k < expected.size(); ++k) {
      EXPECT_EQ(a.vo_index[k], expected[k].first) << "trial " << trial;
      EXPECT_EQ(a.mocap_row[k], expected[k].second) << "trial " << trial;
    }
    EXPECT_EQ(a.dropped_unmatched, vo_t.size() - a.Kept());
  }
}

TEST(TimeAssociation, BadInputNamesTheProblem) {
  Eigen::VectorXd t(3);
  t << 0.0, 0.2, 0.1;
  const Eigen::MatrixX3d p = Eigen::MatrixX3d::Zero(3, 3);
  try {
    AssociateTimes(t, Grid(0, 10, 3), p, {});
    FAIL() << "non-increasing VO times were accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("VO times must increase strictly; time 2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(AssociateTimes(Grid(0, 10, 3), Grid(0, 10, 3), Eigen::MatrixX3d::Zero(2, 3), {}), std::invalid_argument);
  EXPECT_THROW(AssociateTimes(Grid(0, 10, 3), Grid(0, 10, 3), p, {.max_gap = 0.0}), std::invalid_argument);
  EXPECT_EQ(ParseAssociationMethod("nearest"), AssociationMethod::kNearest);
  EXPECT_THROW(ParseAssociationMethod("closest"), std::invalid_argument);
}

TEST(SampleTiming, FindsTheDroppedFrameAndJitterStaysBelowTheTolerance) {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> jitter(0.0, 0.004);  // 4 ms at 15 Hz
  Eigen::VectorXd t = Grid(0.0, 15.0, 900);
  for (Eigen::Index i = 0; i < t.size(); ++i) t[i] += jitter(rng);
  const SampleTiming jittered = MeasureSampleTiming(t);
  EXPECT_NEAR(jittered.median_rate_hz, 15.0, 0.3);
  EXPECT_NEAR(jittered.mean_rate_hz, 15.0, 0.01);
  EXPECT_LT(jittered.max_relative_deviation, 0.5);
  EXPECT_FALSE(ShouldResample(jittered, ResamplePolicy::kAuto));
  EXPECT_TRUE(ShouldResample(jittered, ResamplePolicy::kAlways));

  // Frame 300 dropped: one interval of two periods.
  Eigen::VectorXd dropped(899);
  dropped << Grid(0.0, 15.0, 300), Grid(301.0 / 15.0, 15.0, 599);
  const SampleTiming gap = MeasureSampleTiming(dropped);
  EXPECT_NEAR(gap.median_rate_hz, 15.0, 1e-9);
  EXPECT_NEAR(gap.max_relative_deviation, 1.0, 1e-9);
  EXPECT_EQ(gap.worst_interval, 299);
  EXPECT_NEAR(gap.largest_interval, 2.0 / 15.0, 1e-12);
  EXPECT_TRUE(ShouldResample(gap, ResamplePolicy::kAuto));
  EXPECT_FALSE(ShouldResample(gap, ResamplePolicy::kNever));
  EXPECT_THROW(MeasureSampleTiming(Grid(0, 1, 2)), std::invalid_argument);
}

TEST(SampleTiming, ResamplingKeepsSamplesOnTheGridAndFillsTheDroppedFrame) {
  Eigen::VectorXd t(899);
  t << Grid(0.0, 15.0, 300), Grid(301.0 / 15.0, 15.0, 599);
  Eigen::MatrixXd v(t.size(), 2);
  std::mt19937_64 rng(2);
  std::normal_distribution<double> g(0.0, 1.0);
  for (Eigen::Index i = 0; i < t.size(); ++i) v.row(i) << g(rng), 3.0 * t[i];
  const UniformSeries u = ResampleUniform(t, v, 15.0);
  ASSERT_EQ(u.t.size(), 900);
  for (Eigen::Index k = 0; k < 900; ++k) {
    EXPECT_NEAR(u.t[k], k / 15.0, 1e-12);
    EXPECT_NEAR(u.values(k, 1), 3.0 * u.t[k], 1e-9);  // a linear column is reproduced
    if (k < 300) {
      EXPECT_NEAR(u.values(k, 0), v(k, 0), 1e-9) << k;  // on-grid samples unchanged
    } else if (k > 300) {
      EXPECT_NEAR(u.values(k, 0), v(k - 1, 0), 1e-9) << k;
    }
  }
  EXPECT_NEAR(u.values(300, 0), 0.5 * (v(299, 0) + v(300, 0)), 1e-9);  // the missing frame
  EXPECT_THROW(ResampleUniform(t, v.topRows(10), 15.0), std::invalid_argument);
  EXPECT_THROW(ResampleUniform(t, v, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace vodoe::estimation

namespace vodoe::estimation {
namespace {

// evo's matching_time_indices, written out for the example: the shorter log walked, numpy's
// argmin over the longer one (the first of equal differences), |Δt| ≤ max_diff inclusive.
TEST(TimeAssociation, EvoWalksTheShorterLogWithoutUniquenessAndAnInclusiveBound) {
  // The VO log is the shorter: both VO samples find MOCAP sample 0 (no uniqueness), where TUM's
  // nearest rule would give the second VO sample MOCAP sample 1.
  Eigen::VectorXd vo(2), mocap(3);
  vo << 10.0, 10.25;
  mocap << 10.0, 10.75, 12.0;
  const Eigen::MatrixX3d p = Circle(mocap, 1.0, 1.0);
  const Association evo = AssociateTimes(vo, mocap, p, {.method = AssociationMethod::kEvo, .max_difference = 0.5});
  ASSERT_EQ(evo.Kept(), 2);
  EXPECT_EQ(evo.mocap_row[0], 0);
  EXPECT_EQ(evo.mocap_row[1], 0);
  EXPECT_EQ(evo.mocap.row(1), p.row(0));
  const Association tum = AssociateTimes(vo, mocap, p, {.method = AssociationMethod::kNearest, .max_difference = 0.55});
  ASSERT_EQ(tum.Kept(), 2);
  EXPECT_EQ(tum.mocap_row[1], 1);
  // |Δt| = max_difference exactly (binary fractions): kept by evo's ≤, dropped by TUM's <.
  Eigen::VectorXd one(1);
  one << 10.5;
  EXPECT_EQ(AssociateTimes(one, mocap, p, {.method = AssociationMethod::kEvo, .max_difference = 0.25}).Kept(), 1);
  EXPECT_EQ(AssociateTimes(one, mocap, p, {.method = AssociationMethod::kNearest, .max_difference = 0.25}).Kept(), 0);
  // Equidistant partners: argmin takes the first.
  Eigen::VectorXd mid(1);
  mid << 10.375;
  const Association tie = AssociateTimes(mid, mocap, p, {.method = AssociationMethod::kEvo, .max_difference = 0.5});
  ASSERT_EQ(tie.Kept(), 1);
  EXPECT_EQ(tie.mocap_row[0], 0);
}

TEST(TimeAssociation, EvoWalksTheMocapLogWhenTheVoLogIsLongerAndKeepsRepeatedTimes) {
  // VO (4 samples, one time repeated) longer than MOCAP (2): each MOCAP sample picks its VO
  // partner, the first of the repeated pair; the other VO samples are unmatched.
  Eigen::VectorXd vo(4), mocap(2);
  vo << 0.0, 0.5, 0.5, 1.0;
  mocap << 0.5, 1.0;
  const Eigen::MatrixX3d p = Circle(mocap, 1.0, 1.0);
  EXPECT_THROW(AssociateTimes(vo, mocap, p, {.method = AssociationMethod::kEvo}), std::invalid_argument);
  const Association a = AssociateTimes(vo, mocap, p,
                                       {.method = AssociationMethod::kEvo, .max_difference = 0.01, .allow_repeated_times = true});
  ASSERT_EQ(a.Kept(), 2);
  EXPECT_EQ(a.vo_index[0], 1);
  EXPECT_EQ(a.vo_index[1], 3);
  EXPECT_EQ(a.dropped_unmatched, 2);
  // The offset goes where evo puts it: onto the VO times when VO is the longer log.
  const Association shifted = AssociateTimes(
      vo, mocap, p, {.method = AssociationMethod::kEvo, .time_offset = 0.5, .max_difference = 0.01, .allow_repeated_times = true});
  ASSERT_EQ(shifted.Kept(), 2);
  EXPECT_EQ(shifted.vo_index[0], 0);
  EXPECT_EQ(shifted.vo_index[1], 1);
  EXPECT_EQ(ParseAssociationMethod("evo"), AssociationMethod::kEvo);
}

TEST(SampleTiming, ResamplingMarksTheGridPointsThatFillADroppedFrame) {
  // 10 Hz with the frame at 0.3 s missing: the grid point 0.3 lies half-way (interpolated), the
  // others on samples.
  Eigen::VectorXd t(5);
  t << 0.0, 0.1, 0.2, 0.4, 0.5;
  const UniformSeries u = ResampleUniform(t, Eigen::MatrixXd::Ones(5, 1), 10.0);
  ASSERT_EQ(u.t.size(), 6);
  ASSERT_EQ(u.interpolated.size(), 6u);
  for (int k = 0; k < 6; ++k) EXPECT_EQ(u.interpolated[static_cast<std::size_t>(k)], k == 3) << k;
  EXPECT_DOUBLE_EQ(u.InterpolatedFraction(), 1.0 / 6.0);
}

}  // namespace
}  // namespace vodoe::estimation
