// The campaign runner: shards partition the flights; campaign 0 is `vodoe simulate` of the same
// run and the campaigns never share a random stream; RunFlights gives bit-identical flights on 1
// and 2 threads; a resumed run flies only what is missing and ends equal to a fresh one; the
// campaign ANOVA equals estimation::AnovaModel on the same responses and records, rather than
// throws, a response it cannot analyse.
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <set>
#include <stdexcept>
#include <utility>

#include <gtest/gtest.h>

#include "doe/campaign_runner.h"
#include "doe/flight_analysis.h"
#include "doe/flight_setup.h"
#include "estimation/linear_model/factorial_data.h"
#include "small_campaign.h"

namespace vodoe::doe {
namespace {

bool Quick() { return std::getenv("VODOE_TEST_QUICK") != nullptr; }

// ---- exact comparison of two flights: every double by its bits (NaN standard errors included)

bool SameBits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

void ExpectSame(double a, double b, const char* what) { EXPECT_TRUE(SameBits(a, b)) << what << ": " << a << " vs " << b; }

void ExpectSame(const std::vector<double>& a, const std::vector<double>& b, const char* what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i) ExpectSame(a[i], b[i], what);
}

void ExpectSame(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const char* what) {
  ASSERT_EQ(a.rows(), b.rows()) << what;
  ASSERT_EQ(a.cols(), b.cols()) << what;
  for (Eigen::Index i = 0; i < a.size(); ++i) ExpectSame(a.data()[i], b.data()[i], what);
}

void ExpectSameTerms(const estimation::NoiseTerms& a, const estimation::NoiseTerms& b, const char* what) {
  for (auto [x, y] : {std::pair{a.n, b.n}, {a.k, b.k}, {a.t_b, b.t_b}, {a.q_b, b.q_b}, {a.r, b.r}, {a.b, b.b}, {a.f0, b.f0}}) {
    ExpectSame(x, y, what);
  }
}

void ExpectSameFlight(const FlightResult& a, const FlightResult& b) {
  SCOPED_TRACE("campaign " + std::to_string(a.campaign) + " run " + std::to_string(a.run));
  EXPECT_EQ(a.campaign, b.campaign);
  EXPECT_EQ(a.run, b.run);
  EXPECT_EQ(a.design_point, b.design_point);
  EXPECT_EQ(a.replicate, b.replicate);
  EXPECT_EQ(a.status, b.status);
  ExpectSame(a.duration, b.duration, "duration");
  ExpectSame(a.tracking_rms, b.tracking_rms, "tracking_rms");
  EXPECT_EQ(a.vo_samples, b.vo_samples);
  for (int k = 0; k < kAxes; ++k) {
    const AxisNoiseResult &x = a.noise[k], &y = b.noise[k];
    ExpectSameTerms(x.truth, y.truth, "truth");
    EXPECT_EQ(x.truth_known, y.truth_known);
    ExpectSameTerms(x.fit, y.fit, "fit");
    for (auto [s, t] : {std::pair{x.se.n, y.se.n}, {x.se.k, y.se.k}, {x.se.t_b, y.se.t_b}, {x.se.q_b, y.se.q_b}, {x.se.r, y.se.r}}) {
      ExpectSame(s, t, "se");
    }
    ExpectSame(x.reduced_chi2, y.reduced_chi2, "reduced_chi2");
    ExpectSame(x.tau, y.tau, "tau");
    ExpectSame(x.adev, y.adev, "adev");
    ExpectSame(x.ci_low, y.ci_low, "ci_low");
    ExpectSame(x.ci_high, y.ci_high, "ci_high");
  }
  const IdentResult &p = a.ident, &q = b.ident;
  EXPECT_EQ(p.ok, q.ok);
  EXPECT_EQ(p.error, q.error);
  EXPECT_EQ(p.order, q.order);
  ExpectSame(p.A, q.A, "A");
  ExpectSame(p.B, q.B, "B");
  ExpectSame(p.C, q.C, "C");
  ExpectSame(p.K, q.K, "K");
  ExpectSame(p.innovation_cov, q.innovation_cov, "innovation_cov");
  ExpectSame(p.singular_values, q.singular_values, "singular_values");
  ASSERT_EQ(p.eig_A.size(), q.eig_A.size());
  for (std::size_t i = 0; i < p.eig_A.size(); ++i) {
    ExpectSame(p.eig_A[i].real(), q.eig_A[i].real(), "eig_A");
    ExpectSame(p.eig_A[i].imag(), q.eig_A[i].imag(), "eig_A");
  }
  ExpectSame(p.dsigma_B, q.dsigma_B, "dsigma_B");
  ExpectSame(p.e_max, q.e_max, "e_max");
  for (int k = 0; k < kAxes; ++k) {
    ExpectSame(p.sigma_G_max[k], q.sigma_G_max[k], "sigma_G_max");
    ExpectSame(p.predictor_abs_mean[k], q.predictor_abs_mean[k], "predictor_abs_mean");
    ExpectSame(p.predictor_abs_std[k], q.predictor_abs_std[k], "predictor_abs_std");
    ExpectSame(p.innovation_cov_ratio[k], q.innovation_cov_ratio[k], "innovation_cov_ratio");
    ExpectSame(p.ljung_box_p[k], q.ljung_box_p[k], "ljung_box_p");
    ExpectSame(p.input_correlation_p[k], q.input_correlation_p[k], "input_correlation_p");
  }
  EXPECT_EQ(p.noise_consistent, q.noise_consistent);
}

void ExpectSameFlights(const std::vector<FlightResult>& a, const std::vector<FlightResult>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ExpectSameFlight(a[i], b[i]);
}

// ---- units, shards and stream keys (no flying)

TEST(CampaignUnits, ShardsPartitionEveryFlightInCanonicalOrder) {
  const Scenario s = LoadEmbeddedScenario("thesis");
  const Design d = BuildScenarioDesign(s);
  const std::vector<FlightUnit> all = CampaignUnits(d, {.campaigns = 3});
  ASSERT_EQ(all.size(), 48u);
  for (std::size_t i = 0; i < all.size(); ++i) {
    EXPECT_EQ(all[i].campaign, static_cast<int>(i / 16));
    EXPECT_EQ(all[i].run_index, static_cast<int>(i % 16));
  }
  for (int count : {2, 3, 5, 48, 50}) {
    std::set<std::pair<int, int>> seen;
    for (int index = 0; index < count; ++index) {
      const std::vector<FlightUnit> shard = CampaignUnits(d, {.campaigns = 3, .shard_index = index, .shard_count = count});
      for (std::size_t j = 0; j < shard.size(); ++j) {
        const int i = shard[j].campaign * 16 + shard[j].run_index;
        EXPECT_EQ(i % count, index);
        if (j > 0) {
          EXPECT_LT(shard[j - 1].campaign * 16 + shard[j - 1].run_index, i);
        }
        EXPECT_TRUE(seen.insert({shard[j].campaign, shard[j].run_index}).second) << "held by two shards";
      }
    }
    EXPECT_EQ(seen.size(), all.size()) << count << " shards";
  }
  EXPECT_THROW(CampaignUnits(d, {.campaigns = 0}), std::invalid_argument);
  EXPECT_THROW(CampaignUnits(d, {.shard_index = 2, .shard_count = 2}), std::invalid_argument);
  EXPECT_THROW(CampaignUnits(d, {.shard_index = -1, .shard_count = 2}), std::invalid_argument);
  EXPECT_THROW(CampaignUnits(d, {.shard_count = 0}), std::invalid_argument);
}

TEST(CampaignStreams, CampaignZeroIsTheDesignRunAndCampaignsNeverShareAStream) {
  const Scenario thesis = LoadEmbeddedScenario("thesis");
  const Design d = BuildScenarioDesign(thesis);
  EXPECT_EQ(CampaignReplicateStride(d), 1);
  for (int r = 0; r < 16; ++r) {
    const sim::FlightSpec spec = CampaignFlightSpec(thesis, d, {0, r});
    const sim::FlightSpec plain = MakeFlightSpec(thesis, d, d.runs[r]);
    EXPECT_EQ(spec.key.seed, plain.key.seed);
    EXPECT_EQ(spec.key.design_point, plain.key.design_point);
    EXPECT_EQ(spec.key.replicate, plain.key.replicate);
    EXPECT_EQ(spec.cell, plain.cell);
    EXPECT_EQ(CampaignFlightSpec(thesis, d, {5, r}).key.replicate, 5u);
  }
  // Replicated cells and centre points: the stride is the replicates per cell, and no two
  // flights of three campaigns get the same (design point, replicate) key.
  const Scenario rep = LoadScenarioText(
      "factors:\n  - {name: height, unit: m, levels: [1, 2]}\n  - {name: tav, unit: rad/s, levels: [0.2, 0.6]}\n"
      "design: {type: full, replicates: 2, center_points: 3}\n"
      "error_model: {noise: {source: cells, cells: [{design_point: 0, N: [1.0e-4, 1.0e-4, 1.0e-4]},"
      " {design_point: 1, N: [1.0e-4, 1.0e-4, 1.0e-4]}, {design_point: 2, N: [1.0e-4, 1.0e-4, 1.0e-4]},"
      " {design_point: 3, N: [1.0e-4, 1.0e-4, 1.0e-4]}, {design_point: 4, N: [1.0e-4, 1.0e-4, 1.0e-4]}]}}\n",
      "rep.yaml");
  const Design dr = BuildScenarioDesign(rep);
  int largest = 0;
  for (const DesignRun& run : dr.runs) largest = std::max(largest, run.replicate);
  EXPECT_GE(largest, 2);  // the centre cell has more replicates than the factorial cells
  EXPECT_EQ(CampaignReplicateStride(dr), largest + 1);
  std::set<std::pair<std::uint32_t, std::uint32_t>> keys;
  for (int c = 0; c < 3; ++c) {
    for (int r = 0; r < static_cast<int>(dr.runs.size()); ++r) {
      const sim::FlightSpec spec = CampaignFlightSpec(rep, dr, {c, r});
      EXPECT_TRUE(keys.insert({spec.key.design_point, spec.key.replicate}).second) << "campaign " << c << " run " << r;
    }
  }
}

// ---- flying

// The small campaign (tests/doe/small_campaign.h), flown once per test process on one thread
// by the first test that asks: ctest runs every test in a process of its own, so a test that
// needs no fresh flights must not pay for them.
struct SmallCampaignSetup {
  Scenario scenario = LoadScenarioText(testing::kSmallCampaignYaml, "small.yaml");
  Design design = BuildScenarioDesign(scenario);
  CampaignRunOptions options{.campaigns = Quick() ? 1 : 2, .threads = 1};
};

const SmallCampaignSetup& Small() {
  static const SmallCampaignSetup small;
  return small;
}

int fresh_calls = 0;
const std::vector<FlightResult>& Fresh() {
  static const std::vector<FlightResult> fresh =
      RunFlights(Small().scenario, Small().design, Small().options, {}, [](const FlightResult&) { ++fresh_calls; });
  return fresh;
}

TEST(SmallCampaign, EveryFlightIsFlownOnceSortedAndAnalysed) {
  const SmallCampaignSetup& s = Small();
  const std::size_t n = static_cast<std::size_t>(s.options.campaigns) * s.design.runs.size();
  ASSERT_EQ(Fresh().size(), n);
  EXPECT_EQ(fresh_calls, static_cast<int>(n));
  for (std::size_t i = 0; i < n; ++i) {
    const FlightResult& f = Fresh()[i];
    EXPECT_EQ(f.campaign, static_cast<int>(i / s.design.runs.size()));
    EXPECT_EQ(f.run, s.design.runs[i % s.design.runs.size()].run);
    EXPECT_EQ(f.status, "completed");
    EXPECT_TRUE(f.ident.ok) << f.ident.error;
    EXPECT_GE(f.noise[0].tau.size(), 8u);
    EXPECT_TRUE(f.noise[0].truth_known);
    EXPECT_EQ(f.noise[0].truth.n, s.design.runs[i % 4].levels[0].level_index == 0 ? 3.0e-4 : 6.0e-4);
  }
}

TEST(SmallCampaign, CampaignZeroEqualsSimulateFlightOfMakeFlightSpec) {
  const SmallCampaignSetup& s = Small();
  const int r = 3;
  const sim::FlightRecord record =
      sim::SimulateFlight(MakeFlightSpec(s.scenario, s.design, s.design.runs[r]), s.scenario.simulation.flight);
  FlightResult expected = AnalyzeFlight(record, s.scenario.analysis);
  expected.campaign = 0;
  expected.run = s.design.runs[r].run;
  const FlightResult unit = SimulateAndAnalyze(s.scenario, s.design, {0, r});
  ExpectSameFlight(unit, expected);
  const FlightResult next = SimulateAndAnalyze(s.scenario, s.design, {1, r});
  EXPECT_EQ(next.campaign, 1);
  EXPECT_EQ(next.run, unit.run);
  EXPECT_NE(next.noise[0].fit.n, unit.noise[0].fit.n) << "campaign 1 repeated the streams of campaign 0";
}

TEST(SmallCampaign, TwoThreadsGiveBitIdenticalFlights) {
  CampaignRunOptions two = Small().options;
  two.threads = 2;
  ExpectSameFlights(RunFlights(Small().scenario, Small().design, two, {}, nullptr), Fresh());
}

TEST(SmallCampaign, ResumeFliesOnlyTheMissingFlightsAndEndsEqualToAFreshRun) {
  const SmallCampaignSetup& s = Small();
  std::vector<FlightResult> done;
  std::set<std::pair<int, int>> missing;
  for (std::size_t i = 0; i < Fresh().size(); ++i) {
    if (i % 2 == 0) {
      done.push_back(Fresh()[i]);
    } else {
      missing.insert({Fresh()[i].campaign, Fresh()[i].run});
    }
  }
  std::reverse(done.begin(), done.end());  // the journal's order is the completion order
  CampaignRunOptions two = s.options;
  two.threads = 2;
  int calls = 0;
  const std::vector<FlightResult> resumed = RunFlights(s.scenario, s.design, two, done, [&](const FlightResult& f) {
    ++calls;
    EXPECT_EQ(missing.count({f.campaign, f.run}), 1u) << "re-flew campaign " << f.campaign << " run " << f.run;
  });
  EXPECT_EQ(calls, static_cast<int>(missing.size()));
  ExpectSameFlights(resumed, Fresh());
  calls = 0;
  ExpectSameFlights(RunFlights(s.scenario, s.design, two, Fresh(), [&](const FlightResult&) { ++calls; }), Fresh());
  EXPECT_EQ(calls, 0);
}

TEST(SmallCampaign, ShardsFlyOnlyTheirOwnFlights) {
  const SmallCampaignSetup& s = Small();
  const int count = 3;
  for (int index = 0; index < count; ++index) {
    CampaignRunOptions shard = s.options;
    shard.shard_index = index;
    shard.shard_count = count;
    // Each shard starts from the flights of the others, so that it must fly exactly its own.
    std::vector<FlightResult> others;
    std::set<std::pair<int, int>> own;
    for (std::size_t i = 0; i < Fresh().size(); ++i) {
      if (static_cast<int>(i % count) != index) {
        others.push_back(Fresh()[i]);
      } else {
        own.insert({Fresh()[i].campaign, Fresh()[i].run});
      }
    }
    std::set<std::pair<int, int>> flown;
    const auto all = RunFlights(s.scenario, s.design, shard, others, [&](const FlightResult& f) {
      flown.insert({f.campaign, f.run});
    });
    EXPECT_EQ(flown, own) << "shard " << index;
    ExpectSameFlights(all, Fresh());
  }
}

TEST(SmallCampaign, FailingCallbackStopsTheRunAndIsRethrown) {
  int calls = 0;
  try {
    RunFlights(Small().scenario, Small().design, {.campaigns = 2, .threads = 1}, {}, [&](const FlightResult&) {
      ++calls;
      throw std::runtime_error("disk full");
    });
    FAIL() << "the callback's exception was swallowed";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("Run 1 of campaign 0: disk full"), std::string::npos) << e.what();
  }
  EXPECT_EQ(calls, 1);  // one thread: nothing is flown after the failure
}

