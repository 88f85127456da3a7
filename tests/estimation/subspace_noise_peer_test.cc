// The noise model of IdentifySubspace (K, Σe, the predictor's x̂(0)) against two peers that share
// no code with vodoe, on flights of the state-space-only thesis scenario (issue 20, "Checked
// by"): tests/fixtures/ident_noise/ holds four flights of `vodoe simulate` with the generator's
// truth, what tests/peers/pomoesp_pe_peer.py (numpy: PO-MOESP + prediction-error K, x̂(0)) and
// tests/peers/slicot_noise_model.cc (SLICOT IB01AD/IB01BD, METH = 'M', JOBCK = 'K') make of them,
// and the exact commands (its README).
//
// Each flight is identified as the thesis does (u = VO position, y = VO error, order 3, 10 block
// rows, no feedthrough, default options otherwise) and compared with
//  - the numpy peer: Σe, the singular values, the noise channel's relative H2 error against the
//    minimum-phase truth (MinimumPhaseInnovationForm of the generator's model, scored for both by
//    CompareInnovationModels; vodoe's minimum-phase form and score are themselves checked against
//    the peer's own, computed by Riccati iteration and Lyapunov equations in scipy), and the
//    steady-state predictor's E_abs (thesis eq. 3.70, per axis);
//  - SLICOT: IB01BD's gain K with the identified A, C gives a one-step predictor whose residual
//    covariance on the flight (B of IB01CD, D = 0, x̂(0) by least squares) must not have a smaller
//    determinant than vodoe's Σe (vodoe minimises it with A, B, C fixed, and its A, C are
//    SLICOT's to rounding). IB01BD's own Σe = C P Cᵀ + Ry is printed, not asserted: on these
//    flights it is 2–5 times below the generator's innovation variance and below the residual
//    variance of any predictor of the data (see the README), so it is no reference for Σe.
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "estimation/subspace/kalman_predictor.h"
#include "estimation/subspace/minimum_phase_form.h"
#include "estimation/subspace/model_comparison.h"
#include "estimation/subspace/subspace_identification.h"
#include "test_paths.h"

namespace vodoe::estimation {
namespace {

// The peer fits the same criterion from the same A, B, C (the same projection): Σe agrees to the
// optimisers' precision (measured ≤ 3e-6 relative). The first three singular values agree to
// ≤ 2.5e-7 relative (measured): vodoe's default RQ route is the Cholesky factor of the data's
// correlation matrix, which squares the condition number of data with inputs in metres and
// outputs in millimetres; the peer takes the QR of the Hankel matrices.
constexpr double kSamePredictionErrorTolerance = 1e-4;
constexpr double kSameProjectionTolerance = 1e-6;
// The brief's tolerance on the figures that summarise the noise model: the noise channel's
// relative H2 error and the predictor's mean and sd of |y − ŷ| within 10 % of the peer's.
constexpr double kPeerScoreTolerance = 0.10;
// The invariant: Σe is the covariance of the returned predictor's own residuals.
constexpr double kInvariantTolerance = 0.05;
// vodoe's minimum-phase form and H2 scores against the peer's independent computation of the same.
constexpr double kSameComputationTolerance = 1e-6;

const char* const kFlights[] = {"run1_rep1", "run4_rep1", "run6_rep1", "run7_rep1"};

struct Flight {
  Eigen::MatrixXd u, y;
};

Flight ReadFlight(const std::string& path) {
  std::ifstream in = vodoe::testing::OpenForReading(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  {
    std::stringstream ss(line);
    std::string f;
    while (std::getline(ss, f, ',')) header.push_back(f);
  }
  const std::vector<std::string> want = {"vo_x", "vo_y", "vo_z", "err_x", "err_y", "err_z"};
  std::vector<std::size_t> idx;
  for (const std::string& w : want) {
    const auto it = std::find(header.begin(), header.end(), w);
    if (it == header.end()) throw std::runtime_error(path + ": no column " + w);
    idx.push_back(static_cast<std::size_t>(it - header.begin()));
  }
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::stringstream ss(line);
    std::string f;
    std::vector<double> all;
    while (std::getline(ss, f, ',')) all.push_back(std::stod(f));
    std::vector<double> row;
    for (std::size_t i : idx) row.push_back(all.at(i));
    rows.push_back(row);
  }
  Flight fl{Eigen::MatrixXd(rows.size(), 3), Eigen::MatrixXd(rows.size(), 3)};
  for (std::size_t t = 0; t < rows.size(); ++t)
    for (int j = 0; j < 3; ++j) {
      fl.u(static_cast<Eigen::Index>(t), j) = rows[t][j];
      fl.y(static_cast<Eigen::Index>(t), j) = rows[t][3 + j];
    }
  return fl;
}

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in = vodoe::testing::OpenForReading(path);
  return nlohmann::json::parse(in);
}

Eigen::MatrixXd Matrix(const nlohmann::json& rows) {
  Eigen::MatrixXd m(rows.size(), rows.at(0).size());
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t j = 0; j < rows[i].size(); ++j) m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = rows[i][j];
  return m;
}

