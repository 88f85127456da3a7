// Benchmarks of the Allan-variance engine (estimation/allan/): the overlapping estimator on the
// octave grid over 10^6 and 10^8 samples (samples per second single-threaded), the other
// estimators and the streaming form at 10^6, and the fit; BM_AllanCovarianceNkgm the exact
// covariance of the estimates that `vodoe allan --fit nkgm` computes once on 10^6 samples (the
// terms fitted to bench/peers/allan_whole_process.sh's white series, octave grid m = 1 … 2^18).
//
// BM_OadevOctaveSharedSeries times the series written by bench/peers/allan_numpy.py (raw
// float64, path in VODOE_ALLAN_SERIES), so that the NumPy peer and this engine run on the same
// 10^6 samples in one session; the script prints the ratio (bench/RESULTS.md, "Allan variance").
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "estimation/allan/allan_confidence.h"
#include "estimation/allan/allan_covariance.h"
#include "estimation/allan/allan_variance.h"
#include "estimation/allan/noise_fit.h"
#include "estimation/allan/streaming_allan.h"

namespace {

using vodoe::estimation::AllanEstimator;
using vodoe::estimation::AllanOptions;

const Eigen::VectorXd& WhiteSeries(Eigen::Index n) {
  static Eigen::VectorXd cached;
  if (cached.size() != n) {
    cached.resize(n);
    std::mt19937_64 rng(42);
    std::normal_distribution<double> normal;
    for (Eigen::Index i = 0; i < n; ++i) cached[i] = normal(rng);
  }
  return cached;
}

void RunEstimator(benchmark::State& state, AllanEstimator estimator, const Eigen::VectorXd& y) {
  AllanOptions options;
  options.estimator = estimator;
  for (auto _ : state) {
    auto r = vodoe::estimation::ComputeAllanVariance(y, 100.0, options);
    benchmark::DoNotOptimize(r.avar.data());
  }
  state.SetItemsProcessed(state.iterations() * y.size());
}

void BM_OadevOctave(benchmark::State& state) { RunEstimator(state, AllanEstimator::kOverlapping, WhiteSeries(state.range(0))); }
void BM_AdevOctave(benchmark::State& state) { RunEstimator(state, AllanEstimator::kNonOverlapping, WhiteSeries(state.range(0))); }
void BM_MdevOctave(benchmark::State& state) { RunEstimator(state, AllanEstimator::kModified, WhiteSeries(state.range(0))); }

void BM_StreamingOadevOctave(benchmark::State& state) {
  const Eigen::VectorXd& y = WhiteSeries(state.range(0));
  for (auto _ : state) {
    vodoe::estimation::StreamingAllanVariance s(100.0);
    s.Add(y);
    auto r = s.Result();
    benchmark::DoNotOptimize(r.avar.data());
  }
  state.SetItemsProcessed(state.iterations() * y.size());
}

void BM_IntervalsAndFit(benchmark::State& state) {
  const Eigen::VectorXd& y = WhiteSeries(state.range(0));
  const auto r = vodoe::estimation::ComputeAllanVariance(y, 100.0);
  for (auto _ : state) {
    const auto ci = vodoe::estimation::ComputeConfidenceIntervals(y, r);
    auto fit = vodoe::estimation::FitNoiseModel(r, ci);
    benchmark::DoNotOptimize(fit.terms.n);
  }
}

void BM_AllanCovarianceNkgm(benchmark::State& state) {
  const std::int64_t length = state.range(0);
  std::vector<std::int64_t> m;
  for (std::int64_t v = 1; v <= vodoe::estimation::MaxAveragingFactor(AllanEstimator::kOverlapping, length); v *= 2) {
    m.push_back(v);
  }
  const vodoe::estimation::NoiseTerms terms{.n = 0.1000390851515209, .k = 2.802658075003032e-05,
                                            .t_b = 213.11934025098103, .q_b = 4.5251479957208346e-08};
  for (auto _ : state) {
    const Eigen::MatrixXd c = vodoe::estimation::AllanCovariance(terms, 100.0, length, m, AllanEstimator::kOverlapping);
    benchmark::DoNotOptimize(c(0, 0));
  }
}

void BM_OadevOctaveSharedSeries(benchmark::State& state) {
  const char* path = std::getenv("VODOE_ALLAN_SERIES");
  if (path == nullptr) {
    state.SkipWithError("VODOE_ALLAN_SERIES is not set (bench/peers/allan_numpy.py sets it)");
    return;
  }
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  const std::streamsize bytes = in.tellg();
  in.seekg(0);
  Eigen::VectorXd y(static_cast<Eigen::Index>(bytes / 8));
  in.read(reinterpret_cast<char*>(y.data()), bytes);
  RunEstimator(state, AllanEstimator::kOverlapping, y);
  // The deviations, for the script to compare with NumPy's.
  const auto r = vodoe::estimation::ComputeAllanVariance(y, 100.0);
  for (std::size_t i = 0; i < r.m.size(); ++i) state.counters["adev_m" + std::to_string(r.m[i])] = r.adev[i];
}

}  // namespace

BENCHMARK(BM_OadevOctave)->Arg(1000000)->Arg(100000000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AdevOctave)->Arg(1000000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MdevOctave)->Arg(1000000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StreamingOadevOctave)->Arg(1000000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_IntervalsAndFit)->Arg(1000000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AllanCovarianceNkgm)->Arg(1000000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_OadevOctaveSharedSeries)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