TEST(SmallCampaign, AFlightHeldTwiceIsRefusedBeforeFlying) {
  FlightResult f;
  f.campaign = 0;
  f.run = 1;
  int calls = 0;
  EXPECT_THROW(RunFlights(Small().scenario, Small().design, Small().options, {f, f}, [&](const FlightResult&) { ++calls; }),
               std::invalid_argument);
  EXPECT_EQ(calls, 0);
}

TEST(SmallCampaign, AutoModelIsMainEffectsWhenTwoWayLeavesNoErrorAndTheRealFlightsAreAnalysed) {
  const SmallCampaignSetup& s = Small();
  // 2^2 with one replicate: 2way has 4 parameters for 4 runs.
  EXPECT_EQ(ResolveAnovaModel(s.scenario, s.design), "main");
  const std::vector<CampaignAnova> anova = AnalyzeCampaigns(s.scenario, s.design, Fresh());
  ASSERT_EQ(anova.size(), static_cast<std::size_t>(s.options.campaigns));
  for (const CampaignAnova& c : anova) {
    ASSERT_EQ(c.responses.size(), ResponseNames(s.scenario.analysis.noise_model).size());
    for (const ResponseAnova& r : c.responses) {
      if (!r.ok) {
        // Only a response the fit held at one bound in all four runs may be refused.
        EXPECT_NE(r.error.find("same value in every run"), std::string::npos) << r.response << ": " << r.error;
        continue;
      }
      ASSERT_EQ(r.sources.size(), 2u);
      EXPECT_EQ(r.sources[0].name, "height");
      EXPECT_EQ(r.sources[1].name, "tav");
      EXPECT_EQ(r.residual.df, 1.0);
    }
  }
}

