// The power study: the analytic power reproduces a published G*Power result; Monte Carlo and
// analytic power agree within the binomial error on exactly normal synthetic responses, and the
// rejection rate of the null sources is alpha; the true-effect decision, the Wilson interval
// (Newcombe 1998) and the needed-replicates search; flights are shared between replicate counts
// without changing them; the study is the same on 1 and 2 threads.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "doe/campaign_runner.h"
#include "doe/power_study.h"
#include "doe/scenario.h"
#include "estimation/linear_model/anova.h"
#include "estimation/linear_model/factorial_data.h"
#include "estimation/linear_model/model_terms.h"

namespace vodoe::doe {
namespace {

bool Quick() { return std::getenv("VODOE_TEST_QUICK") != nullptr; }

// ---- the analytic power against a published value

// G*Power 3, "F tests - ANOVA: Fixed effects, omnibus, one-way", a priori (the worked example of
// K. Wuensch, "G*Power: One-Way Independent Samples ANOVA", GPower3-ANOVA1.docx): three groups
// whose GRE-Q means differ successively by 12.2 points, σ = 100, α = 0.05, target 0.80. Printed:
// effect size f = 0.0996126, noncentrality 9.6746033, critical F 3.0049842, df 2 and 972,
// total sample size 975, actual power 0.8004415.
TEST(NoncentralFPower, ReproducesThePublishedGPowerOneWayExample) {
  EXPECT_NEAR(NoncentralFPower(2, 972, 9.6746033, 0.05), 0.8004415, 0.5e-7);

  // λ by hand: n Σ(μ_i − μ̄)²/σ² = 325 · (12.2² + 0 + 12.2²) / 100² = 9.6746 — and as the
  // study computes it, SS_treatment of the exact group means repeated on every run / σ².
  estimation::FactorialData data;
  std::vector<std::string> group;
  Eigen::VectorXd y(975);
  const double means[] = {0.0, 12.2, 24.4};
  for (int i = 0; i < 975; ++i) {
    group.push_back(std::to_string(i % 3));
    y[i] = means[i % 3];
  }
  data.AddQualitative("group", group);
  const estimation::AnovaModel model(data, estimation::ModelTerms::MainEffects(1));
  const double lambda = model.Analyze(y).sources[0].ss / (100.0 * 100.0);
  EXPECT_NEAR(lambda, 9.6746, 1e-9);
  EXPECT_EQ(model.ErrorDf(), 972.0);
  // The printed f is rounded to 7 digits (λ = 9.6746033 from it); dpower/dλ ≈ 0.05 here.
  EXPECT_NEAR(NoncentralFPower(1.0 * model.TermDf()[0], model.ErrorDf(), lambda, 0.05), 0.8004415, 3e-7);
}

TEST(NoncentralFPower, IsAlphaWithoutAnEffectAndGrowsWithIt) {
  EXPECT_DOUBLE_EQ(NoncentralFPower(1, 5, 0.0, 0.05), 0.05);
  double previous = 0.05;
  for (double lambda : {0.5, 2.0, 8.0, 32.0}) {
    const double p = NoncentralFPower(1, 5, lambda, 0.05);
    EXPECT_GT(p, previous) << lambda;
    previous = p;
  }
  EXPECT_TRUE(std::isnan(NoncentralFPower(1, 0, 4.0, 0.05)));  // no error df: no test
}

// Newcombe (1998), "Two-sided confidence intervals for the single proportion", Stat. Med. 17,
// Table II, 81/263: Wilson score interval 0.2553 to 0.3662.
TEST(WilsonInterval, ReproducesNewcombesExample) {
  const Interval w = WilsonInterval(81, 263);
  EXPECT_NEAR(w.low, 0.2553, 0.5e-4);
  EXPECT_NEAR(w.high, 0.3662, 0.5e-4);
  const Interval none = WilsonInterval(0, 20);
  EXPECT_EQ(none.low, 0.0);
  EXPECT_GT(none.high, 0.1);  // never the degenerate [0, 0] of the Wald interval
  EXPECT_TRUE(std::isnan(WilsonInterval(0, 0).low));
}

TEST(SmallestReplicates, FindsTheFirstCountReachingTheTarget) {
  EXPECT_EQ(SmallestReplicates({1, 2, 3, 4}, {0.1, 0.5, 0.85, 0.9}, 0.8), 3);
  EXPECT_EQ(SmallestReplicates({1, 2, 3, 4}, {0.1, 0.5, 0.8, 0.9}, 0.8), 3);   // >= counts
  EXPECT_EQ(SmallestReplicates({1, 2}, {0.1, 0.5}, 0.8), 0);                   // none
  EXPECT_EQ(SmallestReplicates({1, 2, 3}, {NAN, 0.9, 0.95}, 0.8), 2);          // NaN never counts
}

TEST(PowerStudyOptions, DefaultsAreValidAndBadValuesAreNamed) {
  EXPECT_NO_THROW(PowerStudyOptions{}.Validate());
  PowerStudyOptions o;
  o.target = 1.0;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  o = {};
  o.replicates = {2, 0};
  try {
    o.Validate();
    FAIL() << "replicates 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("not 0"), std::string::npos) << e.what();
  }
}

// ---- synthetic campaigns: exactly normal responses around known cell means

// A 2^2 scenario; its flights are never flown here, only its design is used.
const char* const kTwoByTwo =
    "name: two-by-two\n"
    "seed: 3\n"
    "factors:\n"
    "  - {name: height, unit: m, levels: [1, 2]}\n"
    "  - {name: tav, unit: rad/s, levels: [0.2, 0.6]}\n"
    "design: {type: full}\n"
    "error_model:\n"
    "  noise:\n"
    "    source: cells\n"
    "    cells:\n"
    "      - {design_point: 0, N: [1.0e-4, 1.0e-4, 1.0e-4]}\n"
    "      - {design_point: 1, N: [1.0e-4, 1.0e-4, 1.0e-4]}\n"
    "      - {design_point: 2, N: [1.0e-4, 1.0e-4, 1.0e-4]}\n"
    "      - {design_point: 3, N: [1.0e-4, 1.0e-4, 1.0e-4]}\n";

constexpr double kSigma = 1.0;
// N_x = 10 ± kEffect/2 with height, nothing with tav: λ_height(r) = N (d/2)²/σ² = 4r·(d/2)² = r d².
constexpr double kEffect = 2.0;

double CellMean(const Design& d, int design_point) {
  for (const DesignRun& run : d.runs) {
    if (run.design_point == design_point) return 10.0 + (run.levels[0].level_index == 0 ? -0.5 : 0.5) * kEffect;
  }
  return NAN;
}

// M campaigns of design `d` with N_x ~ Normal(cell mean, σ²), e_max ~ Normal(1, 0.01) without a
// known truth, the other responses constant (so not analysable).
std::vector<FlightResult> SyntheticFlights(const Design& d, int campaigns, std::uint64_t seed) {
  std::mt19937_64 engine(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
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
        f.noise[a].fit.n = a == 0 ? CellMean(d, run.design_point) + kSigma * normal(engine) : 1.0;
        f.noise[a].truth.n = a == 0 ? CellMean(d, run.design_point) : 1.0;
      }
      f.ident.ok = true;
      f.ident.e_max = 1.0 + 0.1 * normal(engine);
      flights.push_back(std::move(f));
    }
  }
  return flights;
}

