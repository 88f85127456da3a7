// The page of a predictive check (`vodoe check`, doe/predictive_check.h): the verdict, the
// coverage per axis and cell, and per cell and axis a figure of the logged flights' Allan
// deviations drawn over the simulated 90 % band (mean band ends and median of the flights'
// copies at each τ), plus the per-τ standardized distances — so that where the generator and the
// logs part (short τ, the turnover, the spread) can be seen at a glance.
//
//   std::string page = WritePredictiveCheckPage(check, "out/check", "gnuplot");   // DIR/check.html
#pragma once

#include <string>
#include <vector>

#include "doe/predictive_check.h"
#include "results/table_export.h"

namespace vodoe::results {

// Writes DIR/check.html and DIR/figures/check_*.png (figures that gnuplot cannot draw are named
// on the page instead). Returns the page's path. Throws std::runtime_error when the page cannot
// be written.
std::string WritePredictiveCheckPage(const doe::PredictiveCheck& check, const std::string& dir,
                                     const std::string& gnuplot = "gnuplot");

// The long table of every checked point (for --format csv / json): flight, cell, quantity
// (adev_x …, N_x …, ate_rmse), tau_s (empty but for adev), real, low, median, high, z, inside.
ExportTable PredictiveCheckTable(const doe::PredictiveCheck& check);

}  // namespace vodoe::results