// ---- campaign ANOVA on synthetic flights of the thesis design

class ThesisAnova : public ::testing::Test {
 protected:
  void SetUp() override {
    scenario_ = LoadEmbeddedScenario("thesis");
    design_ = BuildScenarioDesign(scenario_);
    names_ = ResponseNames(scenario_.analysis.noise_model);
    for (int c = 0; c < 2; ++c) {
      for (const DesignRun& run : design_.runs) {
        FlightResult f;
        f.campaign = c;
        f.run = run.run;
        f.design_point = run.design_point;
        f.status = "completed";
        for (int a = 0; a < kAxes; ++a) {
          f.noise[a].tau = {1.0 / 15};
          // N grows strongly with height (level index 0/1); everything carries a deterministic
          // pseudo-random part so that no source is exactly zero.
          const double wiggle = std::sin(1.7 * run.run + 2.3 * a + 0.9 * c);
          f.noise[a].fit.n = 1e-4 * (1.0 + 2.0 * run.levels[0].level_index) + 1e-6 * wiggle;
          f.noise[a].fit.k = 1e-2 * (1.0 + 0.1 * wiggle);
          f.noise[a].fit.t_b = 10.0 + std::cos(3.1 * run.run + a + c);
          f.noise[a].fit.q_b = 1e-5 * (2.0 + std::sin(0.7 * run.run * (a + 1) + c));
        }
        f.ident.ok = true;
        f.ident.dsigma_B = 1e-3 * (2.0 + std::sin(1.3 * run.run + c));
        f.ident.sigma_G_max = {1.0 + 0.1 * std::cos(run.run + c), 0.1 + 0.01 * std::sin(2.0 * run.run), 0.01 + 0.001 * std::cos(5.0 * run.run)};
        f.ident.e_max = 0.2 + 0.05 * std::sin(4.0 * run.run + c);
        flights_.push_back(f);
      }
    }
  }
  // The response values of campaign c in run-sheet order.
  Eigen::VectorXd Response(int c, std::size_t j) const {
    Eigen::VectorXd y(16);
    for (int i = 0; i < 16; ++i) y[i] = ResponseValue(flights_[static_cast<std::size_t>(c * 16 + i)], scenario_.analysis.noise_model, j);
    return y;
  }
  Scenario scenario_;
  Design design_;
  std::vector<std::string> names_;
  std::vector<FlightResult> flights_;
};

