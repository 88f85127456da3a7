// Cost of one campaign's wild restricted bootstrap test (estimation/linear_model/
// wild_bootstrap_anova.h with the keyed multipliers of doe/wild_bootstrap_draws.h) against the
// Freedman–Lane permutation test (estimation/linear_model/permutation_anova.h with
// doe/permutation_draws.h) on the thesis' shape: the 2^4 design at r = 1 (16 runs) or r = 3 (48),
// the 2-way model (11 coefficients, 10 sources), a response of scale 1e-4 whose spread is 20×
// larger at one factor's high level. Both tests include drawing their B = 999 draws per source.
//   ./build/release/bench/wild_test_bench
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "doe/permutation_draws.h"
#include "doe/wild_bootstrap_draws.h"
#include "estimation/linear_model/anova.h"
#include "estimation/linear_model/permutation_anova.h"
#include "estimation/linear_model/wild_bootstrap_anova.h"

namespace {

using vodoe::estimation::AnovaModel;
using vodoe::estimation::FactorialData;
using vodoe::estimation::ModelTerms;

struct Campaign {
  AnovaModel model;
  Eigen::VectorXd y;
};

Campaign Thesislike(int reps) {
  const int n = 16 * reps;
  FactorialData data;
  for (int f = 0; f < 4; ++f) {
    std::vector<std::string> labels;
    for (int i = 0; i < n; ++i) labels.push_back(((i / reps) >> f) & 1 ? "2" : "1");
    data.AddQualitative(std::string(1, static_cast<char>('A' + f)), labels);
  }
  AnovaModel model(data, ModelTerms::TwoWay(4));
  std::mt19937_64 engine(3);
  std::normal_distribution<double> normal;
  Eigen::VectorXd y(n);
  for (int i = 0; i < n; ++i) y[i] = 2e-4 + ((((i / reps) >> 1) & 1) ? 1e-4 : 5e-6) * normal(engine);
  return Campaign{std::move(model), y};
}

constexpr int kDraws = 999;

// state.range(0): replicates per cell; range(1): 0 Rademacher, 1 Webb.
void BM_WildTest(benchmark::State& state) {
  const Campaign c = Thesislike(static_cast<int>(state.range(0)));
  const vodoe::estimation::WildBootstrapAnova test(c.model.Design(), vodoe::estimation::HcType::kHC3);
  const auto auxiliary = state.range(1) == 0 ? vodoe::doe::WildAuxiliary::kRademacher : vodoe::doe::WildAuxiliary::kWebb;
  std::uint32_t campaign = 0;
  for (auto _ : state) {
    const vodoe::doe::PermutationKey key{.seed = 1, .campaign = campaign++, .runs = static_cast<std::uint32_t>(c.y.size())};
    const auto r = test.Test(c.y, [&](std::size_t t) { return vodoe::doe::WildMultipliers(t, kDraws, auxiliary, key); });
    benchmark::DoNotOptimize(r.p.data());
  }
}
BENCHMARK(BM_WildTest)->ArgNames({"r", "webb"})->Args({1, 0})->Args({1, 1})->Args({3, 0})->Unit(benchmark::kMillisecond);

void BM_PermutationTest(benchmark::State& state) {
  const Campaign c = Thesislike(static_cast<int>(state.range(0)));
  const vodoe::estimation::PermutationAnova test(c.model);
  const std::vector<int> strata(static_cast<std::size_t>(c.y.size()), 0);
  std::uint32_t campaign = 0;
  for (auto _ : state) {
    const vodoe::doe::PermutationKey key{.seed = 1, .campaign = campaign++, .runs = static_cast<std::uint32_t>(c.y.size())};
    const auto r = test.Test(c.y, vodoe::doe::WithinStratumPermutations(strata, kDraws, key));
    benchmark::DoNotOptimize(r.p.data());
  }
}
BENCHMARK(BM_PermutationTest)->ArgNames({"r"})->Arg(1)->Arg(3)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
