// The spectral error model of one logged condition (a cell of a campaign's trials) — what
// `vodoe fit` writes for error_model.spectral by default, so that `vodoe run` and `vodoe check`
// simulate flights whose errors look like the logged ones (issue 21).
//
//   std::vector<const IngestedFlight*> trials = …;          // the cell's analysed flights
//   SpectralCell c = FitSpectralCell(trials, {{"sequence", "MH_04"}});
//   c.model.psd[0];  c.model.variation_sd[0];
//
// The PSD per axis is the pooled estimate of the trials' analysed error series
// (estimation/spectral/pooled_psd.h). The flight-to-flight variation (sim/vo_error/spectral_error.h:
// a log-amplitude per flight, axis and frequency node) is estimated by the method of moments per
// axis and octave τ: the spread of ln σ²(τ) between the trials is the sampling spread of the Allan
// variance plus 4 Var u; the sampling part is the model's own, measured by simulating every
// trial's length `calibration_flights` times without variation, so Var u = max(0, (Var_trials −
// Var_sim)) / 4, averaged over the axes and the τ nearest each of three nodes (the shortest,
// middle and longest τ, at f = 0.37/τ). The node sd is the predictive one for a new flight — the
// cell's mean PSD is itself estimated from n trials: sd² = Var u (1 + 1/n) + Var_sim / (4n) (one
// trial: the second term alone) — with Student-t values of n − 1 degrees of freedom (the trials'
// level is common to the axes, so the three axes do not add degrees of freedom), the t applied to
// the whole spread, sampling included (variation_sampling_sd: the sampling part, at the cell's
// median logged duration).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "doe/logged_campaign.h"
#include "doe/scenario_sections.h"

namespace vodoe::doe {

struct SpectralFitOptions {
  int bins_per_decade = 10;
  int calibration_flights = 40;  // simulations per trial for the sampling spread of D
  std::uint64_t seed = 1;        // of those simulations (StreamId::kSpectralError, replicate = trial)
};

// The mean over axes and octave τ (m ≤ n/8) of ln σ²(τ): one number for a series' level.
double LogAllanLevel(const Eigen::MatrixX3d& error, double rate_hz);

// Throws std::invalid_argument when `trials` is empty or a series is too short (< 64 samples).
SpectralCell FitSpectralCell(const std::vector<const IngestedFlight*>& trials, const std::map<std::string, std::string>& levels,
                             const SpectralFitOptions& options = {});

}  // namespace vodoe::doe