TEST_F(ThesisAnova, PValuesEqualTheEstimationAnovaOfTheSameResponses) {
  EXPECT_EQ(ResolveAnovaModel(scenario_, design_), "2way");
  // The table built independently: numeric factors by value, yf by its labels.
  estimation::FactorialData data;
  for (std::size_t i = 0; i < design_.factors.size(); ++i) {
    if (design_.factors[i].IsQuantitative()) {
      Eigen::VectorXd v(16);
      for (int r = 0; r < 16; ++r) v[r] = design_.runs[static_cast<std::size_t>(r)].levels[i].value;
      data.AddQualitativeNumeric(design_.factors[i].name, v);
    } else {
      std::vector<std::string> labels;
      for (const DesignRun& run : design_.runs) labels.push_back(run.levels[i].label);
      data.AddQualitative(design_.factors[i].name, labels);
    }
  }
  const estimation::AnovaModel model(data, estimation::ModelTerms::TwoWay(4), {.type = estimation::SumOfSquares::kTypeIII});
  const std::vector<CampaignAnova> anova = AnalyzeCampaigns(scenario_, design_, flights_);
  ASSERT_EQ(anova.size(), 2u);
  for (int c = 0; c < 2; ++c) {
    EXPECT_EQ(anova[c].campaign, c);
    ASSERT_EQ(anova[c].responses.size(), names_.size());
    for (std::size_t j = 0; j < names_.size(); ++j) {
      const ResponseAnova& r = anova[c].responses[j];
      SCOPED_TRACE(r.response);
      EXPECT_EQ(r.response, names_[j]);
      ASSERT_TRUE(r.ok) << r.error;
      const estimation::AnovaTable expected = model.Analyze(Response(c, j));
      ASSERT_EQ(r.sources.size(), 10u);
      for (std::size_t t = 0; t < 10; ++t) {
        EXPECT_EQ(r.sources[t].name, expected.sources[t].name);
        EXPECT_DOUBLE_EQ(r.sources[t].ss, expected.sources[t].ss);
        EXPECT_EQ(r.sources[t].df, expected.sources[t].df);
        EXPECT_DOUBLE_EQ(r.sources[t].p, expected.sources[t].p);
      }
      EXPECT_DOUBLE_EQ(r.residual.ss, expected.error.ss);
      EXPECT_EQ(r.residual.df, 5.0);
    }
  }
  // The strong height effect on N is found, under the right name.
  EXPECT_EQ(anova[0].responses[0].sources[0].name, "height");
  EXPECT_LT(anova[0].responses[0].sources[0].p, 1e-6);
  EXPECT_GT(anova[0].responses[0].sources[1].p, 1e-3);
}

