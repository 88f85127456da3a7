// `vodoe plan SCENARIO --augment PILOT.h5`: the runs to add to a campaign already flown
// (doe/pilot_augmentation.h) — its table, plan.json and the page (results/plan_report.h).
//
// PILOT.h5 is the results file of `vodoe analyze` (real logs) or `vodoe run` (a simulated
// campaign; its campaign 0). studies.plan names the target, the responses and the sources that
// must become significant; studies.plan.search.cost (if any) the cost of a flight;
// studies.plan.augment (if any, doe/augment_levels.h) new levels of a quantitative factor to
// propose flights at, and the curvature prior there.
//
// JSON: {"scenario","seed","alpha","target","seconds","verdict","chosen" (null when none),
//  "augment":{"pilot","pilot_flights","left_out","pilot_counts" (per cell of the full design,
//  standard order),"cell_minutes","draws","campaigns_per_draw","max_added","targets":[{"response",
//  "source","significant_in_pilot"}],"pilot_joint","fits":[{"response","model","pooled_variance",
//  "pooled_df","cell_variances","cell_df","own_variance"}],"added_runs_yaml","design_yaml",
//  "level_sets":[{"name","factor","levels" (by level index: the pilot's two, then the new ones),
//  "cells" (per cell: the level index of every factor),"cell_minutes"}],"curvature_sd":{response: sd},
//  "assumption","candidates":[{"name","kind","added" (per cell of the 2^k, or of its level set),
//  "level_set" (its name, null on the 2^k),"flights","flight_minutes","cost","anova_model",
//  "assurance","assurance_se","power_p10","target_assurance","target_size","valid","note"}]},
//  "paths":{…}}; unknown numbers are null; candidates by cost.
#pragma once

#include <filesystem>
#include <ostream>
#include <string>

#include "cli/options.h"
#include "doe/plan.h"
#include "doe/scenario.h"

namespace vodoe::cli {

struct AugmentOptions {
  std::string pilot;          // the results file
  int draws = 400;            // --draws
  int campaigns_per_draw = 25;  // --per-draw
  int max_added = 6;          // --max-added
  int threads = 0;
};

// Reads and checks the pilot, plans, writes DIR/plan.json and DIR/report.html; returns the exit status.
int RunPlanAugment(const doe::Scenario& scenario, const doe::PlanSpec& plan, const AugmentOptions& options,
                   const std::filesystem::path& dir, OutputFormat format, std::ostream& out);

}  // namespace vodoe::cli
