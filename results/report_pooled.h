// The report's section on the trials of each cell of a logged campaign (`vodoe analyze`): per cell
// (one combination of factor levels; the whole campaign when it has no design) a per-trial table of
// the trajectory figures — ATE RMSE, rotation APE RMSE, Sim(3) scale, rpg's RPE means at the
// lengths the trials share, evo's RPE — and the trials pooled, mean ± sd (n), as
// rpg_trajectory_evaluation's multi-trial mt_* tables (doe/pooled_flights.h computes them).
//
//   h << PooledTrialsSection(results);   // "" for a simulated campaign
#pragma once

#include <string>

#include "doe/campaign_result.h"

namespace vodoe::results {

std::string PooledTrialsSection(const doe::CampaignResults& results);

}  // namespace vodoe::results
