#include "estimation/subspace/subspace_identification.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>
#include <stdexcept>

#include "estimation/subspace/innovation_model.h"
#include "estimation/subspace/moesp.h"
#include "estimation/subspace/order_selection.h"
#include "estimation/subspace/po_moesp.h"

namespace vodoe::estimation {

namespace {

void CheckFinite(const Eigen::MatrixXd& data, const char* what) {
  for (Eigen::Index c = 0; c < data.cols(); ++c) {
    for (Eigen::Index t = 0; t < data.rows(); ++t) {
      if (!std::isfinite(data(t, c))) {
        std::ostringstream msg;
        msg << "subspace identification: sample " << t << " of " << what << " " << c + 1 << " is " << data(t, c)
            << "; every sample must be finite";
        throw std::invalid_argument(msg.str());
      }
    }
  }
}

// K and Σe (SubspaceOptions::noise_route): the Riccati equation of the PO-MOESP state residuals
// (read off the RQ factor, no pass over the data), then, on the prediction-error route, the
// refinement from that gain (and others) with A, B, C, D fixed. A Riccati step that fails leaves
// the refinement its other starting gains; when nothing works the deterministic part stands.
void EstimateNoiseModel(const Eigen::MatrixXd& u, const Eigen::MatrixXd& y, const ColumnSpaceEstimate& po,
                        const SubspaceOptions& options, SubspaceResult& result) {
  const Eigen::Index m = u.cols();
  const Eigen::Index l = y.cols();
  const Eigen::Index s = options.block_rows;
  std::vector<Eigen::MatrixXd> starts;
  std::string riccati_failure;
  try {
    const Eigen::MatrixXd gamma = ExtendedObservability(result.model.A, result.model.C, s);
    const Eigen::MatrixXd state_map = PoMoespStateMap(po, m, gamma);
    const double mean_output_power = PoMoespOutputEnergy(po, m, l) / static_cast<double>(po.columns * l);
    const InnovationModel im = InnovationModelFromResidualFactor(
        result.model, PoMoespResidualFactor(result.model, po, state_map), po.columns, mean_output_power);
    if (im.deterministic) {
      result.deterministic = true;
      result.innovation_cov = im.innovation_cov;
      return;
    }
    result.K = im.K;
    result.innovation_cov = im.innovation_cov;
    starts.push_back(im.K);
  } catch (const std::exception& e) {
    riccati_failure = e.what();
  }
  if (options.noise_route == NoiseModelRoute::kRiccati) {
    if (!riccati_failure.empty()) {
      result.noise_model_available = false;
      result.noise_model_note = "K is unavailable: " + riccati_failure;
      result.K.setZero();
      result.innovation_cov.setZero();
    }
    return;
  }
  try {
    const PredictionErrorNoiseModel pe =
        FitNoiseModelByPredictionError(result.model, u, y, starts, result.x0, options.prediction_error);
    result.K = pe.K;
    result.innovation_cov = pe.innovation_cov;
    result.predictor_x0 = pe.x0;
    if (!riccati_failure.empty()) result.noise_model_note = "the Riccati step failed (" + riccati_failure + "); K fitted by prediction error alone";
  } catch (const std::exception& e) {
    result.noise_model_available = false;
    result.noise_model_note = "K is unavailable: " + std::string(e.what()) +
                              (riccati_failure.empty() ? "" : "; the Riccati step failed too: " + riccati_failure);
    result.K.setZero();
    result.innovation_cov.setZero();
  }
}

}  // namespace

void CheckNoiseModel(const Eigen::MatrixXd& u, const Eigen::MatrixXd& y, const SubspaceOptions& options,
                     SubspaceResult& result) {
  if (!result.noise_model_available) {
    result.noise_model_consistent = false;
    return;
  }
  if (result.deterministic) return;
  const Eigen::MatrixXd e = OneStepPredictionErrors(result.model, result.K, u, y, result.predictor_x0);
  const Eigen::VectorXd residual_power = e.colwise().squaredNorm().transpose() / static_cast<double>(e.rows());
  result.innovation_cov_ratio = result.innovation_cov.diagonal().cwiseQuotient(residual_power);
  result.noise_model_consistent =
      ((result.innovation_cov_ratio.array() - 1.0).abs() <= options.consistency_tolerance).all();
  const int lags = std::min<int>(options.residual_test_lags, static_cast<int>(e.rows() / 4));
  if (lags >= 1) result.residual_tests = TestResiduals(e, u, lags);
}

std::string ToString(SubspaceMethod method) {
  switch (method) {
    case SubspaceMethod::kMoesp: return "moesp";
    case SubspaceMethod::kPoMoesp: return "po-moesp";
    case SubspaceMethod::kIndirectPoMoesp: return "indirect-po-moesp";
  }
  return "po-moesp";
}

SubspaceMethod ParseSubspaceMethod(const std::string& text) {
  if (text == "moesp") return SubspaceMethod::kMoesp;
  if (text == "po-moesp") return SubspaceMethod::kPoMoesp;
  if (text == "indirect-po-moesp") return SubspaceMethod::kIndirectPoMoesp;
  throw std::invalid_argument("subspace method '" + text + "' is not known; use moesp, po-moesp or indirect-po-moesp");
}

Eigen::MatrixXd ExtendedObservability(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C, Eigen::Index block_rows) {
  const Eigen::Index l = C.rows();
  Eigen::MatrixXd gamma(block_rows * l, A.rows());
  Eigen::MatrixXd ca = C;
  for (Eigen::Index k = 0; k < block_rows; ++k) {
    gamma.middleRows(k * l, l) = ca;
    ca = ca * A;
  }
  return gamma;
}

SubspaceResult IdentifySubspace(const Eigen::MatrixXd& u, const Eigen::MatrixXd& y, const SubspaceOptions& options) {
  if (options.method == SubspaceMethod::kIndirectPoMoesp) {
    throw std::invalid_argument(
        "subspace identification: indirect-po-moesp identifies from the reference of the feedback loop; call "
        "IdentifyThroughReference with the reference signal");
  }
  if (u.rows() != y.rows()) {
    std::ostringstream msg;
    msg << "subspace identification: the inputs have " << u.rows() << " samples and the outputs " << y.rows()
        << "; they must have the same number";
    throw std::invalid_argument(msg.str());
  }
  if (u.cols() < 1 || y.cols() < 1) {
    throw std::invalid_argument("subspace identification: at least one input and one output are needed");
  }
  CheckFinite(u, "input");
  CheckFinite(y, "output");
  const Eigen::Index s = options.block_rows;
  const Eigen::Index m = u.cols();
  const Eigen::Index l = y.cols();
  if (s < 2) {
    std::ostringstream msg;
    msg << "subspace identification: " << s << " block rows are too few; at least 2 are needed";
    throw std::invalid_argument(msg.str());
  }
  if (options.order < 0 || options.order >= s) {
    std::ostringstream msg;
    msg << "subspace identification: order " << options.order << " is not below the " << s
        << " block rows; the order must satisfy 1 <= n < s (eq. 3.2 needs i > n), so raise the block rows";
    throw std::invalid_argument(msg.str());
  }
  // The noise model always uses the past-data instruments, so it needs PO-MOESP's sample count.
  const Eigen::Index needed = options.method == SubspaceMethod::kMoesp && !options.noise_model
                                  ? MoespMinimumSamples(s, m, l)
                                  : PoMoespMinimumSamples(s, m, l);
  if (u.rows() < needed) {
    std::ostringstream msg;
    msg << "subspace identification: " << u.rows() << " samples are too few for " << s << " block rows with " << m
        << " inputs and " << l << " outputs (" << ToString(options.method) << "); at least " << needed
        << " are needed, so lower the block rows or supply more data";
    throw std::invalid_argument(msg.str());
  }

  const bool need_po = options.method == SubspaceMethod::kPoMoesp || options.noise_model;
  ColumnSpaceEstimate po;
  if (need_po) po = PoMoespColumnSpace(u, y, s, options.weighting, options.rq);
  const ColumnSpaceEstimate cs =
      options.method == SubspaceMethod::kMoesp ? MoespColumnSpace(u, y, s, options.rq) : po;

  // Persistent excitation: the input block rows lead the stacked data, so their relative
  // pivots say whether they are linearly independent (eq. 3.11, 3.13).
  const Eigen::Index input_rows = options.method == SubspaceMethod::kMoesp ? s * m : 2 * s * m;
  const DataRq& rq_for_pe = options.method == SubspaceMethod::kMoesp ? cs.rq : po.rq;
  Eigen::Index worst = 0;
  const double worst_pivot = rq_for_pe.relative_pivot.head(input_rows).minCoeff(&worst);
  if (!(worst_pivot >= options.excitation_tolerance)) {
    // Row `worst` of the stacked input rows: PO-MOESP stacks U_f (lags s..2s-1) then U_p (lags
    // 0..s-1), MOESP only U (lags 0..s-1); m rows per lag.
    const Eigen::Index block = worst / m;
    const Eigen::Index lag = options.method == SubspaceMethod::kMoesp ? block : (block < s ? s + block : block - s);
    std::ostringstream msg;
    msg << "subspace identification: the input is not persistently exciting of order " << input_rows / m
        << ": input " << worst % m + 1 << " at lag " << lag
        << " of the input block-Hankel matrix depends linearly on the other input rows (relative pivot " << worst_pivot
        << " < " << options.excitation_tolerance
        << "); the inputs must be linearly independent and rich enough to excite the system (eq. 3.11)";
    throw std::invalid_argument(msg.str());
  }

  SubspaceResult result;
  result.singular_values = cs.singular_values;
  result.rq_route = cs.rq.route_used;
  if (options.order == 0) {
    result.order = SelectOrderLargestGap(cs.singular_values, std::min<Eigen::Index>(s - 1, cs.singular_values.size() - 1));
    result.order_automatic = true;
  } else {
    result.order = options.order;
  }
  const Eigen::Index n = result.order;
  const AcEstimate ac = EstimateAc(cs.Observability(n), l, options.shift_solver);
  const BdEstimate bd = EstimateBdx0(ac.A, ac.C, u, y, {.feedthrough = options.feedthrough,
                                                         .initial_state = options.initial_state});
  result.model = {.A = ac.A, .B = bd.B, .C = ac.C, .D = bd.D};
  result.x0 = bd.x0;
  result.K = Eigen::MatrixXd::Zero(n, l);
  result.innovation_cov = Eigen::MatrixXd::Zero(l, l);
  result.predictor_x0 = result.x0;
  result.innovation_cov_ratio = Eigen::VectorXd::Constant(l, std::numeric_limits<double>::quiet_NaN());
  result.noise_route = options.noise_route;
  if (options.noise_model) {
    EstimateNoiseModel(u, y, po, options, result);
    CheckNoiseModel(u, y, options, result);
  }
  return result;
}

SubspaceResult IdentifyThroughReference(const Eigen::MatrixXd& r, const Eigen::MatrixXd& y, const Eigen::MatrixXd& F,
                                        const SubspaceOptions& options) {
  if (options.feedthrough) {
    throw std::invalid_argument(
        "indirect closed-loop identification: the loop u = r + F y with a feedthrough D would be algebraic; "
        "identify with D = 0 (--no-feedthrough, ident.feedthrough: false)");
  }
  if (F.rows() != r.cols() || F.cols() != y.cols()) {
    std::ostringstream msg;
    msg << "indirect closed-loop identification: the feedback F is " << F.rows() << " x " << F.cols() << "; it must be "
        << r.cols() << " x " << y.cols() << " (inputs x outputs)";
    throw std::invalid_argument(msg.str());
  }
  SubspaceOptions open_loop = options;
  open_loop.method = SubspaceMethod::kPoMoesp;
  open_loop.residual_test_lags = 0;  // tested below, against u, not r
  SubspaceResult result = IdentifySubspace(r, y, open_loop);
  // Seen from u = r + F y: A = A' − B F C, K = K' − B F (the predictor is the same filter).
  const Eigen::MatrixXd bf = result.model.B * F;
  result.model.A -= bf * result.model.C;
  // (Also on noise-free data, where K' = 0: K = −B F keeps the predictor the filter of r's model.)
  if (result.noise_model_available) result.K -= bf;
  // The deterministic x(0) belongs to the model from r; the predictor's x̂(0) is shared.
  result.x0 = result.predictor_x0;
  // The residual tests against the input the model now takes (u), not r, as CheckNoiseModel runs them.
  const int lags = std::min<int>(options.residual_test_lags, static_cast<int>(y.rows() / 4));
  if (result.noise_model_available && !result.deterministic && lags >= 1) {
    const Eigen::MatrixXd u = r + y * F.transpose();
    const Eigen::MatrixXd e = OneStepPredictionErrors(result.model, result.K, u, y, result.predictor_x0);
    result.residual_tests = TestResiduals(e, u, lags);
  }
  return result;
}

}  // namespace vodoe::estimation
