// A program that uses vodoe as an installed C++ library (find_package(vodoe), vodoe::vodoe), the
// way a user validates identification code against known truth:
//   1. a known innovation-form model x(t+1) = A x + B u + K e, y = C x + e (2 states, 1 input,
//      1 output) is simulated on replicates whose input and innovations come from vodoe's
//      counter-based random streams (vodoe::sim::RandomStream);
//   2. each replicate is identified by PO-MOESP (vodoe::estimation::IdentifySubspace, the
//      identification under test — a user's own method takes its place) and scored with vodoe's
//      basis-free comparison (CompareInnovationModels: |eig A|, relative H2 errors of the input
//      and noise channels, frequency-response error), the replicates summarised as `vodoe export
//      --table bias` summarises them (vodoe::doe::SummarizeErrors);
//   3. one short thesis flight on the Bullet quadrotor (vodoe::sim::SimulateFlight) is written to
//      an HDF5 flight file (vodoe::results::WriteFlightFile) and its VO error read back.
// It exits 1 with one line saying what was wrong when the identification is off (mean relative
// H2 error of the input channel above kMaxMeanRelH2Error), the flight does not complete or the
// file does not read back.
//
//   vodoe_consumer OUT_DIR    # writes OUT_DIR/flight.h5
#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "doe/identification_bias.h"
#include "estimation/subspace/model_comparison.h"
#include "estimation/subspace/subspace_identification.h"
#include "results/flight_file.h"
#include "sim/flight_simulator.h"
#include <vodoe/sim/random_stream.h>  // the <vodoe/…> spelling of the same include folders

// The definitions that vodoe's targets carry: without them a consumer's Eigen or Bullet code
// would differ from the one compiled into the libraries.
#ifndef BT_USE_DOUBLE_PRECISION
#error "vodoe::sim should define BT_USE_DOUBLE_PRECISION (Bullet in double precision)"
#endif
#ifndef EIGEN_DONT_PARALLELIZE
#error "vodoe's targets should define EIGEN_DONT_PARALLELIZE"
#endif