class SyntheticStudy : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scenario_ = new Scenario(LoadScenarioText(kTwoByTwo, "two-by-two.yaml"));
    options_.replicates = {1, 2, 3};
    options_.campaigns = Quick() ? 250 : 500;
    options_.responses = {"N_x", "e_max"};
    options_.analytic_max_replicates = 16;
    std::vector<Design> designs;
    for (int r : options_.replicates) designs.push_back(ReplicatedDesign(*scenario_, r));
    // As RunPowerStudy does: the largest design's flights, regrouped for the smaller ones.
    std::vector<std::vector<FlightResult>> flights(3);
    flights[2] = SyntheticFlights(designs[2], options_.campaigns, 11);
    for (int i = 0; i < 2; ++i) flights[i] = RegroupFlights(designs[2], flights[2], designs[i], options_.campaigns);
    study_ = new PowerStudy(AnalyzePowerStudy(*scenario_, options_, designs, flights));
  }
  static void TearDownTestSuite() {
    delete study_;
    delete scenario_;
  }
  static const SourcePower& Source(const std::string& response, const std::string& name) {
    for (const ResponsePower& r : study_->responses) {
      if (r.response != response) continue;
      for (const SourcePower& s : r.sources) {
        if (s.source == name) return s;
      }
    }
    throw std::out_of_range(response + " " + name);
  }
  // Four binomial standard errors of a rate p over n campaigns.
  static double Tolerance(double p, int n) { return 4.0 * std::sqrt(std::max(p * (1.0 - p), 0.01) / n); }

  static Scenario* scenario_;
  static PowerStudyOptions options_;
  static PowerStudy* study_;
};
Scenario* SyntheticStudy::scenario_ = nullptr;
PowerStudyOptions SyntheticStudy::options_;
PowerStudy* SyntheticStudy::study_ = nullptr;

