#include "doe/builtin_identification_methods.h"

#include <stdexcept>

namespace vodoe::doe {

IdentifiedModel SubspaceIdentificationMethod::Identify(const IdentificationSeries& series) const {
  estimation::SubspaceOptions options;
  options.method = method_;
  options.block_rows = series.block_rows;
  options.order = series.order;
  options.feedthrough = series.feedthrough;
  options.noise_model = true;
  estimation::SubspaceResult s;
  if (method_ == estimation::SubspaceMethod::kIndirectPoMoesp && series.input == "vo_position") {
    // The VO position is the true position plus the VO error: u = r + y, F = I.
    const Eigen::MatrixXd feedback = Eigen::MatrixXd::Identity(series.reference.cols(), series.y.cols());
    s = estimation::IdentifyThroughReference(series.reference, series.y, feedback, options);
  } else {
    // indirect-po-moesp from an input that is not in a loop with y is PO-MOESP itself.
    if (options.method == estimation::SubspaceMethod::kIndirectPoMoesp) options.method = estimation::SubspaceMethod::kPoMoesp;
    s = estimation::IdentifySubspace(series.u, series.y, options);
  }
  if (!s.noise_model_available) throw std::runtime_error(s.noise_model_note);
  IdentifiedModel m;
  m.A = s.model.A;
  m.B = s.model.B;
  m.C = s.model.C;
  m.D = s.model.D;
  m.K = s.K;
  m.innovation_cov = s.innovation_cov;
  m.predictor_x0 = s.predictor_x0;
  m.singular_values = s.singular_values;
  m.checks = IdentifiedModelChecks{.innovation_cov_ratio = s.innovation_cov_ratio,
                                   .noise_consistent = s.noise_model_consistent,
                                   .residual_tests = s.residual_tests};
  return m;
}

}  // namespace vodoe::doe
