// An identification method as the campaign runner calls it: from one flight's series (input u,
// output y, sample rate, units, the run's factor levels) to an innovation model
//
//   x(t+1) = A x(t) + B u(t) + K e(t),   y(t) = C x(t) + D u(t) + e(t),   cov e = Σe,
//
// or a failure with its reason. The built-in subspace methods (doe/builtin_identification_methods.h),
// C++ methods a user registers by name (doe/identification_method_registry.h) and external
// commands (results/external_ident_method.h) all go through this interface, and the runner scores
// every one the same way: the model's characteristics, its noise model's checks and Kalman
// predictor on the flight (DescribeIdentifiedModel), and, when the truth is known, the
// state-basis-free comparison with the true model (doe/flight_analysis.h, CompareWithTruth).
//
//   class Mine : public doe::IdentificationMethod {
//    public:
//     doe::IdentifiedModel Identify(const doe::IdentificationSeries& s) const override {
//       doe::IdentifiedModel m;
//       m.A = …; m.B = …; m.C = …; m.K = …; m.innovation_cov = …;   // n×n, n×m, l×n, n×l, l×l
//       return m;                         // or throw std::runtime_error("why it failed")
//     }
//   };
//
// Contract: Identify is called from several threads at once (one flight per thread), on a const
// object: keep per-call state on the stack. Throwing any std::exception fails that flight's
// identification with e.what() as the reason; the run goes on. A result must be deterministic in
// the series (the runner's results are identical on any thread count only if the method's are).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "doe/campaign_result.h"
#include "estimation/subspace/residual_tests.h"

namespace vodoe::doe {

// A factor level of the flight's run (the run sheet's row).
struct IdentificationLevel {
  std::string factor{};  // e.g. "height"
  double value = 0.0;  // in `unit`
  std::string unit{};    // e.g. "m"; empty for a dimensionless or qualitative factor
  std::string label{};   // as `vodoe design` prints it
};

// The series of one flight for one identification input (every reference lives as long as the
// call to Identify).
struct IdentificationSeries {
  std::string flight{};          // "c0-r3" (doe::FlightName)
  std::string input{};           // "vo_position" | "true_position": what u is
  const Eigen::MatrixXd& u;      // T × m input
  const Eigen::MatrixXd& y;      // T × l output (the VO error)
  // The true position (T × m): the reference r of the loop u = r + y when input is vo_position
  // (closed-loop methods identify through it, as indirect-po-moesp), u itself otherwise.
  const Eigen::MatrixXd& reference;
  double rate_hz = 0.0;          // samples per second of u and y
  std::string u_units = "m", y_units = "m";
  std::vector<IdentificationLevel> levels{};  // the run's factors, in the design's order
  // The analysis' settings for this method (analysis.ident, with the method's own order).
  int order = 3;                 // 0 = automatic
  int block_rows = 10;
  bool feedthrough = false;      // false: D must be 0
};

// Checks of the noise model on the identification data, as estimation::CheckNoiseModel makes
// them. A method that made them itself (the built-ins) returns them; for others the runner
// computes them from the model.
struct IdentifiedModelChecks {
  Eigen::VectorXd innovation_cov_ratio{};  // per output: Σe_ii over the power of the predictor's residuals
  bool noise_consistent = true;          // every ratio within 5 % of 1
  estimation::ResidualTests residual_tests{};  // lags = 0: not run
};

// What a method returns. A, B, C, K, Σe are required; D may be left empty (= 0).
struct IdentifiedModel {
  Eigen::MatrixXd A, B, C, D, K, innovation_cov;
  // The Kalman predictor's initial state x̂(0), the one whose one-step residuals Σe is the
  // covariance of; empty: x̂(0) = 0.
  Eigen::VectorXd predictor_x0;
  Eigen::VectorXd singular_values;       // optional (subspace methods): shown in the report
  std::optional<IdentifiedModelChecks> checks;
};

class IdentificationMethod {
 public:
  virtual ~IdentificationMethod() = default;
  // The model of the flight's series, or a throw (any std::exception) saying why there is none.
  virtual IdentifiedModel Identify(const IdentificationSeries& series) const = 0;
};

// The flight's IdentResult of a model identified from u to y: the matrices, characteristics,
// the noise model's checks (the model's own, or computed here: estimation::CheckNoiseModel) and
// the complete predictor's E_abs (eq. 3.70) from the model's x̂(0). Throws std::invalid_argument
// naming the matrix for sizes that do not fit u and y or a value that is not finite, and
// std::domain_error when the predictor A − K C is not stable.
IdentResult DescribeIdentifiedModel(const IdentifiedModel& model, const Eigen::MatrixXd& u, const Eigen::MatrixXd& y);

// The sizes and values DescribeIdentifiedModel accepts (A n×n, B n×m, C l×n, D empty or l×m and 0
// when `feedthrough` is false, K n×l, Σe l×l symmetric positive definite, x̂(0) empty or n, all
// finite; n = order when order > 0): throws std::invalid_argument with a sentence naming the first
// one broken. m, l: the columns of u and y.
void CheckIdentifiedModel(const IdentifiedModel& model, Eigen::Index m, Eigen::Index l, int order, bool feedthrough);

}  // namespace vodoe::doe
