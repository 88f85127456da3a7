// The numbers behind the report's figures, each on a small campaign built with a known answer.
#include "results/report_statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include "estimation/allan/noise_terms.h"
#include "synthetic_campaign.h"

namespace vodoe::results {
namespace {

using testing::Code;
using testing::MakeCampaign;
using testing::TwoLevelDesign;

constexpr double kExact = 1e-12;      // sums of a few exactly representable values
constexpr std::size_t kNx = 0;        // N_x in ResponseNames order
constexpr std::size_t kNy = 1;

// ---- Main effects --------------------------------------------------------------------------

TEST(MainEffects, MeansPerCampaignAndTheirSpreadOverCampaigns) {
  // N_x = 10 + 3A − 2B + 4c in campaign c: at A = lo the runs average 7 + 4c, at A = hi 13 + 4c.
  const doe::Design design = TwoLevelDesign({"A", "B"});
  const doe::CampaignResults r = MakeCampaign(design, 2, [](doe::FlightResult& f, const doe::DesignRun& run) {
    f.noise[0].fit.n = 10.0 + 3.0 * Code(run, 0) - 2.0 * Code(run, 1) + 4.0 * f.campaign;
  });
  const MainEffects m = ComputeMainEffects(r, kNx);
  EXPECT_EQ(m.response, "N_x");
  ASSERT_EQ(m.campaigns, (std::vector<int>{0, 1}));
  ASSERT_EQ(m.factors.size(), 2u);
  const FactorLevelMeans& a = m.factors[0];
  EXPECT_EQ(a.factor, "A");
  EXPECT_EQ(a.unit, "m");
  EXPECT_EQ(a.levels, (std::vector<std::string>{"1", "2"}));
  EXPECT_NEAR(a.per_campaign[0][0], 7.0, kExact);
  EXPECT_NEAR(a.per_campaign[0][1], 11.0, kExact);
  EXPECT_NEAR(a.per_campaign[1][0], 13.0, kExact);
  EXPECT_NEAR(a.per_campaign[1][1], 17.0, kExact);
  EXPECT_NEAR(a.mean[0], 9.0, kExact);
  EXPECT_NEAR(a.mean[1], 15.0, kExact);
  EXPECT_NEAR(a.sd[0], std::sqrt(8.0), kExact);  // sd of {7, 11}
  EXPECT_EQ(a.count[1], 2);
  const FactorLevelMeans& b = m.factors[1];
  EXPECT_NEAR(b.mean[0], 14.0, kExact);  // 12 + 2 averaged over campaigns
  EXPECT_NEAR(b.mean[1], 10.0, kExact);
}

TEST(MainEffects, MissingValuesAreLeftOutAndOneCampaignHasNoSpread) {
  const doe::Design design = TwoLevelDesign({"A", "B"});
  doe::CampaignResults r = MakeCampaign(design, 1, [](doe::FlightResult& f, const doe::DesignRun& run) {
    f.noise[0].fit.n = 10.0 + 3.0 * Code(run, 0) - 2.0 * Code(run, 1);
  });
  r.flights[1].noise[0].tau.clear();  // run 2 (A hi, B lo) has no Allan analysis on x: N_x missing
  const MainEffects m = ComputeMainEffects(r, kNx);
  EXPECT_NEAR(m.factors[0].mean[1], 11.0, kExact);  // only run 4 (A hi, B hi) = 10 + 3 − 2
  EXPECT_TRUE(std::isnan(m.factors[0].sd[1]));
  EXPECT_EQ(m.factors[0].count[1], 1);
  EXPECT_THROW(ComputeMainEffects(r, 999), std::out_of_range);
}

// ---- Effects -------------------------------------------------------------------------------

TEST(EffectEstimates, RecoverTheEffectsAResponseWasBuiltFrom) {
  // y = 5 + 1A + 2B − 0.5C + 0.75AC: effects are twice the coefficients (A 2, B 4, C −1, AC 1.5).
  const doe::Design design = TwoLevelDesign({"A", "B", "C"});
  doe::CampaignResults r = MakeCampaign(design, 2, [](doe::FlightResult& f, const doe::DesignRun& run) {
    const double a = Code(run, 0), b = Code(run, 1), c = Code(run, 2);
    f.noise[0].fit.n = 5.0 + a + 2.0 * b - 0.5 * c + 0.75 * a * c + (f.campaign == 1 ? 100.0 : 0.0);
  });
  const EffectEstimates e = EstimateEffects(r, 1, kNx, AnovaTerms(r));
  ASSERT_TRUE(e.ok) << e.error;
  const std::vector<std::string> terms = {"A", "B", "C", "A*B", "A*C", "B*C"};
  const std::vector<double> expected = {2.0, 4.0, -1.0, 0.0, 1.5, 0.0};
  ASSERT_EQ(e.effects.size(), terms.size());
  for (std::size_t i = 0; i < terms.size(); ++i) {
    EXPECT_EQ(e.effects[i].term, terms[i]);
    EXPECT_NEAR(e.effects[i].estimate, expected[i], kExact) << terms[i];
  }
  const EffectEstimates full = EstimateEffects(r, 0, kNx, estimation::ModelTerms::Full(3));
  ASSERT_TRUE(full.ok);
  EXPECT_EQ(full.effects.back().term, "A*B*C");
  EXPECT_NEAR(full.effects.back().estimate, 0.0, kExact);
}

TEST(EffectEstimates, SayWhyTheyCannotBeEstimated) {
  const doe::Design design = TwoLevelDesign({"A", "B", "C"});
  doe::CampaignResults r = MakeCampaign(design, 1, [](doe::FlightResult& f, const doe::DesignRun&) { f.noise[0].fit.n = 1.0; });
  doe::CampaignResults missing = r;
  missing.flights.erase(missing.flights.begin() + 2);
  EffectEstimates e = EstimateEffects(missing, 0, kNx, AnovaTerms(r));
  EXPECT_FALSE(e.ok);
  EXPECT_NE(e.error.find("has 7 of the 8 runs"), std::string::npos) << e.error;

  doe::CampaignResults no_value = r;
  no_value.flights[4].noise[0].tau.clear();
  e = EstimateEffects(no_value, 0, kNx, AnovaTerms(r));
  EXPECT_FALSE(e.ok);
  EXPECT_NE(e.error.find("run 5 has no value of N_x"), std::string::npos) << e.error;

  doe::CampaignResults three = r;
  three.design.factors[1].labels.push_back("mid");
  three.design.factors[1].values.push_back(std::nan(""));
  e = EstimateEffects(three, 0, kNx, AnovaTerms(r));
  EXPECT_FALSE(e.ok);
  EXPECT_NE(e.error.find("factor 'B' has 3 levels"), std::string::npos) << e.error;
}

// Montgomery, Design and Analysis of Experiments (8th ed.), Example 6.2: the filtration rate of a
// 2^4 pilot-plant experiment, runs in standard order; the published effect estimates (Table 6.11)
// and Lenth's PSE of them (section 6.5: s0 = 1.5·2.625, PSE = 1.5·1.75 = 2.625).
TEST(EffectEstimates, MontgomeryFiltrationRateEffectsAndLenthPse) {
  const std::vector<double> rate = {45, 71, 48, 65, 68, 60, 80, 65, 43, 100, 45, 104, 75, 86, 70, 96};
  const doe::Design design = TwoLevelDesign({"A", "B", "C", "D"});
  doe::CampaignResults r = MakeCampaign(design, 1, [&rate](doe::FlightResult& f, const doe::DesignRun& run) {
    f.noise[0].fit.n = rate[static_cast<std::size_t>(run.run - 1)];
  });
  r.anova_model = "full";
  const EffectEstimates e = EstimateEffects(r, 0, kNx, AnovaTerms(r));
  ASSERT_TRUE(e.ok) << e.error;
  const std::vector<std::pair<std::string, double>> published = {
      {"A", 21.625},   {"B", 3.125},    {"C", 9.875},    {"D", 14.625},   {"A*B", 0.125},
      {"A*C", -18.125}, {"A*D", 16.625}, {"B*C", 2.375},  {"B*D", -0.375}, {"C*D", -1.125},
      {"A*B*C", 1.875}, {"A*B*D", 4.125}, {"A*C*D", -1.625}, {"B*C*D", -2.625}, {"A*B*C*D", 1.375}};
  ASSERT_EQ(e.effects.size(), published.size());
  for (const auto& [term, value] : published) {
    const auto it = std::find_if(e.effects.begin(), e.effects.end(), [&](const Effect& x) { return x.term == term; });
    ASSERT_NE(it, e.effects.end()) << term;
    EXPECT_NEAR(it->estimate, value, kExact) << term;
  }
  const LenthMargins l = LenthPse(e.Estimates());
  EXPECT_NEAR(l.s0, 3.9375, kExact);
  EXPECT_NEAR(l.pse, 2.625, kExact);
  EXPECT_NEAR(l.d, 5.0, kExact);
  // t quantiles with 5 df: 2.5705818 (0.975) and 5.2186513 (γ = (1 + 0.95^(1/15))/2), from an
  // independent Simpson integration of the t density.
  EXPECT_NEAR(l.me, 2.5705818356 * 2.625, 1e-8);
  EXPECT_NEAR(l.sme, 5.2186512620 * 2.625, 1e-6);
}

TEST(LenthPse, RejectsTooFewOrNonFiniteEffects) {
  EXPECT_THROW(LenthPse({1.0}), std::invalid_argument);
  EXPECT_THROW(LenthPse({1.0, std::numeric_limits<double>::quiet_NaN()}), std::invalid_argument);
  EXPECT_THROW(LenthPse({1.0, 2.0, 3.0}, 0.0), std::invalid_argument);
  EXPECT_EQ(LenthPse({0.0, 0.0, 0.0, 5.0}).pse, 0.0);  // every small effect exactly zero
}

TEST(DanielPlot, SortsEffectsAndGivesBlomScores) {
  // 2^2 with N_x = 10 + 3A − 2B + 1.5AB: effects A 6, B −4, A*B 3.
  const doe::Design design = TwoLevelDesign({"A", "B"});
  doe::CampaignResults r = MakeCampaign(design, 1, [](doe::FlightResult& f, const doe::DesignRun& run) {
    const double a = Code(run, 0), b = Code(run, 1);
    f.noise[0].fit.n = 10.0 + 3.0 * a - 2.0 * b + 1.5 * a * b;
  });
  const std::vector<DanielPoint> p = DanielPlot(EstimateEffects(r, 0, kNx, AnovaTerms(r)));
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[0].term, "B");
  EXPECT_NEAR(p[0].estimate, -4.0, kExact);
  EXPECT_EQ(p[1].term, "A*B");
  EXPECT_EQ(p[2].term, "A");
  // Φ^{-1}((1 − 3/8)/(3 + 1/4)) = Φ^{-1}(0.19231) = −0.869424 (Python statistics.NormalDist).
  EXPECT_NEAR(p[0].score, -0.869423773288886, 1e-12);
  EXPECT_NEAR(p[1].score, 0.0, 1e-12);
  EXPECT_NEAR(p[2].score, 0.869423773288886, 1e-12);
  EffectEstimates bad;
  bad.response = "N_x";
  bad.error = "factor 'A' has 3 levels";
  EXPECT_THROW(DanielPlot(bad), std::invalid_argument);
}

// ---- Rejection rates -----------------------------------------------------------------------

TEST(BinomialProportion, WilsonIntervalAndStandardError) {
  // Hand values (Python): 3 of 5 at 95 %: Wilson [0.230724, 0.882379], SE sqrt(0.24/5).
  const Proportion p = BinomialProportion(3, 5);
  EXPECT_NEAR(p.rate, 0.6, kExact);
  EXPECT_NEAR(p.se, 0.21908902300206645, 1e-12);
  EXPECT_NEAR(p.low, 0.23072428127601297, 1e-9);
  EXPECT_NEAR(p.high, 0.8823792257673521, 1e-9);
  const Proportion zero = BinomialProportion(0, 4);
  EXPECT_EQ(zero.low, 0.0);
  EXPECT_EQ(BinomialProportion(4, 4).high, 1.0);
  EXPECT_NEAR(zero.high, 0.4898908364545972, 1e-9);
  EXPECT_TRUE(std::isnan(BinomialProportion(0, 0).rate));
  EXPECT_THROW(BinomialProportion(3, 2), std::invalid_argument);
}

// A 2^3 campaign whose true N_x depends on A only; the ANOVA p-values of the six campaigns are set
// by hand.
doe::CampaignResults RejectionCampaign() {
  const doe::Design design = TwoLevelDesign({"A", "B", "C"});
  doe::CampaignResults r = MakeCampaign(design, 6, [](doe::FlightResult& f, const doe::DesignRun& run) {
    for (auto& a : f.noise) {
      a.truth_known = true;
      a.truth.n = run.levels[0].level_index == 0 ? 1e-3 : 2e-3;
      a.fit.n = a.truth.n;
    }
  });
  const std::vector<double> p_a = {0.01, 0.2, 0.04, 0.5, 0.049, 0.0};
  const std::vector<double> p_b = {0.05, 0.06, 0.9, 0.3, 0.7, 0.0};
  for (int c = 0; c < 6; ++c) {
    doe::CampaignAnova a;
    a.campaign = c;
    for (const std::string& name : doe::ResponseNames(r.noise_model)) {
      doe::ResponseAnova ra;
      ra.response = name;
      ra.ok = c < 5;  // the last campaign's ANOVA failed
      if (ra.ok) {
        ra.sources = {{"A", 1, 1, 1, 1, p_a[static_cast<std::size_t>(c)]},
                      {"B", 1, 1, 1, 1, p_b[static_cast<std::size_t>(c)]}};
      } else {
        ra.error = "a run has no value";
      }
      a.responses.push_back(ra);
    }
    r.anova.push_back(a);
  }
  return r;
}

TEST(RejectionRates, CountSignificantCampaignsPerResponseAndSource) {
  const doe::CampaignResults r = RejectionCampaign();
  const RejectionTable t = RejectionRates(r, 0.05);
  ASSERT_EQ(t.sources, (std::vector<std::string>{"A", "B"}));
  ASSERT_EQ(t.responses.size(), 17u);  // 4 terms × 3 axes + 5 characteristics
  const RejectionRate& a = t.At(kNx, 0);
  EXPECT_EQ(a.rejected.successes, 3);  // 0.01, 0.04, 0.049 < 0.05
  EXPECT_EQ(a.rejected.trials, 5);
  EXPECT_EQ(a.not_analysed, 1);
  EXPECT_NEAR(a.rejected.low, 0.23072428127601297, 1e-9);
  EXPECT_EQ(t.At(kNx, 1).rejected.successes, 0);  // p = 0.05 is not below alpha
  EXPECT_EQ(RejectionRates(r, 0.1).At(kNx, 1).rejected.successes, 2);
  EXPECT_THROW(RejectionRates(r, 1.5), std::invalid_argument);
}

TEST(RejectionRates, LabelPowerAndTypeIErrorFromTheTruth) {
  const doe::CampaignResults r = RejectionCampaign();
  const RejectionTable t = RejectionRates(r, 0.05);
  EXPECT_EQ(t.At(kNx, 0).truth, TruthEffect::kActive);  // the true N_x depends on A
  EXPECT_EQ(t.At(kNx, 1).truth, TruthEffect::kNull);    // and not on B
  EXPECT_NEAR(t.At(kNx, 0).truth_share, 1.0, 1e-12);      // A is all of the truth's variation
  EXPECT_NEAR(t.At(kNx, 1).truth_share, 0.0, 1e-12);
  EXPECT_TRUE(std::isnan(t.At(12, 0).truth_share));
  EXPECT_EQ(t.At(3, 0).truth, TruthEffect::kNull);      // K_x: true K is 0 everywhere
  EXPECT_EQ(t.At(12, 0).truth, TruthEffect::kUnknown);  // dsigma_B: no truth
  doe::CampaignResults unknown = r;
  unknown.flights[3].noise[1].truth_known = false;
  EXPECT_EQ(RejectionRates(unknown, 0.05).At(kNy, 0).truth, TruthEffect::kUnknown);
}

// ---- Bias ----------------------------------------------------------------------------------

TEST(NoiseTermBias, RelativeErrorsOfTheUsableFlights) {
  const doe::Design design = TwoLevelDesign({"A", "B"});
  const std::vector<double> errors = {0.1, -0.2, 0.3, 0.0};
  doe::CampaignResults r = MakeCampaign(design, 2, [&errors](doe::FlightResult& f, const doe::DesignRun& run) {
    doe::AxisNoiseResult& x = f.noise[0];
    x.truth_known = true;
    x.truth.n = 2e-3;
    x.fit.n = f.campaign == 0 ? 2e-3 * (1.0 + errors[static_cast<std::size_t>(run.run - 1)]) : 1.0;
  });
  r.flights[4].noise[0].truth_known = false;  // campaign 2: one flight of each kind left out
  r.flights[5].status = "wall collision";
  r.flights[6].noise[0].truth.n = 0.0;
  r.flights[7].noise[0].tau.clear();
  const std::vector<BiasSummary> bias = NoiseTermBias(r);
  ASSERT_EQ(bias.size(), 12u);
  const BiasSummary& nx = bias[0];
  EXPECT_EQ(nx.term, "N");
  EXPECT_EQ(nx.axis, 0);
  ASSERT_EQ(nx.relative_errors.size(), 4u);
  EXPECT_EQ(nx.excluded, 4);
  EXPECT_NEAR(nx.mean, 0.05, kExact);
  EXPECT_NEAR(nx.sd, std::sqrt(0.13 / 3.0), kExact);
  EXPECT_NEAR(nx.median, 0.05, kExact);
  EXPECT_NEAR(nx.rmse, std::sqrt(0.035), kExact);
  EXPECT_TRUE(bias[1].relative_errors.empty());  // N_y: truth not known
  EXPECT_TRUE(std::isnan(bias[1].mean));
  EXPECT_EQ(bias[3].term, "K");
}

// ---- Allan components ----------------------------------------------------------------------

TEST(AllanFitComponents, EachTermOnItsOwnAndTheirSum) {
  const estimation::NoiseTerms t{.n = 1e-3, .k = 2e-4, .t_b = 5.0, .q_b = 1e-6};
  const AllanComponents c = AllanFitComponents(t, {4.0, 3.0, 1000.0});
  EXPECT_NEAR(c.white[0], 1e-3 / 2.0, 1e-18);         // N/√τ
  EXPECT_NEAR(c.random_walk[1], 2e-4, 1e-18);         // K√(τ/3)
  // eq. 2.17 at τ = 200 T_B: (Q_B T_B²/τ)(1 − (T_B/2τ)(3 − 4e^{−200} + e^{−400})) = 2.48125e-8.
  EXPECT_NEAR(c.gauss_markov[2] * c.gauss_markov[2], 2.48125e-8, 1e-20);
  EXPECT_EQ(c.rate_ramp[0], 0.0);
  for (std::size_t i = 0; i < 3; ++i) {
    const double sum = c.white[i] * c.white[i] + c.random_walk[i] * c.random_walk[i] +
                       c.gauss_markov[i] * c.gauss_markov[i];
    EXPECT_NEAR(c.total[i] * c.total[i], sum, 1e-12 * sum);
  }
}

TEST(LogSpaced, EndpointsAndConstantRatio) {
  const std::vector<double> v = LogSpaced(0.01, 100.0, 5);
  ASSERT_EQ(v.size(), 5u);
  EXPECT_EQ(v.front(), 0.01);
  EXPECT_EQ(v.back(), 100.0);
  EXPECT_NEAR(v[2], 1.0, 1e-12);
  EXPECT_THROW(LogSpaced(0.0, 1.0, 5), std::invalid_argument);
  EXPECT_THROW(LogSpaced(1.0, 2.0, 1), std::invalid_argument);
}

TEST(NoiseTerms, NamesValuesAndUnits) {
  EXPECT_EQ(NoiseTermNames(estimation::NoiseModelKind::kNKGMR).back(), "R");
  EXPECT_EQ(NoiseTermNames(estimation::NoiseModelKind::kNK).size(), 2u);
  EXPECT_EQ(NoiseTermValue({.n = 1, .k = 2, .t_b = 3, .q_b = 4, .r = 5}, "Q_B"), 4.0);
  EXPECT_THROW(NoiseTermValue({}, "B"), std::invalid_argument);
  EXPECT_EQ(NoiseTermUnit("T_B"), "s");
}

}  // namespace
}  // namespace vodoe::results