Eigen::VectorXd Vector(const nlohmann::json& v) {
  Eigen::VectorXd out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) out[static_cast<Eigen::Index>(i)] = v[i];
  return out;
}

// The "NAME i j value" lines of the SLICOT peer's output, as matrices.
std::map<std::string, Eigen::MatrixXd> ReadSlicot(const std::string& path) {
  std::ifstream in = vodoe::testing::OpenForReading(path);
  std::map<std::string, std::vector<std::tuple<int, int, double>>> entries;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream ss(line);
    std::string name;
    int i, j;
    double v;
    if (ss >> name >> i >> j >> v && ss.eof()) entries[name].emplace_back(i, j, v);
  }
  std::map<std::string, Eigen::MatrixXd> out;
  for (const auto& [name, list] : entries) {
    int r = 0, c = 0;
    for (const auto& [i, j, v] : list) r = std::max(r, i + 1), c = std::max(c, j + 1);
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(r, c);
    for (const auto& [i, j, v] : list) m(i, j) = v;
    out[name] = m;
  }
  return out;
}

double RelDiff(double mine, double peer) { return std::abs(mine - peer) / std::abs(peer); }

struct Case {
  std::string name;
  Flight flight;
  SubspaceResult ident;
  InnovationForm truth_mp;
  nlohmann::json peer;
  std::map<std::string, Eigen::MatrixXd> slicot;
};

Case Load(const std::string& name) {
  const std::string base = "ident_noise/" + name;
  Case c{name, ReadFlight(vodoe::testing::Fixture(base + ".csv")), {}, {}, ReadJson(vodoe::testing::Fixture(base + ".pomoesp_pe.json")),
         ReadSlicot(vodoe::testing::Fixture(base + ".slicot.txt"))};
  SubspaceOptions opt;
  opt.order = 3;
  opt.block_rows = 10;
  opt.feedthrough = false;
  c.ident = IdentifySubspace(c.flight.u, c.flight.y, opt);
  const nlohmann::json truth = ReadJson(vodoe::testing::Fixture(base + ".truth.json"));
  const nlohmann::json& ss = truth.at("replicates").at(0).at("state_space");
  const nlohmann::json& seen = ss.at("seen_from").at("vo_position");
  c.truth_mp = MinimumPhaseInnovationForm(MakeInnovationForm(Matrix(seen.at("A")), Matrix(seen.at("B")), Matrix(seen.at("C")),
                                                             Matrix(seen.at("K")), Matrix(ss.at("innovation_covariance"))));
  return c;
}

InnovationForm PeerModel(const nlohmann::json& p) {
  return MakeInnovationForm(Matrix(p.at("A")), Matrix(p.at("B")), Matrix(p.at("C")), Matrix(p.at("K")),
                            Matrix(p.at("innovation_cov")));
}

class NoisePeer : public ::testing::TestWithParam<const char*> {};

TEST_P(NoisePeer, InnovationCovarianceIsThePredictorsResidualCovarianceAndTheNumpyPeers) {
  const Case c = Load(GetParam());
  ASSERT_TRUE(c.ident.noise_model_available) << c.ident.noise_model_note;
  const Eigen::MatrixXd peer_sigma = Matrix(c.peer.at("innovation_cov"));
  const Eigen::VectorXd peer_sv = Vector(c.peer.at("singular_values"));
  for (int i = 0; i < 3; ++i) {
    std::printf("%s Σe[%d]: vodoe %.6e  numpy peer %.6e  SLICOT IB01BD %.6e  SLICOT predictor %.6e  ratio(vodoe/IB01BD) %.3f\n",
                c.name.c_str(), i, c.ident.innovation_cov(i, i), peer_sigma(i, i), c.slicot.at("innovation_cov")(i, i),
                c.slicot.at("residual_cov")(i, i), c.ident.innovation_cov(i, i) / c.slicot.at("innovation_cov")(i, i));
    EXPECT_LT(RelDiff(c.ident.innovation_cov(i, i), peer_sigma(i, i)), kSamePredictionErrorTolerance) << "output " << i;
    EXPECT_NEAR(c.ident.innovation_cov_ratio[i], 1.0, kInvariantTolerance) << "output " << i;
  }
  for (Eigen::Index i = 0; i < 3; ++i)
    EXPECT_LT(RelDiff(c.ident.singular_values[i], peer_sv[i]), kSameProjectionTolerance) << "singular value " << i;
}