TEST_F(ThesisAnova, MissingOrConstantResponsesAreRefusedWithTheReason) {
  flights_[3].ident.ok = false;
  flights_[3].ident.error = "the predictor A - K C is unstable";
  flights_[16 + 5].noise[1].tau.clear();
  flights_[16 + 5].status = "wall collision: not analysed: too short";
  for (int i = 0; i < 16; ++i) flights_[static_cast<std::size_t>(16 + i)].noise[2].fit.t_b = 0.0667;
  const std::vector<CampaignAnova> anova = AnalyzeCampaigns(scenario_, design_, flights_);
  ASSERT_EQ(anova.size(), 2u);
  const std::size_t dsigma = names_.size() - 5;
  for (std::size_t j = 0; j < names_.size(); ++j) {
    const ResponseAnova& r = anova[0].responses[j];
    if (j >= dsigma) {
      EXPECT_FALSE(r.ok) << r.response;
      EXPECT_NE(r.error.find("missing for run 4 of campaign 0 (the identification failed: the predictor A - K C is unstable)"),
                std::string::npos)
          << r.error;
      EXPECT_TRUE(r.sources.empty());
    } else {
      EXPECT_TRUE(r.ok) << r.response << ": " << r.error;
    }
  }
  const auto response = [&](int c, const std::string& name) {
    for (const ResponseAnova& r : anova[c].responses) {
      if (r.response == name) return r;
    }
    return ResponseAnova{};
  };
  EXPECT_FALSE(response(1, "N_y").ok);
  EXPECT_NE(response(1, "N_y").error.find("missing for run 6 of campaign 1 (wall collision: not analysed"), std::string::npos)
      << response(1, "N_y").error;
  EXPECT_TRUE(response(1, "N_x").ok);
  EXPECT_FALSE(response(1, "T_B_z").ok);
  EXPECT_NE(response(1, "T_B_z").error.find("same value in every run of campaign 1"), std::string::npos);
  EXPECT_TRUE(response(1, "dsigma_B").ok);
}

