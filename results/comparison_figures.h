// The box plots of `vodoe compare --figures DIR`: per metric one figure, one box per estimator of
// its values over the sequences (median, quartiles, whiskers to the extremes within 1.5 IQR, every
// sequence's value drawn over it), as evo_res and rpg's analyze_trajectories draw them.
//
//   std::vector<std::string> pngs = DrawComparisonBoxplots(comparison, "out/compare", "gnuplot");
#pragma once

#include <string>
#include <vector>

#include "doe/estimator_comparison.h"

namespace vodoe::results {

// Writes DIR/compare_<metric>.png per metric with at least one value. Returns the paths written.
// Throws std::runtime_error naming the directory or the figure when one cannot be made (gnuplot
// missing, failing or hung: its one-line reason).
std::vector<std::string> DrawComparisonBoxplots(const doe::EstimatorComparison& comparison, const std::string& dir,
                                                const std::string& gnuplot = "gnuplot");

}  // namespace vodoe::results
