// The per-factor models of the noise terms built from a campaign's per-flight fits, as the
// thesis built its Table 4.1–4.3 models (chapter 4), and the scenario that makes the simulator
// reproduce them — the loop from real logs back to the simulator (`vodoe fit`).
//
// For every noise coefficient c of the analysis' model (N, K [, T_B, Q_B [, R]]; all five for
// auto, 0 where a flight's chosen model lacks one) and every axis, the fitted values of the
// flights are the response: the ANOVA of the main effects of the campaign's factors ranks them,
// the terms the rule keeps (p < α by default, or the K largest F) enter a least-squares model
// in natural units, c = a + b·x₁ + … (estimation/linear_model/term_selection.h), and with a
// split factor (a two-level factor, the thesis' yaw following) one model per level. A
// qualitative factor used as a regressor enters as its level index 0, 1, … — the coding the
// simulator evaluates models with (doe/flight_setup.h, FactorValues).
//
// The scenario (FittedScenarioYaml) carries the manifest's factors and a full factorial design
// of them with as many replicates as the campaign had flights per cell (the largest count when
// the campaign was unbalanced, with a note), the VO rate of the logs, the analysis of the
// manifest, and `error_model: {components: [noise], noise: {source: models, …}}` with the
// models above — with_yf for the split factor's second level (flight.factors.yaw_following
// names it), without_yf for the first — under the thesis' non-positive policy. It loads with
// `vodoe run` (tests/cli/fit_cli_test.cc runs it).
//
//   LoggedCampaign c = AnalyzeLoggedCampaignDetailed(manifest);
//   NoiseTermModels m = FitNoiseTermModels(c.results, {.split_by = "yf"});
//   std::string yaml = FittedScenarioYaml(manifest, c, m);
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "doe/campaign_result.h"
#include "doe/logged_campaign.h"
#include "doe/manifest.h"
#include "estimation/linear_model/term_selection.h"
#include "sim/vo_error/coefficient_model.h"

namespace vodoe::doe {

struct NoiseTermModelOptions {
  // A two-level factor to fit separately by level (the thesis' yaw following); it becomes the
  // scenario's flight.factors.yaw_following. Empty: one model for all flights.
  std::optional<std::string> split_by;
  // The ANOVA-driven term selection (p < 0.05 by default; Type III sums of squares).
  estimation::TermSelectionRule rule;
  // A response whose model cannot be fitted (a constant response: every flight's term at its
  // bound) is listed in NoiseTermModels::unfitted instead of failing the whole set — for the
  // model-building study over Monte Carlo campaigns (doe/model_building_study.h).
  bool skip_unfittable = false;
};

// One fitted model: coefficient c on one axis, for one level of the split factor.
struct CoefficientModelFit {
  std::string coefficient;     // "N", "K", "T_B", "Q_B", "R"
  int axis = 0;                // 0 x, 1 y, 2 z
  std::string split_level;     // the split factor's level label; empty when not split
  bool with_yf = false;        // the scenario's with_yf set (the split factor's second level)
  estimation::SelectedModel model;  // the ANOVA, the selected terms and the LS fit
};

struct NoiseTermModels {
  std::string split_factor;    // empty when not split
  std::vector<std::string> split_levels;  // its labels (first → without_yf, second → with_yf)
  std::vector<CoefficientModelFit> fits;
  sim::NoiseModelSet models;   // the same as the scenario's error_model.noise.models
  std::vector<std::string> unfitted;  // with skip_unfittable: "N_z: <why>" per response skipped
};

// Coefficient c of a fit or truth, in the order N, K, T_B, Q_B, R (c = 0 … 4).
double NoiseCoefficient(const estimation::NoiseTerms& terms, int c);

// Throws std::invalid_argument naming the factor when split_by is not a two-level factor of the
// campaign or a level has too few flights for the model, and naming the response when a fit fails.
NoiseTermModels FitNoiseTermModels(const CampaignResults& results, const NoiseTermModelOptions& options = {});

// The scenario text of the header.
std::string FittedScenarioYaml(const Manifest& manifest, const LoggedCampaign& campaign, const NoiseTermModels& models);

}  // namespace vodoe::doe
