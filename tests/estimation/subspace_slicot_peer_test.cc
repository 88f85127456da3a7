// Agreement with SLICOT's MOESP (IB01AD METH='M' + IB01BD) on the committed data sets of
// tests/fixtures/subspace (see its README for the peer program and the exact commands).
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "estimation/subspace/model_invariants.h"
#include "estimation/subspace/subspace_identification.h"
#include "test_paths.h"

namespace vodoe::estimation {
namespace {

constexpr double kExactTolerance = 1e-8;       // noise-free data: both are exact
constexpr double kSameProjectionTolerance = 1e-9;  // noisy data, same projection (SVD of R32)
// Noisy data: SLICOT estimates B, D from the R factor, vodoe by the output-error regression of
// eq. 3.22; both are consistent, so they differ by estimation noise only (here about 3e-3).
constexpr double kMarkovNoisyTolerance = 1e-2;
constexpr int kMarkovCount = 25;

const std::string kDir = vodoe::testing::FixturePath("subspace/");

Eigen::MatrixXd ReadCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::string line;
  std::getline(in, line);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::stringstream ss(line);
    std::string field;
    std::vector<double> row;
    while (std::getline(ss, field, ',')) row.push_back(std::stod(field));
    rows.push_back(row);
  }
  Eigen::MatrixXd m(rows.size(), rows.front().size());
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t j = 0; j < rows[i].size(); ++j) m(i, j) = rows[i][j];
  return m;
}

struct PeerResult {
  Eigen::VectorXd sv;
  Eigen::VectorXcd eig;
  std::vector<Eigen::MatrixXd> markov;
};

PeerResult ReadPeer(const std::string& path, int l, int m) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  PeerResult p;
  std::vector<double> sv;
  std::vector<std::complex<double>> eig;
  std::string line;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string key;
    ss >> key;
    if (key == "sv") {
      double v;
      while (ss >> v) sv.push_back(v);
    } else if (key == "eig") {
      double re, im;
      ss >> re >> im;
      eig.emplace_back(re, im);
    } else if (key == "markov") {
      int k, i, j;
      double v;
      ss >> k >> i >> j >> v;
      while (static_cast<int>(p.markov.size()) <= k) p.markov.push_back(Eigen::MatrixXd::Zero(l, m));
      p.markov[k](i, j) = v;
    }
  }
  p.sv = Eigen::Map<Eigen::VectorXd>(sv.data(), static_cast<Eigen::Index>(sv.size()));
  p.eig = Eigen::Map<Eigen::VectorXcd>(eig.data(), static_cast<Eigen::Index>(eig.size()));
  return p;
}

struct Case {
  const char* name;
  int m, l, nobr, n;
  bool noisy;
};

double EigError(const Eigen::VectorXcd& mine, const Eigen::VectorXcd& peer) {
  double worst = 0.0;
  for (Eigen::Index i = 0; i < mine.size(); ++i) worst = std::max(worst, std::abs(mine[i] - peer[i]) / std::abs(peer[i]));
  return worst;
}

double MarkovError(const std::vector<Eigen::MatrixXd>& mine, const std::vector<Eigen::MatrixXd>& peer) {
  double worst = 0.0, scale = 0.0;
  for (std::size_t k = 0; k < peer.size(); ++k) {
    worst = std::max(worst, (mine[k] - peer[k]).norm());
    scale = std::max(scale, peer[k].norm());
  }
  return worst / scale;
}

class SlicotPeer : public ::testing::TestWithParam<Case> {};

TEST_P(SlicotPeer, EigenvaluesAndMarkovParametersAgreeWithSlicotMoesp) {
  const Case c = GetParam();
  const Eigen::MatrixXd data = ReadCsv(kDir + c.name + ".csv");
  const PeerResult peer = ReadPeer(kDir + c.name + ".slicot.txt", c.l, c.m);
  ASSERT_EQ(peer.eig.size(), c.n);
  ASSERT_EQ(static_cast<int>(peer.markov.size()), kMarkovCount);
  for (const PoMoespWeighting w : {PoMoespWeighting::kR32, PoMoespWeighting::kInstrumentProduct}) {
    SubspaceOptions opt;
    opt.block_rows = c.nobr;
    opt.order = c.n;
    opt.weighting = w;
    const SubspaceResult r = IdentifySubspace(data.leftCols(c.m), data.rightCols(c.l), opt);
    const double eig_err = EigError(SortedEigenvalues(r.model.A), peer.eig);
    const double markov_err = MarkovError(MarkovParameters(r.model, kMarkovCount), peer.markov);
    if (!c.noisy) {
      EXPECT_LT(eig_err, kExactTolerance);
      EXPECT_LT(markov_err, kExactTolerance);
    } else if (w == PoMoespWeighting::kR32) {
      // The same projection as SLICOT: singular values and A agree to rounding.
      EXPECT_LT(eig_err, kSameProjectionTolerance);
      EXPECT_LT(((r.singular_values - peer.sv).cwiseAbs().array() / peer.sv.array()).head(c.n).maxCoeff(),
                kSameProjectionTolerance);
      EXPECT_LT(markov_err, kMarkovNoisyTolerance);
    } else {
      // The thesis' weighting (eq. 3.29) projects differently: statistically close only.
      EXPECT_LT(eig_err, 0.05);
      EXPECT_LT(markov_err, 2 * kMarkovNoisyTolerance);
    }
  }
}

TEST_P(SlicotPeer, AutomaticOrderAgreesWithSlicotsLargestGap) {
  const Case c = GetParam();
  const Eigen::MatrixXd data = ReadCsv(kDir + c.name + ".csv");
  SubspaceOptions opt;
  opt.block_rows = c.nobr;
  opt.weighting = PoMoespWeighting::kR32;
  const SubspaceResult r = IdentifySubspace(data.leftCols(c.m), data.rightCols(c.l), opt);
  EXPECT_EQ(r.order, c.n);
}

INSTANTIATE_TEST_SUITE_P(Fixtures, SlicotPeer,
                         ::testing::Values(Case{"det_3x3_n3", 3, 3, 10, 3, false}, Case{"det_2x2_n4", 2, 2, 8, 4, false},
                                           Case{"noisy_3x3_n3", 3, 3, 10, 3, true}),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace vodoe::estimation