TEST_F(ThesisAnova, IncompleteCampaignsAreSkipped) {
  flights_.erase(flights_.begin() + 20);
  const std::vector<CampaignAnova> anova = AnalyzeCampaigns(scenario_, design_, flights_);
  ASSERT_EQ(anova.size(), 1u);
  EXPECT_EQ(anova[0].campaign, 0);
  flights_[0].run = 17;
  EXPECT_THROW(AnalyzeCampaigns(scenario_, design_, flights_), std::invalid_argument);
}

TEST_F(ThesisAnova, ExplicitModelsAndSumsOfSquaresAreUsed) {
  scenario_.analysis.anova.model = AnovaModelChoice::kMain;
  scenario_.analysis.anova.sstype = 1;
  EXPECT_EQ(ResolveAnovaModel(scenario_, design_), "main");
  const std::vector<CampaignAnova> anova = AnalyzeCampaigns(scenario_, design_, flights_);
  ASSERT_TRUE(anova[0].responses[0].ok);
  EXPECT_EQ(anova[0].responses[0].sources.size(), 4u);
  EXPECT_EQ(anova[0].responses[0].residual.df, 11.0);
  // The full model leaves no error degrees of freedom without replicates: every response says so.
  scenario_.analysis.anova.model = AnovaModelChoice::kFull;
  const std::vector<CampaignAnova> full = AnalyzeCampaigns(scenario_, design_, flights_);
  ASSERT_EQ(full.size(), 2u);
  for (const ResponseAnova& r : full[0].responses) {
    EXPECT_FALSE(r.ok);
    EXPECT_NE(r.error.find("the full ANOVA model cannot be fitted to this design"), std::string::npos) << r.error;
  }
}

