// Cost of one campaign's Tobit test (estimation/linear_model/censored_regression.h) on the thesis'
// shape: the 2^4 design ×3 (48 runs), the 2-way model (11 coefficients, 10 sources), a response of
// scale 1e-4 whose cells at one factor's high level sit near the bound 0 (≈ 40 % censored) with a
// 10× larger spread than the others. Today's test (one σ, F scale) against the scale models on
// that factor and on every main effect, asymptotic and with the parametric bootstrap (B draws per
// source; the per-draw cost is what bench/RESULTS.md "Session 11" quotes).
//   ./build/release/bench/censored_test_bench
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "estimation/linear_model/anova.h"
#include "estimation/linear_model/censored_regression.h"
#include "estimation/linear_model/design_matrix.h"

namespace {

using vodoe::estimation::AnovaModel;
using vodoe::estimation::CensoredTestOptions;
using vodoe::estimation::CensoredTypeIII;
using vodoe::estimation::FactorialData;
using vodoe::estimation::ModelTerms;

struct Campaign {
  AnovaModel model;
  Eigen::VectorXd y, limits;
  Eigen::MatrixXd scale_b, scale_main;
};

const Campaign& Thesislike() {
  static const Campaign c = [] {
    const int reps = 3, n = 16 * reps;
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
    for (int i = 0; i < n; ++i) {
      const bool high = ((i / reps) >> 1) & 1;  // factor B
      y[i] = std::max(0.0, high ? 1e-5 + 1.5e-4 * normal(engine) : 2.5e-4 + 1.5e-5 * normal(engine));
    }
    const Eigen::MatrixXd& x = model.Design().matrix;
    Eigen::MatrixXd b(n, 2), main(n, 5);
    b << Eigen::VectorXd::Ones(n), x.col(2);
    main = x.leftCols(5);
    return Campaign{std::move(model), y, Eigen::VectorXd::Zero(n), b, main};
  }();
  return c;
}

// state.range(0): 0 one σ, 1 the scale on B, 2 on every main effect; range(1): bootstrap draws.
void BM_CensoredTypeIII_48Runs(benchmark::State& state) {
  const Campaign& c = Thesislike();
  CensoredTestOptions o;
  if (state.range(0) == 1) o.scale_design = c.scale_b;
  if (state.range(0) == 2) o.scale_design = c.scale_main;
  o.bootstrap = static_cast<int>(state.range(1));
  std::mt19937_64 engine(7);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd eps(c.y.size(), std::max(o.bootstrap, 1));
  for (Eigen::Index k = 0; k < eps.size(); ++k) eps.data()[k] = normal(engine);
  o.normals = [&](std::size_t) { return eps; };
  for (auto _ : state) {
    const auto test = CensoredTypeIII(c.model, c.y, c.limits, {}, o);
    if (!test.ok) state.SkipWithError(test.error.c_str());
    benchmark::DoNotOptimize(test.p.data());
  }
}
BENCHMARK(BM_CensoredTypeIII_48Runs)
    ->ArgNames({"scale", "bootstrap"})
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({2, 0})
    ->Args({0, 199})
    ->Args({1, 199})
    ->Args({2, 199})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
