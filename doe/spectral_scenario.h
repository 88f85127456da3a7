// The scenario `vodoe fit` writes by default: the manifest's factors and design, the logs' VO
// rate and flight duration, and an error model of one spectral cell per logged condition
// (doe/spectral_fit.h) — a generator that reproduces the logged errors' Allan deviations and their
// spread between trials, which `vodoe run` flies and `vodoe check` checks (issue 21). Its
// `provenance:` names the manifest, the logs, the model and the check to run.
//
//   SpectralScenario s = FitSpectralScenario(manifest, campaign, AllFlights(campaign));
//   WriteFileAtomically("fitted.yaml", s.yaml, "the fitted scenario");
//
// The design is the full factorial of the manifest's factors with as many replicates as the most
// trials of a cell; a cell the logs do not cover has no spectral cell, and flying it is an error
// naming it (the scenario says which cells it has). The flight: the thesis trajectory with its
// laps chosen so that the planned flight lasts the logged flights' median duration (the VO error
// needs the duration, the trajectory only carries it), flown at the logs' median VO rate; the
// height / TAV factors drive the flight when the manifest has them by those names.
#pragma once

#include <string>
#include <vector>

#include "doe/logged_campaign.h"
#include "doe/manifest.h"
#include "doe/scenario_sections.h"
#include "doe/spectral_fit.h"

namespace vodoe::doe {

struct SpectralScenario {
  std::string yaml;
  std::vector<SpectralCell> cells;
  double duration = 0.0;  // s, the median duration of the flights fitted on
  double rate = 0.0;      // Hz, their median analysis rate
  double laps = 0.0;      // of the thesis trajectory, for that duration
};

// Fits on the campaign's flights `flights` (all, or the training trials of vodoe check
// --holdout). Throws std::invalid_argument when the manifest has no design or a flight is too short.
SpectralScenario FitSpectralScenario(const Manifest& manifest, const LoggedCampaign& campaign,
                                     const std::vector<std::size_t>& flights, const SpectralFitOptions& options = {});

}  // namespace vodoe::doe