// ---- flight reuse (flight.reuse: cell)

TEST(FlightReuse, BaseReplicateIsTheFirstOfItsBlock) {
  EXPECT_EQ(ReuseBase({.mode = FlightReuse::kCell, .block = 100}, 0), 0u);
  EXPECT_EQ(ReuseBase({.mode = FlightReuse::kCell, .block = 100}, 99), 0u);
  EXPECT_EQ(ReuseBase({.mode = FlightReuse::kCell, .block = 100}, 100), 100u);
  EXPECT_EQ(ReuseBase({.mode = FlightReuse::kCell, .block = 3}, 8), 6u);
  EXPECT_EQ(ReuseBase({.mode = FlightReuse::kCell, .block = 0}, 12345), 0u);
}

TEST(FlightReuse, ScenarioKeysAreReadAndCheckedWithTheirPlace) {
  const Scenario none = LoadEmbeddedScenario("thesis");
  EXPECT_EQ(none.simulation.reuse.mode, FlightReuse::kNone);
  const std::string base = testing::kSmallCampaignYaml;
  const std::string at = "flight:\n";
  std::string text = base;
  text.insert(text.find(at) + at.size(), "  reuse: cell\n  reuse_block: 0\n");
  const Scenario cell = LoadScenarioText(text, "cell.yaml");
  EXPECT_EQ(cell.simulation.reuse.mode, FlightReuse::kCell);
  EXPECT_EQ(cell.simulation.reuse.block, 0);
  text = base;
  text.insert(text.find(at) + at.size(), "  reuse: cells\n");
  try {
    LoadScenarioText(text, "bad.yaml");
    FAIL() << "expected an error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("expected 'none' or 'cell', found 'cells'"), std::string::npos) << e.what();
  }
  text = base;
  text.insert(text.find(at) + at.size(), "  reuse_block: -1\n");
  EXPECT_THROW(LoadScenarioText(text, "bad.yaml"), std::exception);
}

Scenario SmallWithReuse(int block) {
  std::string text = testing::kSmallCampaignYaml;
  const std::string at = "flight:\n";
  text.insert(text.find(at) + at.size(), "  reuse: cell\n  reuse_block: " + std::to_string(block) + "\n");
  return LoadScenarioText(text, "small-reuse.yaml");
}

