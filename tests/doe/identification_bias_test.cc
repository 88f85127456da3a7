// Tests of the identification-bias study: the summary statistics against hand computation, the
// per-cell and pooled rows of the noise-term fits, and which flights take part.
#include "doe/identification_bias.h"

#include <cmath>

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

TEST(NoiseTermBias, UnknownTruthGivesNoRows) {
  CampaignResults r = TwoCells();
  for (FlightResult& f : r.flights)
    for (AxisNoiseResult& a : f.noise) a.truth_known = false;
  EXPECT_TRUE(NoiseTermBias(r).empty());
}

}  // namespace
}  // namespace vodoe::doe