TEST_P(NoisePeer, InnovationCovarianceIsNoWorseThanSlicotsKalmanGainOnTheSameData) {
  const Case c = Load(GetParam());
  ASSERT_TRUE(c.ident.noise_model_available) << c.ident.noise_model_note;
  const double det_vodoe = c.ident.innovation_cov.determinant();
  const double det_slicot = c.slicot.at("residual_cov").determinant();
  std::printf("%s det Σe: vodoe %.6e, residuals of SLICOT's predictor %.6e (ratio %.4f); det of IB01BD's C P Cᵀ + Ry %.6e\n",
              c.name.c_str(), det_vodoe, det_slicot, det_vodoe / det_slicot, c.slicot.at("innovation_cov").determinant());
  EXPECT_LE(det_vodoe, det_slicot * (1.0 + 1e-9));
}

TEST_P(NoisePeer, NoiseChannelErrorAgainstTheMinimumPhaseTruthIsThePeers) {
  const Case c = Load(GetParam());
  ASSERT_TRUE(c.ident.noise_model_available) << c.ident.noise_model_note;
  const nlohmann::json& pt = c.peer.at("truth");
  // vodoe's minimum-phase form of the truth (Newton) against the peer's (Riccati iteration).
  const Eigen::MatrixXd peer_kmp = Matrix(pt.at("minimum_phase").at("K"));
  const Eigen::MatrixXd peer_smp = Matrix(pt.at("minimum_phase").at("innovation_cov"));
  EXPECT_LT((c.truth_mp.K - peer_kmp).norm() / peer_kmp.norm(), kSameComputationTolerance);
  EXPECT_LT((c.truth_mp.innovation_cov - peer_smp).norm() / peer_smp.norm(), kSameComputationTolerance);

  InnovationForm mine{c.ident.model, c.ident.K, c.ident.innovation_cov};
  const ModelComparison ours = CompareInnovationModels(mine, c.truth_mp);
  const ModelComparison peers = CompareInnovationModels(PeerModel(c.peer), c.truth_mp);
  const double peer_own = pt.at("rel_h2_noise_error_minimum_phase");
  std::printf("%s noise-channel rel H2 vs minimum-phase truth: vodoe %.5f  numpy peer %.5f (peer's own scipy score %.5f); "
              "input channel: vodoe %.5f  peer %.5f\n",
              c.name.c_str(), ours.rel_h2_noise_error, peers.rel_h2_noise_error, peer_own, ours.rel_h2_error,
              peers.rel_h2_error);
  ASSERT_TRUE(std::isfinite(ours.rel_h2_noise_error));
  EXPECT_LT(RelDiff(peers.rel_h2_noise_error, peer_own), kSameComputationTolerance);
  EXPECT_LT(RelDiff(ours.rel_h2_noise_error, peers.rel_h2_noise_error), kPeerScoreTolerance);
}

TEST_P(NoisePeer, PredictorAbsoluteErrorIsThePeers) {
  const Case c = Load(GetParam());
  ASSERT_TRUE(c.ident.noise_model_available) << c.ident.noise_model_note;
  const PredictorSystem p = CompletePredictor(c.ident.model, c.ident.K);
  const Eigen::MatrixXd y_hat = PredictOneStep(p, c.flight.u, c.flight.y, c.ident.predictor_x0);
  const nlohmann::json& pe = c.peer.at("predictor_e_abs");
  const nlohmann::json& te = c.peer.at("truth").at("true_predictor_e_abs");
  for (int k = 0; k < 3; ++k) {
    const AbsoluteErrorStats st = AbsoluteErrorStatistics(c.flight.y.col(k), y_hat.col(k));
    const double peer_mean = pe.at("mean_abs")[k], peer_sd = pe.at("sd_abs")[k];
    std::printf("%s E_abs axis %d: mean vodoe %.4f mm  peer %.4f mm  true predictor %.4f mm; sd vodoe %.4f  peer %.4f mm\n",
                c.name.c_str(), k, 1e3 * st.mean, 1e3 * peer_mean, 1e3 * static_cast<double>(te.at("mean_abs")[k]),
                1e3 * st.sd, 1e3 * peer_sd);
    EXPECT_LT(RelDiff(st.mean, peer_mean), kPeerScoreTolerance) << "axis " << k;
    EXPECT_LT(RelDiff(st.sd, peer_sd), kPeerScoreTolerance) << "axis " << k;
  }
}

INSTANTIATE_TEST_SUITE_P(ThesisStateSpaceFlights, NoisePeer, ::testing::ValuesIn(kFlights),
                         [](const auto& info) { return std::string(info.param); });

}  // namespace
}  // namespace vodoe::estimation
