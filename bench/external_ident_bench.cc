// Where the runner's time per flight goes for an external identification method (issue 23's
// target: ≤ 20 ms a flight beyond the user's command): each step of results/external_ident_method.cc
// and of the scoring that follows, on a flight of the thesis campaign's size (1 438 VO samples,
// u and y T × 3, a 3-state model), one at a time:
//   input_file    WriteIdentificationInput: the HDF5 file {in}
//   spawn_true    doe::RunChildProcess of /bin/true: posix_spawn, the wait (pidfd), the reap
//   read_answer   ReadIdentificationAnswer of a JSON answer as numpy_pomoesp.py writes it
//   check_model   doe::CheckIdentifiedModel
//   describe      doe::DescribeIdentifiedModel without the method's own checks (what an external
//                 method costs: the noise model's checks, residual tests, predictor), and with
//                 them (what a built-in costs)
//   compare       doe::CompareWithTruth (basis-free comparison with the true model)
//   identify_cp   the whole Identify of an external method whose command is /bin/cp of the answer
//   bench/external_ident_bench [--benchmark_filter=…]
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include <benchmark/benchmark.h>

#include "doe/analysis_spec.h"
#include "doe/child_process.h"
#include "doe/flight_analysis.h"
#include "doe/identification_method.h"
#include "doe/identification_method_registry.h"
#include "estimation/subspace/subspace_identification.h"
#include "results/external_ident_method.h"

