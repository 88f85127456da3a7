// Statistics of the per-flight results pooled over the flights of a logged campaign — the
// summary a VO researcher reports for trials of one condition (rpg_trajectory_evaluation's
// multi-trial mt_* figures, here over any per-flight figure): for each quantity the number of
// flights that have it, the mean, the sample standard deviation (n − 1), the minimum and the
// maximum over those flights.
//
//   for (const PooledStatistic& p : PoolFlights(results.flights, results.noise_model))
//     std::cout << p.name << " " << p.mean << " ± " << p.sd << "\n";
//
// The quantities, in this order: every ANOVA response of the noise model (N_x … the model
// characteristics, doe::ResponseNames), then ate_rmse (m), ate_pooled_rmse (m: the RMSE over
// every pair of every flight, sqrt(Σ n_i rmse_i² / Σ n_i), the ATE of the flights as one
// trajectory), rot_ape_rmse (deg), sim3_scale and interpolated_fraction; then, for every RPE length
// that every flight with an RPE shares (explicit ingest.rpe_lengths; the automatic ones differ per
// path), rpe_trans_mean[L=…] (m) and rpe_rot_mean[L=…] (deg), rpg's mean errors at that length;
// and for every ingest.evo_rpe setting and relation, evo_rpe_rmse[relation, delta unit …] in the
// relation's unit. A flight without the
// quantity (a failed identification, a log without orientations) is left out of that quantity;
// no flight with it gives NaN statistics and flights = 0.
#pragma once

#include <string>
#include <vector>

#include "doe/campaign_result.h"

namespace vodoe::doe {

struct PooledStatistic {
  std::string name;
  std::string unit;   // "" for dimensionless figures and the noise terms (units of their model)
  int flights = 0;    // flights that have the quantity
  double mean = 0.0, sd = 0.0, min = 0.0, max = 0.0;  // sd: NaN below 2 flights
};

std::vector<PooledStatistic> PoolFlights(const std::vector<FlightResult>& flights, estimation::NoiseModelKind model);

// The trials of one cell of a logged campaign's design — the flights at one combination of factor
// levels (one design point) — pooled as PoolFlights pools a campaign: rpg's mt_* figures (mean ±
// sd over the trials) for each condition of a design with replicates.
struct PooledCell {
  int design_point = 0;
  std::string levels;                  // "height=1 yf=no" (empty without factors)
  std::vector<std::size_t> flights;    // indices into CampaignResults::flights, in file order
  std::vector<PooledStatistic> statistics;
};

// One entry per design point that has a flight, in design-point order.
std::vector<PooledCell> PoolCells(const CampaignResults& results);

}  // namespace vodoe::doe