TEST_F(SyntheticStudy, RegroupingGivesEveryCampaignOfTheSmallerDesigns) {
  // r = 1 and 2 campaigns are made of the r = 3 flights: every run of every campaign was found.
  for (std::size_t i = 0; i < 2; ++i) {
    for (const SourcePower& s : {Source("N_x", "height"), Source("N_x", "tav")}) {
      EXPECT_EQ(s.points[i].analysed, options_.campaigns) << s.source << " r=" << s.points[i].replicates;
    }
  }
  EXPECT_EQ(study_->flights, static_cast<std::size_t>(options_.campaigns) * 4 * (1 + 2 + 3));
}

TEST_F(SyntheticStudy, ModelsFollowTheAnalysisAndTheSmallDesignDropsTheInteraction) {
  // auto: the 2-way model of a 2^2 leaves no error df without replicates, so r = 1 is main effects.
  EXPECT_EQ(study_->models, (std::vector<std::string>{"main", "2way", "2way"}));
  EXPECT_EQ(study_->error_df, (std::vector<double>{1.0, 4.0, 8.0}));
  const SourcePower& ab = Source("N_x", "height*tav");
  EXPECT_FALSE(ab.points[0].in_model);
  EXPECT_NE(ab.points[0].note.find("main model"), std::string::npos) << ab.points[0].note;
  EXPECT_TRUE(std::isnan(ab.points[0].power));
  EXPECT_TRUE(ab.points[1].in_model);
}

TEST_F(SyntheticStudy, TheTruthDecidesWhichSourcesHaveAnEffect) {
  EXPECT_EQ(Source("N_x", "height").truth, TrueEffect::kYes);
  EXPECT_NEAR(Source("N_x", "height").true_ss_share, 1.0, 1e-12);
  EXPECT_EQ(Source("N_x", "tav").truth, TrueEffect::kNo);
  EXPECT_EQ(Source("N_x", "height*tav").truth, TrueEffect::kNo);
  EXPECT_EQ(Source("e_max", "height").truth, TrueEffect::kUnknown);
  EXPECT_TRUE(std::isnan(Source("e_max", "height").points[1].power_true));
}

TEST_F(SyntheticStudy, TrueNoncentralityIsReplicatesTimesEffectSquared) {
  for (const PowerPoint& p : Source("N_x", "height").points) {
    // λ_true = SS_t(true means)/σ̂², with σ̂² the pilot's pooled variance.
    EXPECT_NEAR(p.lambda_true, p.replicates * kEffect * kEffect / study_->responses[0].sigma2, 1e-9) << p.replicates;
    EXPECT_EQ(p.df1, 1.0);
    // The pilot's λ (estimated means and σ², bias removed) is close to it: 3M flights per cell.
    EXPECT_NEAR(p.lambda, p.lambda_true, 0.1 * p.lambda_true) << p.replicates;
  }
  EXPECT_NEAR(study_->responses[0].sigma2, kSigma * kSigma, 0.1);
}

TEST_F(SyntheticStudy, MonteCarloPowerMatchesTheNoncentralF) {
  for (const PowerPoint& p : Source("N_x", "height").points) {
    SCOPED_TRACE("r = " + std::to_string(p.replicates));
    EXPECT_NEAR(p.mc_power, p.power_true, Tolerance(p.power_true, p.analysed));
    EXPECT_LE(p.mc_low, p.mc_power);
    EXPECT_GE(p.mc_high, p.mc_power);
  }
  // The three powers differ enough for the check to mean something.
  const auto& pts = Source("N_x", "height").points;
  EXPECT_LT(pts[0].power_true, 0.3);
  EXPECT_GT(pts[2].power_true, 0.75);
}

