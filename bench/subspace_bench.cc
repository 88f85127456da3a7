// PO-MOESP speed (issue 5): 3 inputs, 3 outputs, order 3, 10 block rows, N = 2 000 and 20 000,
// single-threaded, against SLICOT's MOESP (IB01AD METH='M' ALG='C' + IB01BD) on the same data in
// the same program when SLICOT is found (VODOE_HAVE_SLICOT, see bench/CMakeLists.txt).
//
//   ./build/release/subspace_bench --benchmark_min_time=1
//
// Pairs: "ABCD" = A, B, C, D only (vodoe noise_model = false, SLICOT JOBCK = 'N'); "ABCDK" = also
// the covariances and the Kalman gain (vodoe noise_model = true, SLICOT JOBCK = 'K'); vodoe's
// "ABCDK_riccati" is its Riccati step alone, "ABCDK" with the prediction-error refinement.
#include <random>
#include <vector>

#include <Eigen/Core>
#include <Eigen/LU>
#include <benchmark/benchmark.h>

#include "estimation/subspace/state_space.h"
#include "estimation/subspace/subspace_identification.h"

#ifdef VODOE_HAVE_SLICOT
#include "tests/peers/slicot_api.h"
#endif

namespace {

using vodoe::estimation::StateSpaceModel;

constexpr int kInputs = 3;
constexpr int kOutputs = 3;
constexpr int kOrder = 3;
constexpr int kBlockRows = 10;

struct Data {
  Eigen::MatrixXd u, y;
};

// A stable 3x3 system of order 3 in innovation form, white input, e ~ N(0, 0.01 I).
const Data& MakeData(int samples) {
  static std::vector<std::pair<int, Data>> cache;
  for (const auto& [n, d] : cache)
    if (n == samples) return d;
  std::mt19937_64 rng(2026);
  std::normal_distribution<double> normal(0.0, 1.0);
  StateSpaceModel sys;
  sys.A = Eigen::MatrixXd(3, 3);
  sys.A << 0.8, 0.3, 0.0, -0.3, 0.8, 0.1, 0.0, 0.0, 0.6;
  sys.B = Eigen::MatrixXd::NullaryExpr(3, 3, [&] { return normal(rng); });
  sys.C = Eigen::MatrixXd::NullaryExpr(3, 3, [&] { return normal(rng); });
  sys.D = Eigen::MatrixXd::Zero(3, 3);
  const Eigen::MatrixXd K = 0.3 * Eigen::MatrixXd::NullaryExpr(3, 3, [&] { return normal(rng); });
  Data d;
  d.u = Eigen::MatrixXd::NullaryExpr(samples, kInputs, [&] { return normal(rng); });
  d.y.resize(samples, kOutputs);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(3);
  for (int t = 0; t < samples; ++t) {
    const Eigen::VectorXd e = 0.1 * Eigen::VectorXd::NullaryExpr(3, [&] { return normal(rng); });
    d.y.row(t) = (sys.C * x + e).transpose();
    x = sys.A * x + sys.B * d.u.row(t).transpose() + K * e;
  }
  cache.emplace_back(samples, d);
  return cache.back().second;
}

// What the noise model costs: none (A, B, C, D only), the Riccati step of the state residuals
// alone (what SLICOT's JOBCK = 'K' does), or that step refined by prediction error (the default:
// K, x̂(0) and Σe of the predictor's own residuals, then the invariant and the residual tests).
enum class Noise { kNone, kRiccati, kPredictionError };

void BM_VodoePoMoesp(benchmark::State& state, Noise noise) {
  const Data& d = MakeData(static_cast<int>(state.range(0)));
  vodoe::estimation::SubspaceOptions opt;
  opt.block_rows = kBlockRows;
  opt.order = kOrder;
  opt.feedthrough = true;  // like SLICOT's JOB = 'A'
  opt.noise_model = noise != Noise::kNone;
  opt.noise_route = noise == Noise::kRiccati ? vodoe::estimation::NoiseModelRoute::kRiccati
                                             : vodoe::estimation::NoiseModelRoute::kPredictionError;
  for (auto _ : state) {
    auto r = vodoe::estimation::IdentifySubspace(d.u, d.y, opt);
    benchmark::DoNotOptimize(r.model.A.data());
  }
}
BENCHMARK_CAPTURE(BM_VodoePoMoesp, ABCD, Noise::kNone)->Arg(2000)->Arg(20000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_VodoePoMoesp, ABCDK_riccati, Noise::kRiccati)->Arg(2000)->Arg(20000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_VodoePoMoesp, ABCDK, Noise::kPredictionError)->Arg(2000)->Arg(20000)->Unit(benchmark::kMillisecond);

#ifdef VODOE_HAVE_SLICOT
void BM_SlicotMoesp(benchmark::State& state, bool kalman) {
  const Data& d = MakeData(static_cast<int>(state.range(0)));
  const int nsmp = static_cast<int>(d.u.rows());
  const int m = kInputs, l = kOutputs, nobr = kBlockRows;
  const int nr = 2 * (m + l) * nobr;
  const int ldr = std::max(nr, 3 * m * nobr);
  std::vector<double> r(static_cast<std::size_t>(ldr) * nr), sv(static_cast<std::size_t>(l) * nobr);
  const int ldwork = nsmp * nr + 20 * nr * nr;  // room for the QR fallback too
  std::vector<double> dwork(static_cast<std::size_t>(ldwork));
  std::vector<int> iwork(static_cast<std::size_t>(nr * nr + 1000));
  std::vector<int> bwork(100);
  int n = kOrder;
  std::vector<double> a(n * n), c(l * n), b(n * m), dd(l * m), q(n * n), ry(l * l), s(n * l), k(n * l);
  const double rcond = 0.0, tol = -1.0, tol2 = 0.0;
  const char* jobck = kalman ? "K" : "N";
  for (auto _ : state) {
    int nest = 0, iwarn = 0, info = 0;
    ib01ad_("M", "C", "M", "O", "N", "N", &nobr, &m, &l, &nsmp, d.u.data(), &nsmp, d.y.data(), &nsmp, &nest,
            r.data(), &ldr, sv.data(), &rcond, &tol, iwork.data(), dwork.data(), &ldwork, &iwarn, &info, 1, 1, 1, 1,
            1, 1);
    if (info != 0) state.SkipWithError("IB01AD failed");
    ib01bd_("M", "A", jobck, &nobr, &n, &m, &l, &nsmp, r.data(), &ldr, a.data(), &n, c.data(), &l, b.data(), &n,
            dd.data(), &l, q.data(), &n, ry.data(), &l, s.data(), &n, k.data(), &n, &tol2, iwork.data(), dwork.data(),
            &ldwork, bwork.data(), &iwarn, &info, 1, 1, 1);
    if (info != 0) state.SkipWithError("IB01BD failed");
    benchmark::DoNotOptimize(a.data());
  }
}
BENCHMARK_CAPTURE(BM_SlicotMoesp, ABCD, false)->Arg(2000)->Arg(20000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SlicotMoesp, ABCDK, true)->Arg(2000)->Arg(20000)->Unit(benchmark::kMillisecond);
#endif

}  // namespace

int main(int argc, char** argv) {
  Eigen::setNbThreads(1);  // single-threaded, as the issue asks (Eigen would use OpenMP otherwise)
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
