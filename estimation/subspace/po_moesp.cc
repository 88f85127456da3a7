#include "estimation/subspace/po_moesp.h"

#include <sstream>
#include <stdexcept>

#include <Eigen/QR>
#include <Eigen/SVD>

#include "estimation/subspace/block_hankel.h"

namespace vodoe::estimation {

Eigen::Index PoMoespMinimumSamples(Eigen::Index block_rows, Eigen::Index m, Eigen::Index l) {
  return 2 * block_rows * (m + l + 1) - 1;
}

ColumnSpaceEstimate PoMoespColumnSpace(const Eigen::MatrixXd& u, const Eigen::MatrixXd& y, Eigen::Index block_rows,
                                       PoMoespWeighting weighting, const DataRqOptions& rq_options) {
  const Eigen::Index s = block_rows;
  const Eigen::Index m = u.cols();
  const Eigen::Index l = y.cols();
  const Eigen::Index n_min = PoMoespMinimumSamples(s, m, l);
  if (s < 2 || u.rows() < n_min) {
    std::ostringstream msg;
    msg << "PO-MOESP: " << u.rows() << " samples are too few for " << s << " block rows with " << m
        << " inputs and " << l << " outputs; at least " << n_min
        << " samples (2 s (m + l + 1) - 1) and s >= 2 are needed";
    throw std::invalid_argument(msg.str());
  }
  ColumnSpaceEstimate cs;
  cs.block_rows = s;
  cs.columns = u.rows() - 2 * s + 1;
  // eq. 3.28: [U_f; Z; Y_f] with Z = [U_p; Y_p] (eq. 3.25-3.26: past data as instruments).
  cs.rq = StackedDataRq(u, y,
                        {{RowBlock::kInput, s, s},
                         {RowBlock::kInput, 0, s},
                         {RowBlock::kOutput, 0, s},
                         {RowBlock::kOutput, s, s}},
                        2 * s, cs.columns, rq_options);
  const Eigen::Index z_rows = s * (m + l);
  const auto r32 = cs.rq.L.block(s * m + z_rows, s * m, s * l, z_rows);
  Eigen::MatrixXd projected;
  if (weighting == PoMoespWeighting::kInstrumentProduct) {
    const auto r22 = cs.rq.L.block(s * m, s * m, z_rows, z_rows);
    projected = r32 * r22.transpose();  // eq. 3.29: Y_f Pi Z^T = R32 R22^T
  } else {
    projected = r32;
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(projected, Eigen::ComputeFullU);  // eq. 3.30
  cs.left_vectors = svd.matrixU();
  cs.singular_values = Eigen::VectorXd::Zero(s * l);
  cs.singular_values.head(svd.singularValues().size()) = svd.singularValues();
  return cs;
}

namespace {

// Where lag k (0 <= k < 2s) of the inputs or outputs starts among the rows of the stacked
// PO-MOESP matrix [U_f; U_p; Y_p; Y_f] of eq. 3.28 (U_f, Y_f: lags s..2s-1; U_p, Y_p: 0..s-1).
struct StackedRows {
  Eigen::Index s, m, l;
  Eigen::Index Input(Eigen::Index lag) const { return lag >= s ? (lag - s) * m : s * m + lag * m; }
  Eigen::Index Output(Eigen::Index lag) const { return lag < s ? 2 * s * m + lag * l : 2 * s * m + s * l + (lag - s) * l; }
};

// R22 is inverted by a triangular solve when every relative pivot of the rows of Z is above
// this (the solve then loses at most ~eps / 1e-8 relative); below it the data are (nearly)
// noise-free and the pseudo-inverse is used.
constexpr double kTriangularSolvePivot = 1e-8;

}  // namespace

Eigen::MatrixXd PoMoespStateMap(const ColumnSpaceEstimate& cs, Eigen::Index inputs, const Eigen::MatrixXd& gamma) {
  const Eigen::Index s = cs.block_rows;
  const Eigen::Index m = inputs;
  const Eigen::Index l = gamma.rows() / s;
  const Eigen::Index z_rows = s * (m + l);
  const auto r22 = cs.rq.L.block(s * m, s * m, z_rows, z_rows);
  const auto r32 = cs.rq.L.block(s * m + z_rows, s * m, s * l, z_rows);
  // T = Gamma^+ R32 R22^+, formed from the left: n rows throughout.
  Eigen::MatrixXd map = Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd>(gamma).pseudoInverse() * r32;
  if (cs.rq.relative_pivot.segment(s * m, z_rows).minCoeff() > kTriangularSolvePivot) {
    r22.triangularView<Eigen::Lower>().solveInPlace<Eigen::OnTheRight>(map);
    return map;
  }
  return map * Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd>(r22).pseudoInverse();
}

Eigen::MatrixXd PoMoespStateSequence(const Eigen::MatrixXd& u, const Eigen::MatrixXd& y,
                                     const ColumnSpaceEstimate& cs, const Eigen::MatrixXd& gamma) {
  const Eigen::Index s = cs.block_rows;
  const Eigen::Index m = u.cols();
  const Eigen::Index l = y.cols();
  const Eigen::Index j = cs.columns;
  const Eigen::MatrixXd map = PoMoespStateMap(cs, m, gamma);
  // X = T Z without forming Z: block row k of Z holds u(k..k+j-1), then y(k..k+j-1).
  Eigen::MatrixXd x = Eigen::MatrixXd::Zero(gamma.cols(), j);
  for (Eigen::Index k = 0; k < s; ++k) {
    x.noalias() += map.middleCols(k * m, m) * u.middleRows(k, j).transpose();
    x.noalias() += map.middleCols(s * m + k * l, l) * y.middleRows(k, j).transpose();
  }
  return x;
}

Eigen::MatrixXd PoMoespResidualFactor(const StateSpaceModel& model, const ColumnSpaceEstimate& cs,
                                      const Eigen::MatrixXd& state_map) {
  const Eigen::Index n = model.Order();
  const Eigen::Index m = model.Inputs();
  const Eigen::Index l = model.Outputs();
  const Eigen::Index s = cs.block_rows;
  const Eigen::Index p = cs.rq.L.rows();
  if (p != 2 * s * (m + l) || state_map.rows() != n || state_map.cols() != s * (m + l)) {
    std::ostringstream msg;
    msg << "PO-MOESP residuals: a model with " << m << " inputs, " << l << " outputs and order " << n
        << " does not fit an RQ factor of " << p << " rows and " << s << " block rows";
    throw std::invalid_argument(msg.str());
  }
  const StackedRows rows{s, m, l};
  Eigen::MatrixXd f = Eigen::MatrixXd::Zero(n + l, p);
  auto fw = f.topRows(n);
  auto fv = f.bottomRows(l);
  for (Eigen::Index k = 0; k < s; ++k) {
    const auto tu = state_map.middleCols(k * m, m);          // x(t) = sum_k Tu_k u(t-s+k) + Ty_k y(t-s+k)
    const auto ty = state_map.middleCols(s * m + k * l, l);
    fw.middleCols(rows.Input(k + 1), m) += tu;              // x(t+1): the same map one lag later
    fw.middleCols(rows.Output(k + 1), l) += ty;
    fw.middleCols(rows.Input(k), m).noalias() -= model.A * tu;
    fw.middleCols(rows.Output(k), l).noalias() -= model.A * ty;
    fv.middleCols(rows.Input(k), m).noalias() -= model.C * tu;
    fv.middleCols(rows.Output(k), l).noalias() -= model.C * ty;
  }
  fw.middleCols(rows.Input(s), m) -= model.B;               // u(t), y(t): lag s
  fv.middleCols(rows.Input(s), m) -= model.D;
  fv.middleCols(rows.Output(s), l) += Eigen::MatrixXd::Identity(l, l);
  return f * cs.rq.L.triangularView<Eigen::Lower>();
}

double PoMoespOutputEnergy(const ColumnSpaceEstimate& cs, Eigen::Index inputs, Eigen::Index outputs) {
  const StackedRows rows{cs.block_rows, inputs, outputs};
  return cs.rq.L.middleRows(rows.Output(cs.block_rows), outputs).squaredNorm();
}

}  // namespace vodoe::estimation
