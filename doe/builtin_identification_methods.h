// The built-in identification methods behind doe::IdentificationMethod: MOESP, PO-MOESP and
// indirect PO-MOESP (estimation/subspace/subspace_identification.h) with the noise model by
// prediction error and its checks, as analysis.ident configures them.
//
//   SubspaceIdentificationMethod po(estimation::SubspaceMethod::kPoMoesp);
//   IdentifiedModel m = po.Identify(series);   // throws with the reason when it fails
//
// indirect-po-moesp with u = VO position identifies from series.reference (the true position, the
// loop u = r + y) and converts the model to u; from the true position it is PO-MOESP itself.
#pragma once

#include "doe/identification_method.h"
#include "estimation/subspace/subspace_identification.h"

namespace vodoe::doe {

class SubspaceIdentificationMethod : public IdentificationMethod {
 public:
  explicit SubspaceIdentificationMethod(estimation::SubspaceMethod method) : method_(method) {}
  // Throws std::invalid_argument (the subspace step's sentence) or std::runtime_error (the noise
  // model's note when no K could be fitted).
  IdentifiedModel Identify(const IdentificationSeries& series) const override;

 private:
  estimation::SubspaceMethod method_;
};

}  // namespace vodoe::doe
