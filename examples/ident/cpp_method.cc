// A user's own identification method in C++, registered by name and scored by vodoe's campaign
// runner against the known truth, exactly as the built-in methods are (README, "Your own
// identification code in the runner"). The method here is PO-MOESP with twice the block rows of
// the analysis — put your own code in Identify.
//
//   cpp_ident_method SCENARIO.yaml [CAMPAIGNS]     # prints the bias rows of every method
//
// The scenario names the method: `analysis: {ident: {methods: [po-moesp, twice-block-rows]}}`.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>

#include "doe/campaign_runner.h"
#include "doe/identification_bias.h"
#include "doe/identification_method_registry.h"
#include "doe/scenario.h"
#include "estimation/subspace/subspace_identification.h"

namespace {

// ---- the ~20 lines a user writes -------------------------------------------------------------
class TwiceBlockRows : public vodoe::doe::IdentificationMethod {
 public:
  vodoe::doe::IdentifiedModel Identify(const vodoe::doe::IdentificationSeries& s) const override {
    vodoe::estimation::SubspaceOptions options;             // PO-MOESP, noise model by prediction error
    options.order = s.order;
    options.block_rows = 2 * s.block_rows;
    options.feedthrough = s.feedthrough;
    const vodoe::estimation::SubspaceResult r = vodoe::estimation::IdentifySubspace(s.u, s.y, options);
    if (!r.noise_model_available) throw std::runtime_error(r.noise_model_note);  // this flight fails
    vodoe::doe::IdentifiedModel m;
    m.A = r.model.A, m.B = r.model.B, m.C = r.model.C, m.K = r.K;
    m.innovation_cov = r.innovation_cov;
    m.predictor_x0 = r.predictor_x0;                        // the predictor's x̂(0) (optional)
    return m;                                               // checks and scores: the runner's
  }
};

void RegisterMethods() {
  vodoe::doe::RegisterIdentificationMethod(
      "twice-block-rows", [](const vodoe::doe::IdentMethodSpec&, const vodoe::doe::IdentificationContext&) {
        return std::make_unique<TwiceBlockRows>();
      });
}
// -----------------------------------------------------------------------------------------------

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s SCENARIO.yaml [CAMPAIGNS]\n", argv[0]);
    return 2;
  }
  try {
    RegisterMethods();  // before the scenario that names the method is read
    const vodoe::doe::Scenario scenario = vodoe::doe::LoadScenario(argv[1]);
    const vodoe::doe::Design design = vodoe::doe::BuildScenarioDesign(scenario);
    vodoe::doe::CampaignResults results;
    results.design = design;
    results.campaigns = argc > 2 ? std::atoi(argv[2]) : 2;
    vodoe::doe::CampaignRunOptions run;
    run.campaigns = results.campaigns;
    results.flights = vodoe::doe::RunFlights(scenario, design, run, {}, nullptr);
    std::printf("quantity,method,input,cell,truth,mean,bias,rmse,n,dropped_unstable,dropped_failed\n");
    for (const vodoe::doe::BiasRow& r : vodoe::doe::IdentificationBias(results)) {
      std::printf("%s,%s,%s,%d,%.17g,%.17g,%.17g,%.17g,%d,%d,%d\n", r.quantity.c_str(), r.method.c_str(),
                  r.input.c_str(), r.cell, r.truth, r.mean, r.bias, r.rmse, r.n, r.dropped_unstable, r.dropped_failed);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cpp_ident_method: %s\n", e.what());
    return 1;
  }
  return 0;
}
