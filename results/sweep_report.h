// The report page of a scenario sweep (`vodoe sweep`, `vodoe merge` of a sweep): DIR/report.html
// with its figures in DIR/figures/, across the variants of the sweep — the axes and variants (with
// links to each variant's own report, DIR/<variant>/report.html, where it exists), and per axis:
//   sweep_power_<k>.png   rejection rate (power for active sources, type-I error for null ones)
//                         against the axis' values, one line per ANOVA source, for up to four key
//                         responses (N_x, N_y, N_z, e_max when present); with several axes each
//                         point is the mean over the variants that have that value (the axis'
//                         marginal mean), with one variant per value it is that variant's rate
//   sweep_error_<k>.png   relative bias and relative RMSE (fit/truth − 1) of the fitted noise
//                         terms against the axis' values, one line per term and axis, the same means
// plus the table of every rate. Without gnuplot the page is written with its tables and says
// which figures are missing and why.
//
//   WriteSweepReport(summary, "out/sweep");   // out/sweep/report.html
#pragma once

#include <string>

#include "results/sweep_summary.h"

namespace vodoe::results {

struct SweepReportOptions {
  std::string gnuplot = "gnuplot";  // the gnuplot executable; empty = no figures
};

// Writes DIR/report.html (renamed into place) and DIR/figures/sweep_*.png; returns the HTML path.
// Throws std::runtime_error naming a path that cannot be written.
std::string WriteSweepReport(const SweepSummary& summary, const std::string& out_dir,
                             const SweepReportOptions& options = {});

}  // namespace vodoe::results
