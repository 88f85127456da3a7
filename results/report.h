// The report of a campaign run: one HTML page (report.html) with the figures beside it
// (figures/*.png, drawn by gnuplot), for people who would rather look than read — the Allan
// deviation of a flight with each fitted term and the truth, main-effects plots, normal
// probability plots of the effects, how often each ANOVA source was significant over the Monte
// Carlo campaigns, and the distributions of the fitted noise terms' errors against the truth —
// plus the tables behind them.
//
//   WriteReport(results, "out/thesis");   // out/thesis/report.html, out/thesis/figures/*.png
//
// Without gnuplot on PATH (or when it fails) the page is still written with its tables, and says
// in one line per figure which figures are missing and why. Everything is written beside the
// targets and renamed into place. The page is self-contained (CSS inline) apart from the PNGs,
// which it references as figures/NAME.png — or, with ReportOptions::self_contained, embeds as
// data: URIs (base64), so that report.html alone can be mailed or put on a wiki;
// results/report_figures.h lists the figures, results/report_statistics.h computes the numbers.
//
// Tables: scenario and provenance with the run sheet; the ANOVA of campaign 0 per response
// (significant sources marked); rejection rates per response and source over the campaigns with
// Wilson intervals, labelled power or type-I error where the truth is known; the error of the
// noise-term fits against the truth; the identified models' characteristics; failed flights.
#pragma once

#include <string>
#include <vector>

#include "doe/campaign_result.h"
#include "results/trajectory_figures.h"

namespace vodoe::results {

struct ReportOptions {
  std::string title;                // default: "vodoe campaign: <scenario name>"
  std::string gnuplot = "gnuplot";  // the gnuplot executable (name on PATH or path); empty = no figures
  double alpha = 0.05;              // significance level of the ANOVA marks, rejection rates and
                                    // Lenth's margins; in (0, 1)
  bool self_contained = false;      // embed the figures in report.html (data: URIs) and write no
                                    // figures/ directory
  int threads = 0;                  // OpenMP threads of the predictor cross-validation's flights
                                    // (results/report_studies.h); 0: all cores
  // The logged flights' series (`vodoe analyze`): their trajectory figures follow the campaign's
  // (results/trajectory_figures.h). Empty for a simulated campaign, or a report from a results file.
  std::vector<FlightTrajectory> trajectories;
};

// Writes DIR/report.html and DIR/figures/ (only DIR/report.html when self-contained); returns the
// path of the HTML file. Throws
// std::runtime_error naming the path that cannot be written, std::invalid_argument for an alpha
// outside (0, 1).
std::string WriteReport(const doe::CampaignResults& results, const std::string& out_dir,
                        const ReportOptions& options = {});

// What WriteReportFiles wrote (for `vodoe report --format json`).
struct ReportFiles {
  std::string html;                          // DIR/report.html
  std::vector<std::string> figures;          // the PNGs drawn, DIR/figures/NAME.png (self-contained:
                                             // DIR/report.html#fig-NAME, the figure in the page)
  std::vector<std::string> missing_figures;  // one line per figure not drawn: "NAME: reason"
};
// WriteReport, telling which figures were drawn; the same errors.
ReportFiles WriteReportFiles(const doe::CampaignResults& results, const std::string& out_dir,
                             const ReportOptions& options = {});

}  // namespace vodoe::results
