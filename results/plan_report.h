// The report page of the planning study (`vodoe plan`, doe/plan.h): DIR/report.html with the
// verdict, one table per candidate (flights, flight minutes, Monte Carlo and analytic power of
// the named sources, type-I error of the null ones, bias and RMSE of the named fitted terms) and
// the figure DIR/figures/plan_power_cost.png: the Monte Carlo power of each named source against
// the candidates' flight minutes (Wilson 95 % bars, candidates labelled, the target dashed), so
// that the cheapest design that clears the line can be read off. When no candidate reaches the
// target and the design search ran (PlanStudy::search, doe/plan_search_fallback.h), a section "The
// cheapest design the search found" under the candidates: its verdict, design section, front figure
// DIR/figures/plan_search_front.png, finalists and front, as on the search's own page (or why the
// search could not run). Without gnuplot the page says why a figure is missing.
//
//   WritePlanReport(plan, "out/plan");   // out/plan/report.html
#pragma once

#include <string>

#include "doe/design_search.h"
#include "doe/pilot_augmentation.h"
#include "doe/plan.h"

namespace vodoe::results {

// Writes DIR/report.html and DIR/figures/plan_power_cost.png (after a search also
// plan_search_front.png; gnuplot = "" draws nothing);
// returns the HTML path; std::runtime_error naming a path that cannot be written.
std::string WritePlanReport(const doe::PlanStudy& plan, const std::string& out_dir, const std::string& gnuplot = "gnuplot");

// The design search's page (`vodoe plan --search`): DIR/report.html with the verdict (joint power,
// its Wilson interval, the spurious-effect risk), the chosen design as a scenario design section,
// the finalists' Monte Carlo table, the analytic Pareto front, and DIR/figures/plan_search_front.png
// (joint power against cost: the front's bounds, the finalists' Monte Carlo with Wilson bars,
// numbered as in the table), and with flight variants each variant's pilot (results/plan_variant_pilots.h).
// Same errors as WritePlanReport.
std::string WritePlanSearchReport(const doe::DesignSearch& search, const std::string& out_dir,
                                  const std::string& gnuplot = "gnuplot");

// The augmentation page (`vodoe plan SCENARIO --augment PILOT.h5`, doe/pilot_augmentation.h):
// DIR/report.html with the verdict, the runs to add (and the combined design), the pilot's fit,
// every candidate's assurance, its 10th percentile and its tests' size, and
// DIR/figures/plan_augment_assurance.png (assurance against cost: valid candidates, liberal ones
// greyed, the recommended marked, the target dashed). Same errors as WritePlanReport.
std::string WritePlanAugmentReport(const doe::Augmentation& augmentation, const std::string& scenario,
                                   const std::string& pilot, const std::string& out_dir, const std::string& gnuplot = "gnuplot");

}  // namespace vodoe::results
