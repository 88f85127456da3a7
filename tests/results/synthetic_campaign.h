// Small campaign results built by hand for the report tests: a two-level full factorial run sheet
// (doe::BuildDesign, standard order, first factor fastest), flights whose responses are whatever
// the test says, and — on request — the Type III ANOVA of every response, so the report sees
// what `vodoe run` would give it without flying anything.
#pragma once

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "doe/campaign_result.h"
#include "doe/design.h"
#include "estimation/linear_model/anova.h"
#include "estimation/linear_model/factorial_data.h"
#include "estimation/linear_model/model_terms.h"

namespace vodoe::results::testing {

// Factors named `names`, two levels each: quantitative (1, 2) with unit "m" for the first,
// qualitative ("lo", "hi") for the others.
inline doe::Design TwoLevelDesign(const std::vector<std::string>& names) {
  std::vector<doe::Factor> factors;
  for (std::size_t i = 0; i < names.size(); ++i) {
    doe::Factor f;
    f.name = names[i];
    if (i == 0) {
      f.unit = "m";
      f.kind = doe::FactorKind::kQuantitative;
      f.values = {1.0, 2.0};
      f.labels = {"1", "2"};
    } else {
      f.kind = doe::FactorKind::kQualitative;
      f.labels = {"lo", "hi"};
      f.values = {std::nan(""), std::nan("")};  // as doe::LoadScenario gives a qualitative factor
    }
    factors.push_back(f);
  }
  doe::DesignSpec spec;
  spec.randomize = false;
  return doe::BuildDesign(factors, spec, 1);
}

// The ±1 code of factor f in a run: first level −1, second +1.
inline double Code(const doe::DesignRun& run, std::size_t f) { return run.levels[f].level_index == 0 ? -1.0 : 1.0; }

// One completed flight per (campaign, run); `fill` sets its analysis. Every axis gets a τ grid so
// that doe::ResponseValue sees a fit.
inline doe::CampaignResults MakeCampaign(const doe::Design& design, int campaigns,
                                         const std::function<void(doe::FlightResult&, const doe::DesignRun&)>& fill) {
  doe::CampaignResults r;
  r.scenario_name = "synthetic";
  r.seed = 7;
  r.design = design;
  r.campaigns = campaigns;
  r.noise_model = estimation::NoiseModelKind::kNKGM;
  r.anova_model = "2way";
  r.vodoe_version = "test";
  for (int c = 0; c < campaigns; ++c) {
    for (const auto& run : design.runs) {
      doe::FlightResult f;
      f.campaign = c;
      f.run = run.run;
      f.design_point = run.design_point;
      f.status = "completed";
      f.duration = 60.0;
      for (auto& a : f.noise) {
        a.tau = {0.1, 1.0, 10.0};
        a.adev = {1e-3, 5e-4, 4e-4};
        a.ci_low = {0.9e-3, 4.5e-4, 3e-4};
        a.ci_high = {1.1e-3, 5.5e-4, 5e-4};
      }
      f.ident.ok = true;
      fill(f, run);
      r.flights.push_back(f);
    }
  }
  return r;
}

// The Type III ANOVA of every response of every campaign, as doe::AnalyzeCampaigns computes it;
// a response with a missing value is not analysed.
inline void AddAnova(doe::CampaignResults& r) {
  estimation::FactorialData data;
  for (std::size_t f = 0; f < r.design.factors.size(); ++f) {
    std::vector<std::string> labels;
    for (const auto& run : r.design.runs) labels.push_back(run.levels[f].label);
    data.AddQualitative(r.design.factors[f].name, labels);
  }
  const estimation::AnovaModel model(data, estimation::ModelTerms::Parse(r.anova_model, data.Names()));
  const std::vector<std::string> names = doe::ResponseNames(r.noise_model);
  r.anova.clear();
  for (int c = 0; c < r.campaigns; ++c) {
    doe::CampaignAnova a;
    a.campaign = c;
    for (std::size_t i = 0; i < names.size(); ++i) {
      doe::ResponseAnova ra;
      ra.response = names[i];
      Eigen::VectorXd y(static_cast<Eigen::Index>(r.design.runs.size()));
      for (const auto& f : r.flights) {
        if (f.campaign == c) y(f.run - 1) = doe::ResponseValue(f, r.noise_model, i);
      }
      if (!y.allFinite()) {
        ra.error = "a run has no value of " + names[i];
      } else {
        const estimation::AnovaTable t = model.Analyze(y);
        ra.ok = true;
        ra.sources = t.sources;
        ra.residual = t.error;
        ra.total = t.total;
      }
      a.responses.push_back(ra);
    }
    r.anova.push_back(a);
  }
}

}  // namespace vodoe::results::testing
