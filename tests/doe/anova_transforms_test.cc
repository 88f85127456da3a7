// Tests of the response-transform study: on responses log-normal by construction (a
// multiplicative height effect, no TAV effect, large spread), the log transform brings the
// type-I error of the null source within Monte Carlo error of α while the untransformed ANOVA
// does not; Box–Cox estimates λ near 0 there and is stated per response; responses with zeros
// are not analysed under log or Box–Cox, with the reason.
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <random>

#include <gtest/gtest.h>

#include "doe/anova_transforms.h"
#include "doe/campaign_runner.h"
#include "doe/scenario.h"

namespace vodoe::doe {
namespace {

bool Quick() { return std::getenv("VODOE_TEST_QUICK") != nullptr; }

constexpr double kAlpha = 0.05;

// A 2 × 2 design with 3 replicates per cell (12 runs): height has a ×4 effect on N_x, TAV none.
Scenario LogNormalScenario() {
  return LoadScenarioText("name: lognormal\nseed: 3\nfactors:\n"
                          "  - {name: height, unit: m, levels: [1, 2]}\n"
                          "  - {name: tav, unit: rad/s, levels: [0.4, 0.6]}\n"
                          "design: {type: full, replicates: 3}\n"
                          "analysis: {anova: {model: main}}\n",
                          "lognormal.yaml");
}

std::vector<FlightResult> LogNormalFlights(const Design& d, int campaigns, double sigma, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<FlightResult> flights;
  for (int c = 0; c < campaigns; ++c) {
    for (const DesignRun& run : d.runs) {
      FlightResult f;
      f.campaign = c;
      f.run = run.run;
      f.design_point = run.design_point;
      f.status = "completed";
      for (AxisNoiseResult& a : f.noise) {
        a.tau = {1.0};
        a.fit.n = 1e-3 * std::exp(std::log(4.0) * run.levels[0].level_index + sigma * normal(rng));
        a.fit.k = 0.0;  // zero on every flight: no log, no Box–Cox
        a.fit.t_b = 1.0 + 0.1 * normal(rng);
        a.fit.q_b = 1e-6 * std::exp(0.2 * normal(rng));
      }
      f.ident.ok = false;
      flights.push_back(f);
    }
  }
  return flights;
}

// The rate at which `source` of response 0 (N_x) is rejected over the campaigns.
double RejectionRate(const std::vector<CampaignAnova>& anova, const std::string& source, int* analysed) {
  int rejected = 0, n = 0;
  for (const CampaignAnova& c : anova) {
    const ResponseAnova& r = c.responses[0];
    if (!r.ok) continue;
    for (const auto& s : r.sources) {
      if (s.name == source) {
        ++n;
        rejected += s.p < kAlpha;
      }
    }
  }
  *analysed = n;
  return n ? static_cast<double>(rejected) / n : std::nan("");
}

TEST(AnovaTransforms, LogGivesNominalTypeOneErrorOnLogNormalResponses) {
  const Scenario s = LogNormalScenario();
  const Design d = BuildScenarioDesign(s);
  const int campaigns = Quick() ? 800 : 2000;
  const std::vector<FlightResult> flights = LogNormalFlights(d, campaigns, 1.5, 17);
  const std::vector<TransformedAnova> t = AnalyzeEveryTransform(s, d, flights);
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[0].transform, "none");
  EXPECT_EQ(t[1].transform, "log");
  EXPECT_EQ(t[2].transform, "boxcox");
  int n_none = 0, n_log = 0, n_box = 0;
  const double none = RejectionRate(t[0].anova, "tav", &n_none), log = RejectionRate(t[1].anova, "tav", &n_log),
               box = RejectionRate(t[2].anova, "tav", &n_box);
  ASSERT_EQ(n_none, campaigns);
  ASSERT_EQ(n_log, campaigns);
  ASSERT_EQ(n_box, campaigns);
  const double se = std::sqrt(kAlpha * (1 - kAlpha) / campaigns);
  std::cout << "type-I error of tav on log-normal N_x (sigma 1.5, " << campaigns << " campaigns): none " << none
            << ", log " << log << ", boxcox " << box << " (alpha " << kAlpha << ", MC se " << se << ")\n";
  // log y is exactly normal and homoscedastic here: its F test is exact.
  EXPECT_NEAR(log, kAlpha, 3.0 * se);
  // Untransformed, the heavy right tail makes the test conservative, outside Monte Carlo error
  // (measured: none 0.017, log 0.053, boxcox 0.053 over 2000 campaigns, MC se 0.005).
  EXPECT_GT(std::abs(none - kAlpha), 3.0 * se);
  // Box–Cox: λ pooled, near 0, the same in every campaign.
  const double lambda = t[2].anova[0].responses[0].lambda;
  EXPECT_NEAR(lambda, 0.0, 0.1);
  EXPECT_EQ(t[2].anova.back().responses[0].lambda, lambda);
  EXPECT_TRUE(std::isnan(t[1].anova[0].responses[0].lambda));
  EXPECT_NEAR(box, kAlpha, 4.0 * se);
  // The active source (height, ×4) is detected well above α under log, and more often than
  // without a transform, whose conservative test also loses power.
  int n = 0;
  const double power_none = RejectionRate(t[0].anova, "height", &n), power_log = RejectionRate(t[1].anova, "height", &n);
  std::cout << "power of height: none " << power_none << ", log " << power_log << "\n";
  EXPECT_GT(power_log, 4.0 * kAlpha);
  EXPECT_GT(power_log, power_none);
}

TEST(AnovaTransforms, ZerosAreNotAnalysedUnderLogOrBoxCox) {
  const Scenario s = LogNormalScenario();
  const Design d = BuildScenarioDesign(s);
  const std::vector<TransformedAnova> t = AnalyzeEveryTransform(s, d, LogNormalFlights(d, 3, 0.5, 5));
  const std::vector<std::string> names = ResponseNames(s.analysis.noise_model);
  const std::size_t k_x = 3;  // N_x, N_y, N_z, K_x
  ASSERT_EQ(names[k_x], "K_x");
  EXPECT_FALSE(t[1].anova[0].responses[k_x].ok);
  EXPECT_NE(t[1].anova[0].responses[k_x].error.find("no log transform of K_x in campaign 0"), std::string::npos)
      << t[1].anova[0].responses[k_x].error;
  EXPECT_FALSE(t[2].anova[0].responses[k_x].ok);
  EXPECT_NE(t[2].anova[0].responses[k_x].error.find("no Box-Cox transform of K_x"), std::string::npos)
      << t[2].anova[0].responses[k_x].error;
  EXPECT_TRUE(t[1].anova[0].responses[0].ok);
}

// Each column analyses with the scenario's test where it applies to the scale: tobit on the
// untransformed N_x (its p differs from the F test's: some values are at the bound), the F test
// under log (no bound there); permutation under every transform.
TEST(AnovaTransforms, EachColumnUsesTheScenarioTestWhereItAppliesToTheScale) {
  Scenario s = LogNormalScenario();
  const Design d = BuildScenarioDesign(s);
  std::vector<FlightResult> flights = LogNormalFlights(d, 2, 0.5, 9);
  // Two runs of campaign 0 at the Tobit bound (still positive for log: N_y keeps its values).
  for (int i : {0, 5}) flights[static_cast<std::size_t>(i)].noise[0].fit.n = 0.0;
  s.analysis.anova.test = AnovaTest::kTobit;
  EXPECT_EQ(TransformStudyTest(s.analysis.anova, estimation::ResponseTransform::kNone), AnovaTest::kTobit);
  EXPECT_EQ(TransformStudyTest(s.analysis.anova, estimation::ResponseTransform::kLog), AnovaTest::kF);
  const std::vector<TransformedAnova> tobit = AnalyzeEveryTransform(s, d, flights);
  Scenario plain = s;
  plain.analysis.anova.test = AnovaTest::kF;
  const std::vector<TransformedAnova> f = AnalyzeEveryTransform(plain, d, flights);
  const ResponseAnova& censored = tobit[0].anova[0].responses[0];
  ASSERT_TRUE(censored.ok) << censored.error;
  EXPECT_NE(censored.sources[0].p, f[0].anova[0].responses[0].sources[0].p);  // the Tobit LR, not F
  // Under log the zeros are refused as without tobit, and campaign 1 (no zeros) gets the F test.
  EXPECT_FALSE(tobit[1].anova[0].responses[0].ok);
  ASSERT_TRUE(tobit[1].anova[1].responses[0].ok);
  EXPECT_EQ(tobit[1].anova[1].responses[0].sources[0].p, f[1].anova[1].responses[0].sources[0].p);
  s.analysis.anova.test = AnovaTest::kPermutation;
  for (const auto t : {estimation::ResponseTransform::kNone, estimation::ResponseTransform::kLog,
                       estimation::ResponseTransform::kBoxCox}) {
    EXPECT_EQ(TransformStudyTest(s.analysis.anova, t), AnovaTest::kPermutation);
  }
}

// A campaign of one flight per cell whose ANOVA model has no error df (a 2^(3−1) flown once): the
// runner passes an empty model matrix; the λ is NaN with its reason (it used to crash `vodoe run`).
TEST(AnovaTransforms, NoReplicatesAndNoModelGiveNoLambdaInsteadOfACrash) {
  const std::vector<Eigen::VectorXd> values = {(Eigen::VectorXd(4) << 1.0, 2.0, 3.0, 5.0).finished()};
  std::string why;
  EXPECT_TRUE(std::isnan(PooledBoxCoxLambda(values, {0, 1, 2, 3}, Eigen::MatrixXd(), &why)));
  EXPECT_NE(why.find("no within-cell replicates and no campaign ANOVA model"), std::string::npos) << why;
}

}  // namespace
}  // namespace vodoe::doe
