// The trajectory figures of the logged flights in a `vodoe analyze` report (results/report.h),
// drawn by gnuplot into DIR/figures/ — what evo_traj / evo_ape -p and rpg_trajectory_evaluation's
// plots show a VO researcher, per flight NAME:
//   trajectory_top_NAME      top view (x–y) of the aligned estimate over the ground truth, equal axes
//   trajectory_axes_NAME     x, y and z against time, estimate over ground truth (evo_traj's xyz view)
//   error_along_path_NAME    the position error ‖VO − MOCAP‖ and its components against the distance
//                            travelled along the ground truth (evo_ape's raw plot, on distance)
//   rpe_boxplots_NAME        box plots of rpg's relative translation error (m) and rotation error
//                            (deg) per sub-trajectory length (rpg's rel_translation/rotation error plots)
// The series are those of the ingest (doe::IngestedFlight: the associated pairs after the
// alignment), which the results file does not store: `vodoe analyze` draws them; a report redrawn
// from results.h5 by `vodoe report` has the tables only.
//
//   std::vector<ReportFigure> f = DrawTrajectoryFigures(flights, "out/figures", "gnuplot");
//
// A figure with nothing to draw (a flight without orientations has no RPE) is returned not drawn
// with the reason; a disk that is full or a gnuplot that hangs is an error, as in report_figures.h.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "results/report_figures.h"

namespace vodoe::results {

// The per-pair errors of rpg's RPE at one sub-trajectory length.
struct RelativeErrorSamples {
  double length = 0.0;             // m
  Eigen::VectorXd translation;     // m, one per pair
  Eigen::VectorXd rotation_deg;    // deg, one per pair
};

// One logged flight's series, row i ↔ row i.
struct FlightTrajectory {
  std::string name;                 // a file-name-safe flight name (doe/manifest.h)
  Eigen::VectorXd t;                // s, MOCAP clock
  Eigen::MatrixX3d estimate;        // the aligned VO positions, m
  Eigen::MatrixX3d ground_truth;    // the MOCAP positions at the same times, m
  std::string alignment;            // its name, for the captions
  std::vector<RelativeErrorSamples> rpe;
};

// Draws the four figures of every flight (in order) into `figures_dir` (which must exist) with
// `gnuplot` (empty: none drawn). Throws std::runtime_error as DrawReportFigures does.
std::vector<ReportFigure> DrawTrajectoryFigures(const std::vector<FlightTrajectory>& flights, const std::string& figures_dir,
                                                const std::string& gnuplot);

}  // namespace vodoe::results