namespace {

namespace fs = std::filesystem;
using vodoe::doe::IdentifiedModel;

constexpr Eigen::Index kSamples = 1438;  // the thesis campaign's run 1 at 15 Hz

struct Flight {
  Eigen::MatrixXd u, y, reference;
  IdentifiedModel model;
  vodoe::doe::StateSpaceTruth truth;
  std::string dir, answer;
};

// A flight whose y is a stable 3-state innovation model driven by a smooth u, and that model.
const Flight& TheFlight() {
  static const Flight f = [] {
    Flight f;
    std::mt19937_64 rng(23);
    std::normal_distribution<double> e(0.0, 0.002);
    Eigen::Matrix3d a = Eigen::Vector3d(0.99, 0.97, 0.95).asDiagonal();
    a(0, 1) = 0.02;
    const Eigen::Matrix3d b = 0.01 * Eigen::Matrix3d::Identity(), c = Eigen::Matrix3d::Identity(),
                          k = 0.3 * Eigen::Matrix3d::Identity();
    f.u.resize(kSamples, 3);
    f.y.resize(kSamples, 3);
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    for (Eigen::Index t = 0; t < kSamples; ++t) {
      for (int i = 0; i < 3; ++i) f.u(t, i) = std::sin(0.01 * t * (i + 1)) + 0.1 * std::cos(0.07 * t);
      const Eigen::Vector3d et(e(rng), e(rng), e(rng));
      f.y.row(t) = (c * x + et).transpose();
      x = a * x + b * f.u.row(t).transpose() + k * et;
    }
    f.reference = f.u - f.y;
    f.model.A = a;
    f.model.B = b;
    f.model.C = c;
    f.model.K = k;
    f.model.innovation_cov = 4e-6 * Eigen::Matrix3d::Identity();
    f.truth.present = f.truth.alone = true;
    f.truth.A = a;
    f.truth.B = b;
    f.truth.C = c;
    f.truth.K = k;
    f.truth.innovation_cov = f.model.innovation_cov;
    vodoe::doe::SetMinimumPhaseTruth(f.truth);
    f.dir = (fs::temp_directory_path() / ("vodoe-ident-bench-" + std::to_string(::getpid()))).string();
    fs::create_directories(f.dir);
    f.answer = f.dir + "/answer.json";
    std::ofstream out(f.answer);
    const auto rows = [](const Eigen::MatrixXd& m) {
      std::string s = "[";
      for (Eigen::Index i = 0; i < m.rows(); ++i) {
        s += i ? ", [" : "[";
        for (Eigen::Index j = 0; j < m.cols(); ++j) s += (j ? ", " : "") + std::to_string(m(i, j));
        s += "]";
      }
      return s + "]";
    };
    out << "{\"A\": " << rows(a) << ", \"B\": " << rows(b) << ", \"C\": " << rows(c) << ", \"K\": " << rows(k)
        << ", \"innovation_cov\": " << rows(f.model.innovation_cov) << ", \"x0\": [0, 0, 0]}";
    return f;
  }();
  return f;
}

vodoe::doe::IdentificationSeries SeriesOf(const Flight& f) {
  return vodoe::doe::IdentificationSeries{.flight = "c0-r1", .input = "vo_position", .u = f.u, .y = f.y,
                                          .reference = f.reference, .rate_hz = 15.0, .order = 3, .block_rows = 10,
                                          .feedthrough = false};
}

void BM_input_file(benchmark::State& state) {
  const Flight& f = TheFlight();
  const std::string path = f.dir + "/in.h5";
  for (auto _ : state) vodoe::results::WriteIdentificationInput(path, SeriesOf(f), "bench");
}
BENCHMARK(BM_input_file)->Unit(benchmark::kMillisecond);

void BM_spawn_true(benchmark::State& state) {
  vodoe::doe::ChildProcessOptions o;
  o.argv = {"/bin/true"};
  for (auto _ : state) benchmark::DoNotOptimize(vodoe::doe::RunChildProcess(o).exit_status);
}
BENCHMARK(BM_spawn_true)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_read_answer(benchmark::State& state) {
  const Flight& f = TheFlight();
  for (auto _ : state) benchmark::DoNotOptimize(vodoe::results::ReadIdentificationAnswer(f.answer).A(0, 0));
}
BENCHMARK(BM_read_answer)->Unit(benchmark::kMillisecond);

void BM_check_model(benchmark::State& state) {
  const Flight& f = TheFlight();
  for (auto _ : state) vodoe::doe::CheckIdentifiedModel(f.model, 3, 3, 3, false);
}
BENCHMARK(BM_check_model)->Unit(benchmark::kMillisecond);

void BM_describe_without_checks(benchmark::State& state) {
  const Flight& f = TheFlight();
  for (auto _ : state) benchmark::DoNotOptimize(vodoe::doe::DescribeIdentifiedModel(f.model, f.u, f.y).e_max);
}
BENCHMARK(BM_describe_without_checks)->Unit(benchmark::kMillisecond);

void BM_describe_with_checks(benchmark::State& state) {
  const Flight& f = TheFlight();
  IdentifiedModel m = f.model;
  m.checks = vodoe::doe::IdentifiedModelChecks{};
  for (auto _ : state) benchmark::DoNotOptimize(vodoe::doe::DescribeIdentifiedModel(m, f.u, f.y).e_max);
}
BENCHMARK(BM_describe_with_checks)->Unit(benchmark::kMillisecond);

void BM_compare(benchmark::State& state) {
  const Flight& f = TheFlight();
  vodoe::doe::IdentVariant v;
  v.ident = vodoe::doe::DescribeIdentifiedModel(f.model, f.u, f.y);
  for (auto _ : state) {
    vodoe::doe::CompareWithTruth(v, f.truth, vodoe::doe::IdentInput::kVoPosition, f.y);
    benchmark::DoNotOptimize(v.rel_h2_error);
  }
}
BENCHMARK(BM_compare)->Unit(benchmark::kMillisecond);

void BM_identify_cp(benchmark::State& state) {
  const Flight& f = TheFlight();
  vodoe::doe::IdentMethodSpec spec{.name = "trivial"};
  spec.command = {"/bin/cp", f.answer, "{out}"};
  spec.timeout = 30;
  const auto method = vodoe::results::MakeExternalCommandMethod(spec, {.work_dir = f.dir + "/work"});
  for (auto _ : state) benchmark::DoNotOptimize(method->Identify(SeriesOf(f)).A(0, 0));
}
BENCHMARK(BM_identify_cp)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
