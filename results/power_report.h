// The page of the power study (`vodoe power`, doe/power_study.h): DIR/power.html beside
// power.csv, for a planner who has a minute — per response one figure of the power of every
// source against the replicates per cell (Monte Carlo points with Wilson 95 % bars, the analytic
// power as lines; the sources with a true effect apart from the null ones, whose "power" is the
// type-I error and is drawn against α on its own scale), a table of the same numbers with the
// replicates needed, the flagged null sources with their cause, and the spurious-effect risk (the
// chance that a campaign of each size reports at least one null source as significant).
//
//   WritePowerReport(study, "permutation tests (999 permutations)", "out/power");   // out/power/power.html
//   DrawPowerCurves(study, {&study.responses[0]}, "curves.png", "gnuplot");         // "" when drawn
//
// Without gnuplot the page says why each figure is missing; every number is still in its tables.
#pragma once

#include <string>
#include <vector>

#include "doe/power_study.h"

namespace vodoe::results {

// One panel per response of `shown` (two columns), one colour per source; the null sources in
// grey tones. Returns why it was not drawn ("" when drawn); never throws for gnuplot's failures.
std::string DrawPowerCurves(const doe::PowerStudy& study, const std::vector<const doe::ResponsePower*>& shown,
                            const std::string& png, const std::string& gnuplot);

// Writes DIR/power.html and DIR/figures/power_<response>.png; `test` names the test the study
// used (the page's first line says it). Returns the HTML path; std::runtime_error naming a path
// that cannot be written.
std::string WritePowerReport(const doe::PowerStudy& study, const std::string& test, const std::string& out_dir,
                             const std::string& gnuplot = "gnuplot");

}  // namespace vodoe::results