// Blocks of two stream replicates over three campaigns: campaigns 0 and 2 fly their own paths
// (the bases), campaign 1 reuses campaign 0's. The noise-term analysis is that of reuse: none
// to the bit in every flight (the generator reads only its key and the sample count); the base
// campaigns are reuse: none in everything; the rest share the path (duration, tracking) but
// draw their own error; 1 and 2 threads agree.
TEST(FlightReuse, CellReuseSharesPathsDrawsOwnErrorsAndKeepsNoiseResults) {
  const SmallCampaignSetup& s = Small();
  const Scenario cell = SmallWithReuse(2);
  const int campaigns = Quick() ? 2 : 3;
  const std::vector<FlightResult> reused = RunFlights(cell, s.design, {.campaigns = campaigns, .threads = 1}, {}, nullptr);
  const std::vector<FlightResult> plain = RunFlights(s.scenario, s.design, {.campaigns = campaigns, .threads = 1}, {}, nullptr);
  ASSERT_EQ(reused.size(), plain.size());
  const std::size_t runs = s.design.runs.size();
  for (std::size_t i = 0; i < reused.size(); ++i) {
    const FlightResult &a = reused[i], &b = plain[i];
    SCOPED_TRACE("campaign " + std::to_string(a.campaign) + " run " + std::to_string(a.run));
    if (a.campaign % 2 == 0) {
      ExpectSameFlight(a, b);
      continue;
    }
    const FlightResult& base = reused[i - runs];  // same run, campaign − 1
    ExpectSame(a.duration, base.duration, "duration");
    ExpectSame(a.tracking_rms, base.tracking_rms, "tracking_rms");
    EXPECT_NE(a.tracking_rms, b.tracking_rms);  // not the path of its own key
    for (int k = 0; k < kAxes; ++k) {
      ExpectSameTerms(a.noise[k].fit, b.noise[k].fit, "fit");
      ExpectSame(a.noise[k].adev, b.noise[k].adev, "adev");
      ASSERT_FALSE(a.noise[k].adev.empty());
      EXPECT_NE(a.noise[k].adev[0], base.noise[k].adev[0]);  // a fresh error, not the base's
    }
    EXPECT_TRUE(a.ident.ok) << a.ident.error;
    EXPECT_NE(a.ident.dsigma_B, b.ident.dsigma_B);
  }
  ExpectSameFlights(RunFlights(cell, s.design, {.campaigns = campaigns, .threads = 2}, {}, nullptr), reused);
  // A lone unit (no shared cache) flies its base itself and gives the same flight.
  ExpectSameFlight(SimulateAndAnalyze(cell, s.design, {1, 2}), reused[runs + 2]);
  // One path per design point and block.
  SharedFlightPaths paths(cell.simulation.flight, cell.simulation.reuse);
  for (int c = 0; c < campaigns; ++c) {
    for (int r = 0; r < static_cast<int>(runs); ++r) paths.PathOf(CampaignFlightSpec(cell, s.design, {c, r}));
  }
  EXPECT_EQ(paths.Flown(), static_cast<long long>(runs) * ((campaigns + 1) / 2));
}

// On the thesis scenario (one path per design point for the run), the identification
// statistics with reuse: cell agree with reuse: none within their Monte Carlo intervals (the
// paths of one cell differ only by millimetres of gusts and actuator noise, so sharing one
// changes the identification's input by far less than the VO error does), and the noise-term
// responses are equal to the bit. bench/RESULTS.md has the same comparison over 1 000 campaigns
// with the ANOVA rejection rates.
TEST(FlightReuse, ThesisIdentificationStatisticsAgreeWithAndWithoutReuse) {
  Scenario none = LoadEmbeddedScenario("thesis");
  Scenario cell = none;
  cell.simulation.reuse = {.mode = FlightReuse::kCell, .block = 0};
  const Design d = BuildScenarioDesign(none);
  const int campaigns = Quick() ? 2 : 4;
  const std::vector<FlightResult> a = RunFlights(none, d, {.campaigns = campaigns, .threads = 2}, {}, nullptr);
  const std::vector<FlightResult> b = RunFlights(cell, d, {.campaigns = campaigns, .threads = 2}, {}, nullptr);
  ASSERT_EQ(a.size(), b.size());
  const estimation::NoiseModelKind model = none.analysis.noise_model;
  const std::vector<std::string> names = ResponseNames(model);
  const std::size_t noise_responses = names.size() - 5;
  for (std::size_t j = 0; j < names.size(); ++j) {
    if (j < noise_responses) {
      for (std::size_t i = 0; i < a.size(); ++i) {
        ExpectSame(ResponseValue(a[i], model, j), ResponseValue(b[i], model, j), names[j].c_str());
      }
      continue;
    }
    // Mean of the statistic over all flights, reuse: cell against reuse: none.
    double ma = 0.0, mb = 0.0, va = 0.0, vb = 0.0;
    const double n = static_cast<double>(a.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      ma += ResponseValue(a[i], model, j) / n;
      mb += ResponseValue(b[i], model, j) / n;
    }
    for (std::size_t i = 0; i < a.size(); ++i) {
      va += std::pow(ResponseValue(a[i], model, j) - ma, 2) / (n - 1);
      vb += std::pow(ResponseValue(b[i], model, j) - mb, 2) / (n - 1);
    }
    EXPECT_NEAR(mb, ma, 4.0 * std::sqrt((va + vb) / n)) << names[j];
    EXPECT_GT(vb, 0.0) << names[j];
  }
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].campaign == 0) ExpectSameFlight(a[i], b[i]);  // the paths are campaign 0's flights
  }
}

}  // namespace
}  // namespace vodoe::doe