TEST_F(SyntheticStudy, NullSourcesAreRejectedAtRateAlpha) {
  for (const std::string name : {"tav", "height*tav"}) {
    for (const PowerPoint& p : Source("N_x", name).points) {
      if (!p.in_model) continue;
      SCOPED_TRACE(name + " r = " + std::to_string(p.replicates));
      EXPECT_NEAR(p.mc_power, study_->alpha, Tolerance(study_->alpha, p.analysed));
      EXPECT_NEAR(p.power_true, study_->alpha, 1e-12);
      EXPECT_NEAR(p.power, study_->alpha, 0.02);  // the pilot's λ of a null source is ~0
    }
  }
}

TEST_F(SyntheticStudy, NeededReplicatesAreTheFirstReachingTheTarget) {
  const SourcePower& a = Source("N_x", "height");
  // By hand: λ = 4r with df (1, 4r − 4) for r ≥ 2 (r = 1: main model, df (1, 1)).
  int expected = 0;
  for (int r = 1; r <= options_.analytic_max_replicates && expected == 0; ++r) {
    const double df2 = r == 1 ? 1.0 : 4.0 * r - 4.0;
    if (NoncentralFPower(1, df2, kEffect * kEffect * r, study_->alpha) >= options_.target) expected = r;
  }
  EXPECT_EQ(a.analytic_true_needed, expected);
  EXPECT_EQ(expected, 3);
  std::vector<double> mc;
  for (const PowerPoint& p : a.points) mc.push_back(p.mc_power);
  EXPECT_EQ(a.mc_needed, SmallestReplicates(study_->replicates, mc, options_.target));
  EXPECT_EQ(Source("N_x", "tav").analytic_true_needed, 0);  // a null source never gets there
}

// ---- the simulator: flights shared between replicate counts, and threads

// The thesis campaign with shorter, coarser flights (one lap, short hovers, 250 Hz physics):
// the same design, factors, error models and analysis.
Scenario ShortThesis() {
  std::string text = LoadEmbeddedScenario("thesis").text;
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"laps: 2", "laps: 1"},
                                 {"hover_time: 3.0", "hover_time: 1.0"},
                                 {"physics_rate: 500", "physics_rate: 250"}}) {
    const auto at = text.find(from);
    if (at == std::string::npos) throw std::runtime_error("the thesis scenario has no '" + from + "' any more");
    text.replace(at, from.size(), to);
  }
  return LoadScenarioText(text, "short-thesis.yaml");
}

void ExpectSameFlight(const FlightResult& a, const FlightResult& b) {
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.vo_samples, b.vo_samples);
  EXPECT_EQ(a.duration, b.duration);
  for (int k = 0; k < kAxes; ++k) {
    EXPECT_EQ(a.noise[k].fit.n, b.noise[k].fit.n);
    EXPECT_EQ(a.noise[k].fit.k, b.noise[k].fit.k);
    EXPECT_EQ(a.noise[k].adev, b.noise[k].adev);
  }
  EXPECT_EQ(a.ident.ok, b.ident.ok);
  EXPECT_EQ(a.ident.e_max, b.ident.e_max);
}

TEST(PowerStudyFlights, AFlightOfTheReplicatedDesignIsTheSameFlightRegrouped) {
  const Scenario s = ShortThesis();
  const Design one = ReplicatedDesign(s, 1), two = ReplicatedDesign(s, 2);
  // Design point 5, campaign 1 of the r = 1 design has the stream replicate 1, as replicate 1 of
  // campaign 0 of the r = 2 design.
  const auto find = [](const Design& d, int point, int replicate) {
    for (std::size_t i = 0; i < d.runs.size(); ++i) {
      if (d.runs[i].design_point == point && d.runs[i].replicate == replicate) return static_cast<int>(i);
    }
    return -1;
  };
  const FlightResult a = SimulateAndAnalyze(s, one, {1, find(one, 5, 0)});
  const FlightResult b = SimulateAndAnalyze(s, two, {0, find(two, 5, 1)});
  ExpectSameFlight(a, b);
  const std::vector<FlightResult> regrouped = RegroupFlights(two, {b}, one, 2);
  ASSERT_EQ(regrouped.size(), 1u);
  EXPECT_EQ(regrouped[0].campaign, 1);
  EXPECT_EQ(regrouped[0].run, a.run);
  EXPECT_EQ(regrouped[0].replicate, 0);
  PowerStudyOptions o;
  o.replicates = {1, 2};
  o.campaigns = 3;
  EXPECT_EQ(PowerStudyFlightCount(s, o), 3u * 32u);
}

