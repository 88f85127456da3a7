// Speed of the ANOVA engine (issue 4): a Type III 2-way ANOVA on the 2^4 design with 5
// replicates (80 runs, tests/fixtures/anova/data_07.csv — the data bench/peers/anova_car_bench.R
// times car::Anova on), per call from scratch and with the model reused; and the whole analysis
// of one campaign: the unreplicated 2^4 design, 16 responses, 1-way and 2-way tables with p.
//   ./build/release/bench/anova_bench      (see bench/RESULTS.md, "ANOVA")
#include <random>
#include <string>

#include <benchmark/benchmark.h>

#include "estimation/linear_model/anova.h"
#include "results/csv_table.h"

namespace {

using vodoe::estimation::AnovaBatch;
using vodoe::estimation::AnovaModel;
using vodoe::estimation::FactorialData;
using vodoe::estimation::ModelTerms;

struct Data {
  FactorialData factors;
  Eigen::VectorXd y;
};

const Data& Replicated() {
  static const Data data = [] {
    std::string root = __FILE__;
    root = root.substr(0, root.rfind("/bench/"));
    const auto table = vodoe::results::CsvTable::Read(root + "/tests/fixtures/anova/data_07.csv");
    Data d;
    for (const char* f : {"A", "B", "C", "D"}) d.factors.AddQualitative(f, table.Text(f));
    d.y = table.Numeric("y");
    return d;
  }();
  return data;
}

void BM_TypeIIITwoWay_80Runs_FromScratch(benchmark::State& state) {
  const Data& d = Replicated();
  const ModelTerms terms = ModelTerms::TwoWay(4);
  for (auto _ : state) {
    const AnovaModel model(d.factors, terms);
    benchmark::DoNotOptimize(model.Analyze(d.y));
  }
}
BENCHMARK(BM_TypeIIITwoWay_80Runs_FromScratch);

void BM_TypeIIIMain_80Runs_FromScratch(benchmark::State& state) {
  const Data& d = Replicated();
  const ModelTerms terms = ModelTerms::MainEffects(4);
  for (auto _ : state) {
    const AnovaModel model(d.factors, terms);
    benchmark::DoNotOptimize(model.Analyze(d.y));
  }
}
BENCHMARK(BM_TypeIIIMain_80Runs_FromScratch);

void BM_TypeIIITwoWay_80Runs_ModelReused(benchmark::State& state) {
  const Data& d = Replicated();
  const AnovaModel model(d.factors, ModelTerms::TwoWay(4));
  AnovaBatch batch;
  for (auto _ : state) {
    model.AnalyzeMany(d.y, batch);
    benchmark::DoNotOptimize(batch.p.data());
  }
}
BENCHMARK(BM_TypeIIITwoWay_80Runs_ModelReused);

// One campaign: 16 runs (2^4, one replicate), 16 responses, both thesis models with p-values,
// the models built inside the timed loop.
void BM_Campaign_2to4_16Responses_OneAndTwoWay(benchmark::State& state) {
  FactorialData data;
  for (int f = 0; f < 4; ++f) {
    Eigen::VectorXd v(16);
    for (int r = 0; r < 16; ++r) v[r] = (r >> (3 - f)) & 1;
    data.AddQualitativeNumeric(std::string(1, static_cast<char>('A' + f)), v);
  }
  std::mt19937_64 gen(1);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd y(16, 16);
  for (Eigen::Index i = 0; i < y.size(); ++i) y.data()[i] = normal(gen);
  AnovaBatch one, two;
  for (auto _ : state) {
    const AnovaModel one_way(data, ModelTerms::MainEffects(4));
    const AnovaModel two_way(data, ModelTerms::TwoWay(4));
    one_way.AnalyzeMany(y, one);
    two_way.AnalyzeMany(y, two);
    benchmark::DoNotOptimize(one.p.data());
    benchmark::DoNotOptimize(two.p.data());
  }
}
BENCHMARK(BM_Campaign_2to4_16Responses_OneAndTwoWay)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
