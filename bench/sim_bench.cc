// Speed of the flight simulator: one thesis flight at 250 and 500 Hz (target, issue 12: ≤ 35 ms
// CPU at 500 Hz), the same with Bullet's collision pipeline every step (the reference of the
// near-surface shortcut), its parts — the normal draws, the VO error generation, the path
// without the error — the per-flight analysis alone, and the 16 flights of the thesis design on
// 1 and 2 threads.
//
//   cmake --build build --target sim_bench && ./build/bench/sim_bench
#include <vector>

#include <benchmark/benchmark.h>
#include <omp.h>

#include "doe/design.h"
#include "doe/flight_analysis.h"
#include "doe/flight_setup.h"
#include "doe/scenario.h"
#include "sim/flight_simulator.h"

namespace {

using namespace vodoe;

struct Thesis {
  doe::Scenario scenario = doe::LoadEmbeddedScenario("thesis");
  doe::Design design = doe::BuildDesign(scenario.factors, scenario.design, scenario.seed);
  std::vector<sim::FlightSpec> specs;
  Thesis() {
    for (const auto& run : design.runs) specs.push_back(doe::MakeFlightSpec(scenario, design, run));
  }
};

const Thesis& GetThesis() {
  static const Thesis t;
  return t;
}

// One thesis flight (run 5: height 1, TAV 0.2, YF on — the longest kind, 107 s) at a physics rate.
void BM_ThesisFlight(benchmark::State& state) {
  const Thesis& t = GetThesis();
  sim::FlightOptions options = t.scenario.simulation.flight;
  options.physics_rate = static_cast<double>(state.range(0));
  const sim::FlightSpec& spec = t.specs[4];
  double simulated = 0.0;
  for (auto _ : state) {
    const sim::FlightRecord r = sim::SimulateFlight(spec, options);
    benchmark::DoNotOptimize(r.vo_position.data());
    simulated += r.duration;
  }
  state.counters["realtime_factor"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ThesisFlight)->Arg(250)->Arg(500)->Unit(benchmark::kMillisecond)->UseRealTime();

// The same flight at 500 Hz with the collision pipeline of Bullet run every step.
void BM_ThesisFlightCollisionEveryStep(benchmark::State& state) {
  const Thesis& t = GetThesis();
  sim::FlightOptions options = t.scenario.simulation.flight;
  options.collision = sim::CollisionMode::kEveryStep;
  for (auto _ : state) {
    const sim::FlightRecord r = sim::SimulateFlight(t.specs[4], options);
    benchmark::DoNotOptimize(r.vo_position.data());
  }
}
BENCHMARK(BM_ThesisFlightCollisionEveryStep)->Unit(benchmark::kMillisecond)->UseRealTime();

// The flight's path alone (no VO error), as flight.reuse: cell flies it, without the motion-capture record.
void BM_ThesisFlightPath(benchmark::State& state) {
  const Thesis& t = GetThesis();
  sim::FlightOptions options = t.scenario.simulation.flight;
  options.record_mocap = false;
  for (auto _ : state) {
    const sim::FlightRecord r = sim::SimulateFlightPath(t.specs[4], options);
    benchmark::DoNotOptimize(r.vo_truth.data());
  }
}
BENCHMARK(BM_ThesisFlightPath)->Unit(benchmark::kMillisecond)->UseRealTime();

// Standard normal draws from one Philox stream (ziggurat), in batches of 1 024.
void BM_NormalDraws(benchmark::State& state) {
  sim::RandomStream rng({.seed = 1, .stream = sim::StreamId::kDisturbance});
  std::vector<double> z(1024);
  for (auto _ : state) {
    rng.Normals(z.data(), z.size());
    benchmark::DoNotOptimize(z.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(z.size()));
}
BENCHMARK(BM_NormalDraws);

// The analysis of one thesis flight (Allan variance + nkgm fit on 3 axes, PO-MOESP, characteristics, predictor).
void BM_AnalyzeThesisFlight(benchmark::State& state) {
  const Thesis& t = GetThesis();
  sim::FlightOptions options = t.scenario.simulation.flight;
  options.record_mocap = false;
  const sim::FlightRecord record = sim::SimulateFlight(t.specs[4], options);
  for (auto _ : state) {
    const doe::FlightResult f = doe::AnalyzeFlight(record, t.scenario.analysis);
    benchmark::DoNotOptimize(f.ident.e_max);
  }
}
BENCHMARK(BM_AnalyzeThesisFlight)->Unit(benchmark::kMillisecond);

// The VO error of one thesis flight alone (noise + state space), 1 600 samples at 15 Hz.
void BM_VoErrorGeneration(benchmark::State& state) {
  const Thesis& t = GetThesis();
  sim::VoErrorParameters p = t.specs[4].error;
  p.use_state_space = true;
  p.state_space = t.scenario.simulation.error_model.state_space.At(0.2);
  const Eigen::Index n = 1600;
  const Eigen::MatrixX3d truth = Eigen::MatrixX3d::Zero(n, 3);
  const Eigen::VectorXd yaw = Eigen::VectorXd::Zero(n);
  for (auto _ : state) {
    const sim::VoErrorSeries s = sim::GenerateVoError(p, truth, yaw, {.seed = 1});
    benchmark::DoNotOptimize(s.total.data());
  }
  state.SetItemsProcessed(state.iterations() * n);
}
BENCHMARK(BM_VoErrorGeneration)->Unit(benchmark::kMicrosecond);

// The 16 flights of the thesis design, OpenMP over flights with range(0) threads.
void BM_ThesisDesign16(benchmark::State& state) {
  const Thesis& t = GetThesis();
  const int threads = static_cast<int>(state.range(0));
  double simulated = 0.0;
  for (auto _ : state) {
    std::vector<double> durations(t.specs.size());
#pragma omp parallel for schedule(dynamic) num_threads(threads)
    for (int i = 0; i < static_cast<int>(t.specs.size()); ++i) {
      durations[i] = sim::SimulateFlight(t.specs[i], t.scenario.simulation.flight).duration;
    }
    for (double d : durations) simulated += d;
  }
  state.counters["realtime_factor"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ThesisDesign16)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