namespace {

constexpr int kReplicates = 8;
constexpr int kSamples = 4000;
constexpr double kInnovationSd = 0.2;       // Σe = 0.04
constexpr double kMaxMeanRelH2Error = 0.02;  // PO-MOESP on 4 000 samples: 0.0045 (deterministic streams)

vodoe::estimation::InnovationForm TrueModel() {
  Eigen::MatrixXd a(2, 2), b(2, 1), c(1, 2), k(2, 1), sigma(1, 1);
  a << 0.9, 0.1, 0.0, 0.5;  // poles 0.9 and 0.5
  b << 1.0, 0.5;
  c << 1.0, 1.0;
  k << 0.3, 0.1;            // A − K C has poles 0.67 and 0.33: the model is its own minimum-phase form
  sigma << kInnovationSd * kInnovationSd;
  return vodoe::estimation::MakeInnovationForm(a, b, c, k, sigma);
}

// Input u ~ N(0, 1) and innovations e ~ N(0, Σe) from two streams of one replicate.
void SimulateReplicate(const vodoe::estimation::InnovationForm& truth, std::uint32_t replicate, Eigen::MatrixXd& u,
                       Eigen::MatrixXd& y) {
  using vodoe::sim::RandomStream;
  using vodoe::sim::StreamId;
  RandomStream input({.seed = 23, .replicate = replicate, .stream = StreamId::kUser});
  RandomStream innovation({.seed = 23, .replicate = replicate, .stream = StreamId::kUser, .substream = 1});
  const auto& m = truth.model;
  u.resize(kSamples, 1);
  y.resize(kSamples, 1);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(m.Order());
  for (int t = 0; t < kSamples; ++t) {
    u(t, 0) = input.Normal();
    const double e = kInnovationSd * innovation.Normal();
    y(t, 0) = (m.C * x)(0) + e;
    x = m.A * x + m.B * u(t, 0) + truth.K * e;
  }
}

int IdentifyAndScore() {
  const vodoe::estimation::InnovationForm truth = TrueModel();
  vodoe::estimation::SubspaceOptions options;  // PO-MOESP, 10 block rows
  options.order = 2;
  options.feedthrough = false;
  std::vector<double> largest_pole, largest_pole_truth, rel_h2_errors;
  for (int r = 0; r < kReplicates; ++r) {
    Eigen::MatrixXd u, y;
    SimulateReplicate(truth, static_cast<std::uint32_t>(r), u, y);
    const vodoe::estimation::SubspaceResult id = vodoe::estimation::IdentifySubspace(u, y, options);
    const vodoe::estimation::ModelComparison score = vodoe::estimation::CompareInnovationModels(
        vodoe::estimation::MakeInnovationForm(id.model.A, id.model.B, id.model.C, id.K, id.innovation_cov), truth);
    std::printf("replicate %d: |eig A| = %.4f %.4f (true %.4f %.4f), rel_h2_error = %.4f, "
                "rel_h2_noise_error = %.4f, rel_freq_error = %.4f\n",
                r, score.eig_abs(0), score.eig_abs(1), score.eig_abs_true(0), score.eig_abs_true(1),
                score.rel_h2_error, score.rel_h2_noise_error, score.rel_freq_error);
    largest_pole.push_back(score.eig_abs(0));
    largest_pole_truth.push_back(score.eig_abs_true(0));
    rel_h2_errors.push_back(score.rel_h2_error);
  }
  const vodoe::doe::BiasRow pole = vodoe::doe::SummarizeErrors(largest_pole, largest_pole_truth);
  const vodoe::doe::BiasRow h2 = vodoe::doe::SummarizeErrors(rel_h2_errors, std::vector<double>(kReplicates, 0.0));
  std::printf("eig_abs_1: truth %.4f, mean %.4f, bias %+.4f, rmse %.4f over n = %d\n", pole.truth, pole.mean,
              pole.bias, pole.rmse, pole.n);
  std::printf("rel_h2_error: mean %.4f, rmse %.4f over n = %d\n", h2.mean, h2.rmse, h2.n);
  if (!(h2.mean <= kMaxMeanRelH2Error)) {
    std::fprintf(stderr, "vodoe_consumer: the mean relative H2 error of PO-MOESP is %.4f, above %.2f\n", h2.mean,
                 kMaxMeanRelH2Error);
    return 1;
  }
  return 0;
}

int FlyAndStore(const std::filesystem::path& out_dir) {
  vodoe::sim::FlightOptions options;
  options.trajectory.laps = 1;
  options.trajectory.hover_time = 1.0;
  vodoe::sim::FlightSpec spec;
  spec.tav = 0.6;
  spec.key = {.seed = 23};
  spec.error.noise[0] = {.N = 2e-4, .K = 1e-3};
  spec.error.noise[1] = {.N = 2e-4, .K = 1e-3};
  spec.error.noise[2] = {.N = 1e-4};
  const vodoe::sim::FlightRecord flight = vodoe::sim::SimulateFlight(spec, options);
  if (flight.status != vodoe::sim::FlightStatus::kCompleted) {
    std::fprintf(stderr, "vodoe_consumer: the flight ended with '%s': %s\n", vodoe::sim::FlightStatusName(flight.status),
                 flight.status_message.c_str());
    return 1;
  }
  const std::string path = (out_dir / "flight.h5").string();
  vodoe::results::WriteFlightFile(path, {flight},
                                  {.scenario_name = "consumer", .run = 1, .campaigns = {0},
                                   .mocap_rate_hz = options.mocap.rate, .vo_rate_hz = options.vo.rate});
  const vodoe::results::Hdf5Dataset error =
      vodoe::results::ReadHdf5Dataset(path, "/" + vodoe::results::FlightGroupName(0) + "/vo/error");
  const auto samples = static_cast<unsigned long long>(flight.vo_error.rows());
  if (error.dims != std::vector<unsigned long long>{samples, 3} || error.values.empty() ||
      error.values[0] != flight.vo_error(0, 0)) {
    std::fprintf(stderr, "vodoe_consumer: %s does not hold the flight's %llu x 3 VO error\n", path.c_str(), samples);
    return 1;
  }
  std::printf("flight: %s, %.1f s, tracking rms %.3f m, %llu VO samples; %s read back (vo/error %llu x %llu)\n",
              vodoe::sim::FlightStatusName(flight.status), flight.duration, flight.tracking_rms, samples,
              path.c_str(), error.dims[0], error.dims[1]);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: vodoe_consumer OUT_DIR\n");
    return 2;
  }
  try {
    std::printf("vodoe %s as a library: PO-MOESP on %d replicates of a known 2-state innovation model "
                "(%d samples each)\n",
                VODOE_FOUND_VERSION, kReplicates, kSamples);
    if (IdentifyAndScore() != 0) return 1;
    if (FlyAndStore(argv[1]) != 0) return 1;
    std::printf("vodoe_consumer: ok\n");
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vodoe_consumer: %s\n", e.what());
    return 1;
  }
}
