// The test analysis.anova selects (doe/campaign_test.h): each variant equals its estimation/
// engine on one campaign, the permutations are a pure function of their key (identical on any
// thread count) and stay within strata, the fit_se weights follow their rule — and the type-I
// error of the tests on cell-centred data shaped like the thesis' fitted N (a share of the flights
// at the bound 0 that differs between cells, unequal cell spreads, SEs that grow with the value),
// through the power study's own calibration path: f and permutation within Monte Carlo error of α
// at r = 1 and r = 3, tobit and wild at r = 3; the fit_se weighted test miscalibrated at r = 3 (its weights
// are not the inverse variances) and the Tobit test miscalibrated when the cells' spreads differ
// as the thesis' do, and the calibration shows both.
#include <cmath>
#include <cstdlib>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "doe/campaign_runner.h"
#include "doe/bootstrap_draws.h"
#include "doe/campaign_test.h"
#include "doe/permutation_draws.h"
#include "doe/power_study.h"
#include "doe/wild_bootstrap_draws.h"
#include "doe/scenario.h"
#include "estimation/linear_model/censored_regression.h"
#include "estimation/linear_model/weighted_anova.h"
#include "estimation/linear_model/wild_bootstrap_anova.h"

namespace vodoe::doe {
namespace {

bool Quick() { return std::getenv("VODOE_TEST_QUICK") != nullptr; }

// The thesis' four two-level factors; only the design is used (no flight is flown here).
const char* const kTwoToTheFour =
    "name: two-to-the-four\n"
    "seed: 11\n"
    "factors:\n"
    "  - {name: height, unit: m, levels: [1, 2]}\n"
    "  - {name: tav, unit: rad/s, levels: [0.2, 0.6]}\n"
    "  - {name: yf, levels: ['no', 'yes']}\n"
    "  - {name: light, unit: lx, levels: [100, 1000]}\n"
    "design: {type: full}\n";

Scenario WithTest(AnovaTest test, AnovaWeights weights = AnovaWeights::kNone) {
  Scenario s = LoadScenarioText(kTwoToTheFour, "two-to-the-four.yaml");
  s.analysis.anova.test = test;
  s.analysis.anova.weights = weights;
  s.analysis.anova.permutations = 199;
  // tobit as it was before the scale model and the bootstrap (scale: common, bootstrap: 0): the
  // test validated against survreg, whose calibration the TypeOneError cases below measure.
  s.analysis.anova.scale = TobitScale::kCommon;
  s.analysis.anova.bootstrap = test == AnovaTest::kWild ? 199 : 0;
  return s;
}

TEST(PermutationDraws, AreAPureFunctionOfTheKeyAndStayWithinStrata) {
  const std::vector<int> strata = {1, 1, 2, 2, 2, 1, 3, 2};
  const Eigen::MatrixXi a = WithinStratumPermutations(strata, 50, {.seed = 4, .response = 2, .campaign = 9, .runs = 8});
  const Eigen::MatrixXi b = WithinStratumPermutations(strata, 50, {.seed = 4, .response = 2, .campaign = 9, .runs = 8});
  EXPECT_EQ(a, b);
  const Eigen::MatrixXi c = WithinStratumPermutations(strata, 50, {.seed = 4, .response = 2, .campaign = 10, .runs = 8});
  EXPECT_NE(a, c);
  std::set<std::vector<int>> distinct;
  for (Eigen::Index k = 0; k < a.cols(); ++k) {
    std::vector<int> column;
    for (Eigen::Index i = 0; i < a.rows(); ++i) {
      EXPECT_EQ(strata[static_cast<std::size_t>(a(i, k))], strata[static_cast<std::size_t>(i)]);
      column.push_back(a(i, k));
    }
    distinct.insert(column);
  }
  EXPECT_GT(distinct.size(), 25u);  // 3! · 3! · 1 = 36 arrangements: draws, not one repeated
}

TEST(FitSeWeights, MissingErrorsGetTheLargestAndNoneMeansEqualWeights) {
  Eigen::VectorXd se(4);
  se << 0.5, std::nan(""), 2.0, 0.0;
  const Eigen::VectorXd w = FitSeWeights(se);
  EXPECT_DOUBLE_EQ(w[0], 4.0);
  EXPECT_DOUBLE_EQ(w[1], 0.25);
  EXPECT_DOUBLE_EQ(w[2], 0.25);
  EXPECT_DOUBLE_EQ(w[3], 0.25);
  EXPECT_EQ(FitSeWeights(Eigen::VectorXd::Constant(3, std::nan(""))), Eigen::VectorXd::Ones(3));
}

class OneCampaign : public ::testing::Test {
 protected:
  OneCampaign() : scenario_(WithTest(AnovaTest::kF)), design_(ReplicatedDesign(scenario_, 2)),
                  model_(CampaignAnovaModel(scenario_, design_, "2way")) {
    std::mt19937_64 engine(5);
    std::normal_distribution<double> normal;
    y_.resize(model_.Runs());
    se_.resize(model_.Runs());
    for (Eigen::Index i = 0; i < y_.size(); ++i) {
      y_[i] = std::max(0.0, 0.4 + normal(engine));
      se_[i] = y_[i] > 0.0 ? 0.1 + 0.3 * y_[i] : std::nan("");
    }
  }
  CampaignTestResult Run(AnovaTest test, AnovaWeights weights = AnovaWeights::kNone) const {
    const Scenario s = WithTest(test, weights);
    const CampaignTest t(s.analysis.anova, model_, StrataOf(design_), s.seed);
    return t.Analyze(y_, se_, {}, {.response = 0, .campaign = 3});
  }
  Scenario scenario_;
  Design design_;
  estimation::AnovaModel model_;
  Eigen::VectorXd y_, se_;
};

TEST_F(OneCampaign, EachTestIsItsEngine) {
  const estimation::AnovaTable f = model_.Analyze(y_);
  const CampaignTestResult plain = Run(AnovaTest::kF);
  ASSERT_TRUE(plain.ok);
  const estimation::WeightedAnova w = estimation::WeightedTypeIII(model_.Design(), y_, FitSeWeights(se_));
  const CampaignTestResult weighted = Run(AnovaTest::kF, AnovaWeights::kFitSe);
  const estimation::CensoredAnova c = estimation::CensoredTypeIII(model_, y_, Eigen::VectorXd::Zero(y_.size()));
  ASSERT_TRUE(c.ok) << c.error;
  const CampaignTestResult tobit = Run(AnovaTest::kTobit);
  ASSERT_TRUE(tobit.ok) << tobit.error;
  const CampaignTestResult perm = Run(AnovaTest::kPermutation);
  for (std::size_t t = 0; t < f.sources.size(); ++t) {
    EXPECT_EQ(plain.table.sources[t].p, f.sources[t].p);
    EXPECT_EQ(weighted.table.sources[t].f, w.f[t]);
    EXPECT_EQ(weighted.table.sources[t].p, w.p[t]);
    EXPECT_EQ(tobit.table.sources[t].p, c.p[t]);
    EXPECT_EQ(tobit.table.sources[t].ss, f.sources[t].ss);  // the least-squares SS, described
    EXPECT_EQ(perm.table.sources[t].f, f.sources[t].f);
    EXPECT_GE(perm.table.sources[t].p, 1.0 / 200.0);
    // Monte Carlo p of 199 permutations against the F test's p on nearly normal data.
    EXPECT_NEAR(perm.table.sources[t].p, f.sources[t].p, 0.15) << f.sources[t].name;
  }
  EXPECT_EQ(weighted.table.error.ss, w.error_ss);
  // The same key gives the same permutations, so the same p: on any thread count.
  const CampaignTestResult again = Run(AnovaTest::kPermutation);
  for (std::size_t t = 0; t < f.sources.size(); ++t) EXPECT_EQ(again.table.sources[t].p, perm.table.sources[t].p);
}

// The default tobit (scale model on every main effect, parametric bootstrap) is CensoredTypeIII
// with TobitScaleDesign and the keyed BootstrapNormals, and a pure function of its key.
TEST_F(OneCampaign, TheBootstrapTobitIsItsEngineAndAPureFunctionOfTheKey) {
  Scenario s = WithTest(AnovaTest::kTobit);
  s.analysis.anova.scale = TobitScale::kFactors;
  s.analysis.anova.scale_factors = {"tav"};
  s.analysis.anova.bootstrap = 19;
  const CampaignTest t(s.analysis.anova, model_, StrataOf(design_), s.seed);
  const CampaignTestResult a = t.Analyze(y_, se_, {}, {.response = 0, .campaign = 3});
  ASSERT_TRUE(a.ok) << a.error;
  const Eigen::MatrixXd z = TobitScaleDesign(s.analysis.anova, model_);
  ASSERT_EQ(z.cols(), 2);
  estimation::CensoredTestOptions o{.scale_design = z, .bootstrap = 19};
  const PermutationKey key{.seed = s.seed, .response = 0, .campaign = 3,
                           .runs = static_cast<std::uint32_t>(model_.Runs())};
  o.normals = [&](std::size_t term) { return BootstrapNormals(term, 19, key); };
  const estimation::CensoredAnova c =
      estimation::CensoredTypeIII(model_, y_, Eigen::VectorXd::Zero(y_.size()), {}, o);
  ASSERT_TRUE(c.ok) << c.error;
  const CampaignTestResult again = t.Analyze(y_, se_, {}, {.response = 0, .campaign = 3});
  const CampaignTestResult other = t.Analyze(y_, se_, {}, {.response = 0, .campaign = 4});
  int differ = 0;
  for (std::size_t k = 0; k < c.p.size(); ++k) {
    EXPECT_EQ(a.table.sources[k].p, c.p[k]);
    EXPECT_EQ(again.table.sources[k].p, a.table.sources[k].p);
    EXPECT_GE(a.table.sources[k].p, 1.0 / 20.0);
    differ += other.table.sources[k].p != a.table.sources[k].p ? 1 : 0;
  }
  EXPECT_GT(differ, 0);  // another campaign draws other normals
  // The scale names a main effect of the model or is refused.
  s.analysis.anova.scale_factors = {"tav*yf"};
  EXPECT_THROW(CampaignTest(s.analysis.anova, model_, StrataOf(design_), s.seed), std::invalid_argument);
  s.analysis.anova.scale = TobitScale::kMain;
  EXPECT_EQ(TobitScaleDesign(s.analysis.anova, model_).cols(), 5);
}

// The wild test is WildBootstrapAnova with the keyed WildMultipliers, a pure function of its key.
TEST_F(OneCampaign, TheWildTestIsItsEngineAndAPureFunctionOfTheKey) {
  Scenario s = WithTest(AnovaTest::kWild);
  s.analysis.anova.auxiliary = WildAuxiliary::kWebb;
  const CampaignTest t(s.analysis.anova, model_, StrataOf(design_), s.seed);
  const CampaignTestResult a = t.Analyze(y_, se_, {}, {.response = 0, .campaign = 3});
  ASSERT_TRUE(a.ok) << a.error;
  const PermutationKey key{.seed = s.seed, .response = 0, .campaign = 3,
                           .runs = static_cast<std::uint32_t>(model_.Runs())};
  const estimation::WildBootstrapAnova engine(model_.Design(), estimation::HcType::kHC3);
  const estimation::WildBootstrapResult w =
      engine.Test(y_, [&](std::size_t term) { return WildMultipliers(term, 199, WildAuxiliary::kWebb, key); });
  const CampaignTestResult again = t.Analyze(y_, se_, {}, {.response = 0, .campaign = 3});
  const CampaignTestResult other = t.Analyze(y_, se_, {}, {.response = 0, .campaign = 4});
  int differ = 0;
  for (std::size_t k = 0; k < w.p.size(); ++k) {
    EXPECT_EQ(a.table.sources[k].p, w.p[k]);
    EXPECT_EQ(a.table.sources[k].f, w.w[k] / a.table.sources[k].df);
    EXPECT_EQ(again.table.sources[k].p, a.table.sources[k].p);
    EXPECT_GE(a.table.sources[k].p, 1.0 / 200.0);
    differ += other.table.sources[k].p != a.table.sources[k].p ? 1 : 0;
  }
  EXPECT_GT(differ, 0);  // another campaign draws other multipliers
}

TEST(WildMultipliers, HaveTheirDistributionAndAreAPureFunctionOfTheKey) {
  const PermutationKey key{.seed = 2, .response = 1, .campaign = 5, .runs = 16};
  const Eigen::MatrixXd r = WildMultipliers(4, 500, WildAuxiliary::kRademacher, key);
  EXPECT_EQ(r, WildMultipliers(4, 500, WildAuxiliary::kRademacher, key));
  EXPECT_NE(r, WildMultipliers(5, 500, WildAuxiliary::kRademacher, key));
  EXPECT_TRUE((r.array().abs() == 1.0).all());
  const Eigen::MatrixXd w = WildMultipliers(4, 500, WildAuxiliary::kWebb, key);
  int values[6] = {0, 0, 0, 0, 0, 0};
  const double points[6] = {-std::sqrt(1.5), -1.0, -std::sqrt(0.5), std::sqrt(0.5), 1.0, std::sqrt(1.5)};
  for (Eigen::Index i = 0; i < w.size(); ++i) {
    int k = 0;
    while (k < 6 && w.data()[i] != points[k]) ++k;
    ASSERT_LT(k, 6) << w.data()[i];
    ++values[k];
  }
  // 8 000 draws: each point's share 1/6 within 5 binomial SEs; means 0 and variances 1 within 5 SEs.
  for (int v : values) EXPECT_NEAR(v / 8000.0, 1.0 / 6.0, 5.0 * std::sqrt(1.0 / 6 * 5.0 / 6 / 8000));
  EXPECT_NEAR(r.mean(), 0.0, 5.0 / std::sqrt(8000.0));
  EXPECT_NEAR(w.mean(), 0.0, 5.0 / std::sqrt(8000.0));
  EXPECT_NEAR(w.array().square().mean(), 1.0, 5.0 * std::sqrt((7.0 / 6.0 - 1.0) / 8000.0));
  EXPECT_THROW(WildMultipliers(256, 1, WildAuxiliary::kRademacher, key), std::invalid_argument);
  EXPECT_THROW(WildMultipliers(0, 0, WildAuxiliary::kRademacher, key), std::invalid_argument);
}

// Campaigns of N_x shaped like the thesis' fitted N: latent μ_c + σ_c ε censored at 0, with μ_c
// along TAV and σ_c along height (so 18–46 % of a cell's values sit at 0), an SE that grows
// with the value and is missing at the bound. The truth is the same in every cell: every source
// is null, and after cell-centring every test's null hypothesis holds.
// spreads: σ_c at the low and the high level of factor `factor` (0 height, 1 TAV: along TAV the
// cells near the bound can be made to spread most, as on the thesis).
struct Spreads {
  double low = 1.0, high = 0.6;
  std::size_t factor = 0;
};
std::vector<FlightResult> BoundedFlights(const Design& d, int campaigns, std::uint64_t seed, Spreads spreads = {}) {
  std::mt19937_64 engine(seed);
  std::normal_distribution<double> normal;
  std::vector<FlightResult> flights;
  for (int c = 0; c < campaigns; ++c) {
    for (const DesignRun& run : d.runs) {
      FlightResult f;
      f.campaign = c;
      f.run = run.run;
      f.design_point = run.design_point;
      f.replicate = run.replicate;
      f.status = "completed";
      for (int a = 0; a < kAxes; ++a) {
        f.noise[a].tau = {1.0};
        f.noise[a].truth_known = true;
        f.noise[a].truth.n = 1.0;
        f.noise[a].fit.n = 1.0;
        f.noise[a].se.n = 0.1;
      }
      const double mu = run.levels[1].level_index == 0 ? 0.9 : 0.1;
      const double sigma = run.levels[spreads.factor].level_index == 0 ? spreads.low : spreads.high;
      const double value = std::max(0.0, mu + sigma * normal(engine));
      f.noise[0].fit.n = value;
      f.noise[0].se.n = value > 0.0 ? 0.05 + 0.4 * value : std::nan("");
      f.ident.ok = true;
      f.ident.e_max = 1.0;
      flights.push_back(std::move(f));
    }
  }
  return flights;
}

// The calibration (cell-centred rejection rate) pooled over every null source of N_x.
struct Calibration {
  int analysed = 0, rejected = 0;
  double Rate() const { return analysed ? static_cast<double>(rejected) / analysed : std::nan(""); }
};
// only: that source alone (empty: every null source).
std::vector<Calibration> CalibrationOf(AnovaTest test, AnovaWeights weights, int campaigns, Spreads spreads = {},
                                       const std::string& only = "") {
  const Scenario s = WithTest(test, weights);
  PowerStudyOptions o;
  o.replicates = {1, 3};
  o.campaigns = campaigns;
  o.responses = {"N_x"};
  o.analytic_max_replicates = 3;
  std::vector<Design> designs;
  for (int r : o.replicates) designs.push_back(ReplicatedDesign(s, r));
  std::vector<std::vector<FlightResult>> flights(2);
  flights[1] = BoundedFlights(designs[1], campaigns, 23, spreads);
  flights[0] = RegroupFlights(designs[1], flights[1], designs[0], campaigns);
  const PowerStudy study = AnalyzePowerStudy(s, o, designs, flights);
  std::vector<Calibration> out(2);
  for (const SourcePower& sp : study.responses[0].sources) {
    EXPECT_EQ(sp.truth, TrueEffect::kNo) << sp.source;
    if (!only.empty() && sp.source != only) continue;
    for (std::size_t i = 0; i < 2; ++i) {
      const NullSourceCheck& c = sp.points[i].null_check;
      if (!c.computed) continue;
      out[i].analysed += c.centred.analysed;
      out[i].rejected += c.centred.rejected;
    }
  }
  return out;
}

// The power study of `s` on r replicates of the bounded flights (seed), on one thread and on two:
// the counts, observed and cell-centred, must be equal. Returns the campaigns analysed, observed
// and cell-centred, summed over the sources.
struct AnalysedCounts {
  int observed = 0, centred = 0;
};
AnalysedCounts ExpectSamePowerStudyOnOneAndTwoThreads(const Scenario& s, int r, int campaigns, std::uint64_t seed) {
  PowerStudyOptions o;
  o.replicates = {r};
  o.campaigns = campaigns;
  o.responses = {"N_x"};
  o.analytic_max_replicates = r;
  const std::vector<Design> designs = {ReplicatedDesign(s, r)};
  const std::vector<std::vector<FlightResult>> flights = {
      BoundedFlights(designs[0], campaigns, seed, {.low = 0.1, .high = 1.0, .factor = 1})};
  o.threads = 1;
  const PowerStudy one = AnalyzePowerStudy(s, o, designs, flights);
  o.threads = 2;
  const PowerStudy two = AnalyzePowerStudy(s, o, designs, flights);
  AnalysedCounts analysed;
  for (std::size_t k = 0; k < one.responses[0].sources.size(); ++k) {
    const PowerPoint& a = one.responses[0].sources[k].points[0];
    const PowerPoint& b = two.responses[0].sources[k].points[0];
    EXPECT_EQ(a.analysed, b.analysed);
    EXPECT_EQ(a.rejected, b.rejected);
    EXPECT_EQ(a.null_check.centred.analysed, b.null_check.centred.analysed);
    EXPECT_EQ(a.null_check.centred.rejected, b.null_check.centred.rejected);
    analysed.observed += a.analysed;
    analysed.centred += a.null_check.centred.analysed;
  }
  return analysed;
}

// The bootstrap tobit's draws are keyed per campaign: the power study's counts, observed and cell-
// centred, are the same on one thread and on two (a main-effects model and 19 draws keep it cheap).
TEST(PowerStudyTobit, TheBootstrapTestIsTheSameOnOneAndTwoThreads) {
  Scenario s = WithTest(AnovaTest::kTobit);
  s.analysis.anova.model = AnovaModelChoice::kMain;
  s.analysis.anova.scale = TobitScale::kFactors;
  s.analysis.anova.scale_factors = {"tav"};
  s.analysis.anova.bootstrap = 19;
  EXPECT_GT(ExpectSamePowerStudyOnOneAndTwoThreads(s, 3, 6, 29).observed, 0);
}

// The wild draws are keyed per campaign and term: the power study's counts, observed and cell-
// centred, are the same on one thread and on two.
TEST(PowerStudyWild, TheWildTestIsTheSameOnOneAndTwoThreads) {
  Scenario s = WithTest(AnovaTest::kWild);
  s.analysis.anova.bootstrap = 99;
  const AnalysedCounts analysed = ExpectSamePowerStudyOnOneAndTwoThreads(s, 1, 8, 31);
  EXPECT_GT(analysed.observed + analysed.centred, 0);
}

// Three binomial SEs of one source's rate over M campaigns: the pooled rate of the correlated
// sources has at most that variance.
double Tolerance(int campaigns) { return 3.0 * std::sqrt(0.05 * 0.95 / campaigns); }

TEST(TypeOneError, EveryTestHoldsAlphaOnCellCentredBoundedData) {
  const int campaigns = Quick() ? 100 : 400;
  struct Case {
    const char* name;
    AnovaTest test;
    AnovaWeights weights;
  };
  for (const Case& c : {Case{"f", AnovaTest::kF, AnovaWeights::kNone},
                        Case{"f fit_se", AnovaTest::kF, AnovaWeights::kFitSe},
                        Case{"permutation", AnovaTest::kPermutation, AnovaWeights::kNone},
                        Case{"tobit", AnovaTest::kTobit, AnovaWeights::kNone},
                        Case{"wild", AnovaTest::kWild, AnovaWeights::kNone}}) {
    SCOPED_TRACE(c.name);
    const std::vector<Calibration> cal = CalibrationOf(c.test, c.weights, campaigns);
    for (std::size_t i = 0; i < cal.size(); ++i) {
      const int r = i == 0 ? 1 : 3;
      if (c.test == AnovaTest::kTobit && r == 1) {
        // 11 coefficients for 16 runs: a campaign with 5 or more values at 0 has no Tobit fit.
        // The campaigns that have one are not a random sample of the null: not checked here.
        continue;
      }
      ASSERT_GT(cal[i].analysed, 0) << "r = " << r;
      std::printf("[ type-I ] %-12s r = %d: %d of %d = %.4f\n", c.name, r, cal[i].rejected, cal[i].analysed, cal[i].Rate());
      if (c.test == AnovaTest::kWild && r == 1) {
        // The 2-way model at r = 1 leaves 5 error df: the wild bootstrap is liberal there even on
        // normal errors (0.088 here over 400 campaigns; WildBootstrapAnova.IsLiberalWithTheFiveErrorDf…
        // measures the limit, README "Tests for responses at their bound" reports it on the thesis).
        continue;
      }
      if (c.weights == AnovaWeights::kFitSe && r == 3) {
        // The weights 1/SE² are not the inverse variances here (the SE grows with the value, the
        // spread is the cell's σ): the weighted F test is miscalibrated (≈ 0.20, as on the thesis'
        // N, bench/RESULTS.md), and the calibration must show it rather than hide it.
        EXPECT_GT(cal[i].Rate(), 0.05 + Tolerance(campaigns)) << "r = " << r;
        continue;
      }
      EXPECT_NEAR(cal[i].Rate(), 0.05, Tolerance(campaigns)) << "r = " << r;
    }
  }
}

// Why the Tobit test fails on the thesis' N_x (0.24 at r = 3) although it holds α above: it has
// one latent σ for every cell, and the thesis' cells differ in spread by up to 20×, the cells
// near the bound spreading most. With the cells at TAV low (latent mean 0.9, none at 0) spreading
// 10× less than those at TAV high (mean 0.1, 46 % at 0), as on the thesis, the common-σ
// likelihood misplaces the latent means of the censored cells, and the calibration rejects the
// true null of TAV (the factor the spreads follow) well above α — what the warning of
// doe/anova_test_caveat.h says; the calibration must show it, not hide it (measured: 0.16).
TEST(TypeOneError, TobitIsMiscalibratedWhenTheCellSpreadsDiffer) {
  const int campaigns = Quick() ? 100 : 300;
  const std::vector<Calibration> cal =
      CalibrationOf(AnovaTest::kTobit, AnovaWeights::kNone, campaigns, {.low = 0.1, .high = 1.0, .factor = 1}, "tav");
  ASSERT_GT(cal[1].analysed, 0);
  std::printf("[ type-I ] tobit, spreads 10x apart, r = 3, tav: %d of %d = %.4f\n", cal[1].rejected, cal[1].analysed,
              cal[1].Rate());
  EXPECT_GT(cal[1].Rate(), 0.05 + Tolerance(campaigns));
}

}  // namespace
}  // namespace vodoe::doe
