// Tests of the identification-bias study: the summary statistics and quantiles against hand
// computation, the per-cell and pooled rows of the noise-term fits, which flights take part and
// how the ones left out are counted.
#include "doe/identification_bias.h"

#include <cmath>
#include <numeric>

#include <gtest/gtest.h>

namespace vodoe::doe {
namespace {

constexpr double kTol = 1e-15;

TEST(SummarizeErrors, MatchesHandComputedMoments) {
  // errors 1, −1, 3 against truth 2: bias 1, sd = sqrt(((0)² + (−2)² + 2²)/2) = 2, rmse = sqrt(11/3).
  const BiasRow r = SummarizeErrors({3.0, 1.0, 5.0}, {2.0, 2.0, 2.0});
  EXPECT_EQ(r.n, 3);
  EXPECT_NEAR(r.mean, 3.0, kTol);
  EXPECT_NEAR(r.truth, 2.0, kTol);
  EXPECT_NEAR(r.bias, 1.0, kTol);
  EXPECT_NEAR(r.sd, 2.0, kTol);
  EXPECT_NEAR(r.rmse, std::sqrt(11.0 / 3.0), kTol);
  // rmse² = bias² + (n−1)/n · sd²
  EXPECT_NEAR(r.rmse * r.rmse, r.bias * r.bias + 2.0 / 3.0 * r.sd * r.sd, 1e-14);
}

// numpy.percentile([1, 2, 3, 4, 10], [5, 25, 50, 75, 95]) = [1.2, 2, 3, 4, 8.8] (type 7: h = 4p).
TEST(SampleQuantiles, AreNumpysLinearPercentiles) {
  const SampleQuantiles q = ComputeSampleQuantiles({10.0, 3.0, 1.0, 4.0, 2.0});
  EXPECT_NEAR(q.q05, 1.2, kTol);
  EXPECT_EQ(q.q25, 2.0);
  EXPECT_EQ(q.median, 3.0);
  EXPECT_EQ(q.q75, 4.0);
  EXPECT_NEAR(q.q95, 8.8, 1e-14);
  // An even count: the median halfway between the middle two; numpy.percentile([1, 2, 3, 10], 90) = 7.9.
  EXPECT_EQ(ComputeSampleQuantiles({3.0, 1.0, 2.0, 10.0}).median, 2.5);
  EXPECT_NEAR(SampleQuantile({1.0, 2.0, 3.0, 10.0}, 0.9), 7.9, 1e-14);
  EXPECT_EQ(SampleQuantile({1.0, 2.0, 3.0}, 0.0), 1.0);
  EXPECT_EQ(SampleQuantile({1.0, 2.0, 3.0}, 1.0), 3.0);
  // One value is every quantile; none is NaN.
  EXPECT_EQ(ComputeSampleQuantiles({7.0}).q05, 7.0);
  EXPECT_EQ(ComputeSampleQuantiles({7.0}).q95, 7.0);
  EXPECT_TRUE(std::isnan(ComputeSampleQuantiles({}).median));
  EXPECT_THROW(SampleQuantile({1.0}, 1.5), std::invalid_argument);
  EXPECT_THROW(SampleQuantile({1.0}, std::nan("")), std::invalid_argument);
}

TEST(SummarizeErrors, QuantilesAreOfTheErrorNotTheEstimate) {
  // errors 1, −1, 3, 0 against truths that differ: sorted −1, 0, 1, 3 → median 0.5, q25 = −0.25.
  const BiasRow r = SummarizeErrors({3.0, 1.0, 8.0, 4.0}, {2.0, 2.0, 5.0, 4.0});
  EXPECT_NEAR(r.error_quantiles.median, 0.5, kTol);
  EXPECT_NEAR(r.error_quantiles.q25, -0.25, kTol);
  EXPECT_NEAR(r.error_quantiles.q95, 1.0 + 0.85 * 2.0, 1e-14);  // h = 2.85
}

TEST(SummarizeErrors, OneValueHasNoSpreadAndLengthsMustAgree) {
  const BiasRow r = SummarizeErrors({1.5}, {1.0});
  EXPECT_EQ(r.n, 1);
  EXPECT_DOUBLE_EQ(r.bias, 0.5);
  EXPECT_TRUE(std::isnan(r.sd));
  EXPECT_THROW(SummarizeErrors({1.0, 2.0}, {1.0}), std::invalid_argument);
}

// Two cells, two flights each; axis x of cell 1 of the second flight has no Allan deviation, and
// a third flight of cell 0 crashed: neither takes part.
CampaignResults TwoCells() {
  CampaignResults r;
  r.noise_model = estimation::NoiseModelKind::kNK;
  auto flight = [](int cell, double n_fit, double n_true, const char* status) {
    FlightResult f;
    f.design_point = cell;
    f.status = status;
    for (AxisNoiseResult& a : f.noise) {
      a.tau = {1.0};
      a.truth_known = true;
      a.fit.n = n_fit;
      a.truth.n = n_true;
      a.fit.k = 2.0 * n_fit;
      a.truth.k = 2.0 * n_true;
    }
    return f;
  };
  r.flights = {flight(0, 1.1, 1.0, "completed"), flight(0, 0.7, 1.0, "completed"), flight(1, 2.4, 2.0, "completed"),
               flight(1, 2.2, 2.0, "completed"), flight(0, 50.0, 1.0, "wall collision")};
  r.flights[3].noise[0].tau.clear();
  return r;
}

TEST(NoiseTermBias, RowsPerCellThenPooledForEveryTermAndAxis) {
  const std::vector<BiasRow> rows = NoiseTermBias(TwoCells());
  ASSERT_EQ(rows.size(), 6u * 3u);  // N_x … K_z, each 2 cells + pooled
  EXPECT_EQ(rows[0].quantity, "N_x");
  EXPECT_EQ(rows[0].method, "allan-fit");
  EXPECT_EQ(rows[0].input, "");
  EXPECT_EQ(rows[0].cell, 0);
  EXPECT_EQ(rows[0].n, 2);
  EXPECT_NEAR(rows[0].bias, -0.1, 1e-12);  // (0.1 − 0.3) / 2
  EXPECT_EQ(rows[1].cell, 1);
  EXPECT_EQ(rows[1].n, 1);  // flight 4 has no τ on x
  EXPECT_NEAR(rows[1].bias, 0.4, 1e-12);
  EXPECT_EQ(rows[2].cell, -1);
  EXPECT_EQ(rows[2].n, 3);
  EXPECT_NEAR(rows[2].bias, (0.1 - 0.3 + 0.4) / 3.0, 1e-12);
  EXPECT_NEAR(rows[2].truth, 4.0 / 3.0, 1e-12);
  // N_y: flight 4 counts there.
  EXPECT_EQ(rows[3].quantity, "N_y");
  EXPECT_EQ(rows[4].n, 2);
  EXPECT_NEAR(rows[4].bias, 0.3, 1e-12);
  // K_x is twice N_x.
  EXPECT_EQ(rows[9].quantity, "K_x");
  EXPECT_NEAR(rows[9].bias, 2.0 * rows[0].bias, 1e-12);
}

TEST(NoiseTermBias, CountsTheFlightsLeftOutPerCellAndPooled) {
  const std::vector<BiasRow> rows = NoiseTermBias(TwoCells());
  // N_x: cell 0 lost the crashed flight, cell 1 the flight without τ on x; N_y: only the crash.
  EXPECT_EQ(rows[0].dropped_failed, 1);
  EXPECT_EQ(rows[1].dropped_failed, 1);
  EXPECT_EQ(rows[2].dropped_failed, 2);
  EXPECT_EQ(rows[4].dropped_failed, 0);
  EXPECT_EQ(rows[5].dropped_failed, 1);
  for (const BiasRow& r : rows) {
    EXPECT_EQ(r.dropped_unstable, 0) << r.quantity;
    // Every flight of known truth is used or counted: 3 + 2 in cell 0 and 1, 5 pooled.
    EXPECT_EQ(r.n + r.dropped_failed, r.cell == 0 ? 3 : r.cell == 1 ? 2 : 5) << r.quantity << " cell " << r.cell;
  }
  // Pooled N_x errors 0.1, −0.3, 0.4: median 0.1.
  EXPECT_NEAR(rows[2].error_quantiles.median, 0.1, 1e-12);
}

// A stable first-order-per-axis model: A = a I, B = I, C = I, K = k I.
IdentVariant Model(double a, double k, bool ok) {
  IdentVariant v;
  v.method = "po-moesp";
  v.input = "vo_position";
  v.ident.ok = ok;
  v.ident.order = 3;
  v.ident.A = a * Eigen::MatrixXd::Identity(3, 3);
  v.ident.B = Eigen::MatrixXd::Identity(3, 3);
  v.ident.C = Eigen::MatrixXd::Identity(3, 3);
  v.ident.K = k * Eigen::MatrixXd::Identity(3, 3);
  v.ident.innovation_cov = Eigen::MatrixXd::Identity(3, 3);
  if (ok) {
    v.truth_known = true;
    v.eig_abs = {std::abs(a), std::abs(a), std::abs(a)};
    v.eig_abs_true = {0.9, 0.9, 0.9};
    v.rel_h2_error = std::abs(a - 0.9);
    v.rel_h2_noise_error = v.rel_freq_error = 0.1;
  }
  return v;
}

// Cell 0: two good models, one whose A is unstable (returned), one whose predictor A − KC is
// unstable (the identification failed on it); cell 1: one good model, one failed without matrices,
// one crashed flight; and a flight whose error is not the state-space component alone (no truth).
CampaignResults IdentifiedCells() {
  CampaignResults r;
  auto flight = [&](int cell, IdentVariant v, const char* status = "completed", bool alone = true) {
    FlightResult f;
    f.design_point = cell;
    f.status = status;
    f.state_space_truth.present = true;
    f.state_space_truth.alone = alone;
    f.ident = v.ident;
    f.ident_variants = {std::move(v)};
    r.flights.push_back(std::move(f));
  };
  flight(0, Model(0.8, 0.1, true));
  flight(0, Model(0.95, 0.1, true));
  flight(0, Model(1.02, 0.1, true));   // ρ(A) = 1.02
  flight(0, Model(0.9, -0.5, false));  // ρ(A − KC) = 1.4: CompletePredictor refused it
  flight(1, Model(0.85, 0.1, true));
  IdentVariant failed;
  failed.method = "po-moesp";
  failed.input = "vo_position";
  failed.ident.error = "the input is not persistently exciting";
  flight(1, failed);
  flight(1, Model(0.85, 0.1, true), "wall collision");
  IdentVariant unknown = Model(0.5, 0.1, true);
  unknown.truth_known = false;  // no state-space truth: nothing was compared
  flight(1, unknown, "completed", false);
  return r;
}

TEST(IdentificationBias, UnstableAndFailedModelsAreCountedPerCellNotUsed) {
  const std::vector<BiasRow> rows = IdentificationBias(IdentifiedCells());
  int seen = 0;
  for (const BiasRow& r : rows) {
    EXPECT_EQ(r.method, "po-moesp");
    EXPECT_EQ(r.input, "vo_position");
    if (r.cell == 0) {
      EXPECT_EQ(r.n, 2) << r.quantity;  // the unstable-A model is left out of eig_abs too
      EXPECT_EQ(r.dropped_unstable, 2) << r.quantity;
      EXPECT_EQ(r.dropped_failed, 0) << r.quantity;
    } else if (r.cell == 1) {
      EXPECT_EQ(r.n, 1) << r.quantity;
      EXPECT_EQ(r.dropped_unstable, 0) << r.quantity;
      EXPECT_EQ(r.dropped_failed, 2) << r.quantity;  // no matrices; the crash (the third has no truth)
    } else {
      EXPECT_EQ(r.n, 3) << r.quantity;
      EXPECT_EQ(r.dropped_unstable, 2) << r.quantity;
      EXPECT_EQ(r.dropped_failed, 2) << r.quantity;
    }
    if (r.quantity == "eig_abs_1" && r.cell == 0) {
      ++seen;
      EXPECT_NEAR(r.mean, 0.875, 1e-12);
      EXPECT_NEAR(r.error_quantiles.median, -0.025, 1e-12);  // errors −0.1, 0.05
      EXPECT_NEAR(r.error_quantiles.q05, -0.1 + 0.05 * 0.15, 1e-12);
    }
    if (r.quantity == "rel_h2_error" && r.cell == -1) {
      ++seen;
      EXPECT_NEAR(r.error_quantiles.median, 0.05, 1e-12);  // 0.1, 0.05, 0.05
    }
  }
  EXPECT_EQ(seen, 2);
}

TEST(IdentificationBias, ACellWhoseModelsAllFailedKeepsItsRow) {
  CampaignResults r = IdentifiedCells();
  for (FlightResult& f : r.flights) {
    if (f.design_point == 1) f.status = "floor collision";
  }
  const std::vector<BiasRow> rows = IdentificationBias(r);
  bool found = false;
  for (const BiasRow& b : rows) {
    if (b.cell != 1 || b.quantity != "rel_h2_error") continue;
    found = true;
    EXPECT_EQ(b.n, 0);
    EXPECT_EQ(b.dropped_failed, 3);
    EXPECT_TRUE(std::isnan(b.bias));
    EXPECT_TRUE(std::isnan(b.error_quantiles.median));
  }
  EXPECT_TRUE(found);
}

TEST(NoiseTermBias, UnknownTruthGivesNoRows) {
  CampaignResults r = TwoCells();
  for (FlightResult& f : r.flights)
    for (AxisNoiseResult& a : f.noise) a.truth_known = false;
  EXPECT_TRUE(NoiseTermBias(r).empty());
}

}  // namespace
}  // namespace vodoe::doe