// design.replicates.cells with one block per replicate: the power study's r replaces the default
// count, so the largest count — and the number of blocks — follows r (it used to keep the
// scenario's block count and refuse every r whose largest count differed).
TEST(ReplicatedDesign, PerCellCountsKeepOneBlockPerReplicateOfTheLargestCount) {
  Scenario s = LoadScenarioText(
      "name: cells-blocked\n"
      "seed: 4\n"
      "factors:\n"
      "  - {name: height, unit: m, levels: [1, 2]}\n"
      "  - {name: tav, unit: rad/s, levels: [0.2, 0.6]}\n"
      "design:\n"
      "  type: full\n"
      "  replicates:\n"
      "    default: 2\n"
      "    cells:\n"
      "      - {levels: {tav: 0.6}, replicates: 3}\n"
      "  blocks: 3\n",
      "cells-blocked.yaml");
  for (int r = 1; r <= 5; ++r) {
    SCOPED_TRACE(r);
    const Design d = ReplicatedDesign(s, r);
    const int largest = std::max(r, 3);
    int runs = 0, most_block = 0;
    for (const DesignRun& run : d.runs) {
      EXPECT_EQ(run.block, run.replicate + 1);  // block q holds the q-th run of every cell that has one
      most_block = std::max(most_block, run.block);
      const bool fast = run.levels[1].level_index == 1;
      EXPECT_LT(run.replicate, fast ? 3 : r);
      ++runs;
    }
    EXPECT_EQ(most_block, largest);
    EXPECT_EQ(runs, 2 * r + 2 * 3);
  }
  // Blocks that are neither 1 nor the largest count stay refused, with the design's reason.
  s.design.blocks = 2;
  EXPECT_THROW(ReplicatedDesign(s, 2), std::invalid_argument);
}

TEST(PowerStudyFlights, TheStudyIsTheSameOnOneAndTwoThreads) {
  const Scenario s = ShortThesis();
  PowerStudyOptions o;
  o.replicates = {1, 2};
  o.campaigns = Quick() ? 1 : 2;
  o.responses = {"N_x", "K_z", "e_max"};
  o.analytic_max_replicates = 8;
  o.threads = 1;
  const PowerStudy one = RunPowerStudy(s, o, nullptr);
  o.threads = 2;
  const PowerStudy two = RunPowerStudy(s, o, nullptr);
  // The r = 1 campaigns are made of the r = 2 flights.
  EXPECT_EQ(one.flights, static_cast<std::size_t>(o.campaigns) * 32u);
  ASSERT_EQ(one.responses.size(), two.responses.size());
  for (std::size_t j = 0; j < one.responses.size(); ++j) {
    const ResponsePower &a = one.responses[j], &b = two.responses[j];
    SCOPED_TRACE(a.response);
    EXPECT_EQ(a.sigma2, b.sigma2);
    EXPECT_EQ(a.cell_means, b.cell_means);
    ASSERT_EQ(a.sources.size(), b.sources.size());
    EXPECT_EQ(a.sources.size(), 10u);  // the 2-way model of 4 factors, at both r
    for (std::size_t k = 0; k < a.sources.size(); ++k) {
      EXPECT_EQ(a.sources[k].truth, b.sources[k].truth);
      for (std::size_t i = 0; i < a.sources[k].points.size(); ++i) {
        const PowerPoint &p = a.sources[k].points[i], &q = b.sources[k].points[i];
        EXPECT_EQ(p.analysed, q.analysed);
        EXPECT_EQ(p.rejected, q.rejected);
        EXPECT_EQ(std::isnan(p.power) ? -1.0 : p.power, std::isnan(q.power) ? -1.0 : q.power);
      }
    }
  }
  // N_x of the thesis models does not depend on TAV (eq. 4.9-4.14): a null source in the truth;
  // it depends on height (and, through the split by YF, on yf).
  const ResponsePower& nx = one.responses[0];
  ASSERT_TRUE(nx.truth_known);
  for (const SourcePower& sp : nx.sources) {
    if (sp.source == "tav") {
      EXPECT_EQ(sp.truth, TrueEffect::kNo);
    } else if (sp.source == "height") {
      EXPECT_EQ(sp.truth, TrueEffect::kYes);
    }
  }
  EXPECT_FALSE(one.responses[2].truth_known);  // e_max
}

}  // namespace
}  // namespace vodoe::doe
