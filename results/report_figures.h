// The figures of the campaign report (results/report.h), each drawn by gnuplot from the numbers of
// results/report_statistics.h into DIR/figures/NAME.png:
//   allan_first_flight          Allan deviation of the first flight per axis, 68 % intervals, the
//                               fitted total and each fitted term dashed, the truth dotted
//   main_effects_noise          mean fitted noise term at each factor level, per axis
//   main_effects_characteristics  the same for Δσ_B, σ_G max and e_max
//   effects_normal_plot         Daniel plot of the effects of campaign 1 (N_x, N_y, N_z, e_max)
//                               with Lenth's reference line and margins
//   rejection_rates             share of campaigns in which each ANOVA source was significant
//   bias_distributions          box plots of fit/truth per term and axis (log axis, 1 = unbiased)
//   characteristics_per_run     Δσ_B, σ_G max, e_max of every identified model, per run
//   model_selection             share of campaigns whose re-fitted chapter-4 model holds each term
//   interpolation_stability     share of campaigns whose TAV-interpolated predictor A − KC is
//                               stable at each TAV level, per state basis, and its spectral radius
//   identification_bias         mean and RMSE of the identified models' relative errors against
//                               the true dynamics (H2, frequency response, |eig A|), per method × input
//   cross_validation            LOO, k-fold and in-sample prediction RMSE of the re-fitted models
//                               over the actual RMSE on the next campaign (1 = the estimate is right)
// A figure that cannot be drawn (no gnuplot, gnuplot failed, nothing to draw) is returned with
// `drawn` false and the reason, and any stale PNG of that name is removed once every figure is
// done. A figure that could not be written (a full disk) or whose gnuplot hung past
// GnuplotTimeoutSeconds() (results/gnuplot_figure.h) is an error: the report would otherwise
// replace an earlier one with less, and blame gnuplot for the disk.
//
//   std::vector<ReportFigure> f = DrawReportFigures(results, "out/figures", "gnuplot", 0.05);
#pragma once

#include <string>
#include <vector>

#include "doe/campaign_result.h"

namespace vodoe::results {

struct ReportFigure {
  std::string name;     // file stem, "allan_first_flight" -> figures/allan_first_flight.png
  std::string title;    // heading in the report
  std::string alt;      // alt text of the image
  std::string caption;  // what is drawn and how to read it
  bool drawn = false;
  std::string missing;  // why it was not drawn (empty when drawn)
  bool fatal = false;   // not drawn because the disk is full or gnuplot hung (see above)
};

// Draws every figure into `figures_dir` (which must exist) with the gnuplot executable `gnuplot`
// (empty: none is drawn). Never throws for gnuplot's own failures; std::runtime_error, naming the
// figure, when the temporary directory cannot be created, a figure cannot be written (disk
// full) or gnuplot hangs — then no stale PNG has been removed.
std::vector<ReportFigure> DrawReportFigures(const doe::CampaignResults& results, const std::string& figures_dir,
                                            const std::string& gnuplot, double alpha);

}  // namespace vodoe::results
