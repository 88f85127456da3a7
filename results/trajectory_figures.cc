#include "results/trajectory_figures.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <sstream>
#include <stdexcept>

#include "estimation/ingest/trajectory_error.h"
#include "results/gnuplot_figure.h"

namespace vodoe::results {
namespace {

namespace fs = std::filesystem;

constexpr const char* kTruthColour = "#333333";
constexpr const char* kEstimateColour = "#1f77b4";
constexpr const char* kAxisColours[3] = {"#1f77b4", "#2ca02c", "#d62728"};
constexpr const char* kAxisNames[3] = {"x", "y", "z"};

std::string Num(double v, int digits = 10) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, v);
  return buffer;
}

std::string Preamble(const std::string& png, int width, int height) {
  return "set terminal pngcairo noenhanced size " + std::to_string(width) + "," + std::to_string(height) +
         " font \"DejaVu Sans,11\"\nset output " + GnuplotString(PartialPath(png)) +
         "\nset encoding utf8\nset grid\nset key noautotitle\n";
}

struct Context {
  const GnuplotWorkspace& workspace;
  std::string figures_dir;
  std::string gnuplot;
};

std::string PngPath(const Context& ctx, const std::string& name) { return (fs::path(ctx.figures_dir) / (name + ".png")).string(); }

void Draw(const Context& ctx, ReportFigure& figure, const std::string& script) {
  const GnuplotRun run = RunGnuplot(ctx.gnuplot, ctx.workspace, figure.name, script, PngPath(ctx, figure.name));
  figure.drawn = run.ok;
  figure.missing = run.error;
  figure.fatal = run.write_failed || run.timed_out;
}

// Rows "t x_gt y_gt z_gt x_vo y_vo z_vo d |e| e_x e_y e_z", d the distance along the ground truth.
std::string SeriesFile(const Context& ctx, const FlightTrajectory& f) {
  const Eigen::VectorXd d = estimation::DistanceFromStart(f.ground_truth);
  std::ostringstream s;
  const double t0 = f.t.size() > 0 ? f.t[0] : 0.0;
  for (Eigen::Index i = 0; i < f.t.size(); ++i) {
    const Eigen::RowVector3d e = f.estimate.row(i) - f.ground_truth.row(i);
    s << Num(f.t[i] - t0) << ' ' << Num(f.ground_truth(i, 0)) << ' ' << Num(f.ground_truth(i, 1)) << ' '
      << Num(f.ground_truth(i, 2)) << ' ' << Num(f.estimate(i, 0)) << ' ' << Num(f.estimate(i, 1)) << ' '
      << Num(f.estimate(i, 2)) << ' ' << Num(d[i]) << ' ' << Num(e.norm()) << ' ' << Num(e[0]) << ' ' << Num(e[1]) << ' '
      << Num(e[2]) << '\n';
  }
  return ctx.workspace.WriteFile(f.name + "_series.dat", s.str());
}

void DrawTop(const Context& ctx, const FlightTrajectory& f, const std::string& data, ReportFigure& figure) {
  figure.caption = "Top view (x–y, equal scales) of the flight's positions: the ground truth (MOCAP) in grey, the VO "
                   "estimate after the " + f.alignment + " alignment in blue; the circle marks the start.";
  Draw(ctx, figure,
       Preamble(PngPath(ctx, figure.name), 760, 680) + "set size ratio -1\nset key below horizontal\nset title " +
           GnuplotString(f.name + ": trajectory, top view") + "\nset xlabel \"x [m]\"\nset ylabel \"y [m]\"\nplot " +
           GnuplotString(data) + " using 2:3 with lines lw 2 lc rgb \"" + kTruthColour + "\" title \"ground truth\", \\\n  " +
           GnuplotString(data) + " using 5:6 with lines lw 1.5 lc rgb \"" + kEstimateColour + "\" title \"estimate\", \\\n  " +
           GnuplotString(data) + " every ::0::0 using 2:3 with points pt 6 ps 2 lc rgb \"" + kTruthColour + "\" notitle\n");
}

void DrawAxes(const Context& ctx, const FlightTrajectory& f, const std::string& data, ReportFigure& figure) {
  figure.caption = "Each position coordinate against time: the ground truth (grey) and the VO estimate after the " +
                   f.alignment + " alignment (coloured), as evo_traj's xyz view.";
  std::string panels;
  for (int a = 0; a < 3; ++a) {
    panels += "set ylabel \"" + std::string(kAxisNames[a]) + " [m]\"\n" + (a == 2 ? "set xlabel \"t [s]\"\n" : "unset xlabel\n") +
              "plot " + GnuplotString(data) + " using 1:" + std::to_string(2 + a) + " with lines lw 2 lc rgb \"" + kTruthColour +
              "\" title \"ground truth\", " + GnuplotString(data) + " using 1:" + std::to_string(5 + a) +
              " with lines lw 1.5 lc rgb \"" + kAxisColours[a] + "\" title \"estimate\"\n";
  }
  Draw(ctx, figure,
       Preamble(PngPath(ctx, figure.name), 900, 760) + "set key top right\nset multiplot layout 3,1 title " +
           GnuplotString(f.name + ": position per axis") + "\n" + panels + "unset multiplot\n");
}

void DrawErrorAlongPath(const Context& ctx, const FlightTrajectory& f, const std::string& data, ReportFigure& figure) {
  figure.caption = "The position error VO − MOCAP after the " + f.alignment +
                   " alignment at each associated pair against the distance travelled along the ground truth: its norm "
                   "(the ATE's per-pair error, black) and its x, y, z components.";
  std::string plot = "plot " + GnuplotString(data) + " using 8:9 with lines lw 2 lc rgb \"#000000\" title \"|e|\"";
  for (int a = 0; a < 3; ++a) {
    plot += ", " + GnuplotString(data) + " using 8:" + std::to_string(10 + a) + " with lines lw 1 lc rgb \"" + kAxisColours[a] +
            "\" title \"e_" + kAxisNames[a] + "\"";
  }
  Draw(ctx, figure,
       Preamble(PngPath(ctx, figure.name), 900, 460) + "set key top left horizontal\nset title " +
           GnuplotString(f.name + ": position error along the path") +
           "\nset xlabel \"distance along the ground truth [m]\"\nset ylabel \"error [m]\"\n" + plot + "\n");
}

void DrawRpeBoxplots(const Context& ctx, const FlightTrajectory& f, ReportFigure& figure) {
  std::vector<std::size_t> drawn;
  for (std::size_t k = 0; k < f.rpe.size(); ++k) {
    if (f.rpe[k].translation.size() > 0) drawn.push_back(k);
  }
  if (drawn.empty()) {
    figure.missing = f.rpe.empty() ? "nothing to draw: no RPE (a log has no orientation)"
                                   : "nothing to draw: no sub-trajectory length has two or more pairs";
    return;
  }
  std::string tics = "set xtics (";
  std::vector<std::string> trans, rot;
  for (std::size_t n = 0; n < drawn.size(); ++n) {
    const RelativeErrorSamples& s = f.rpe[drawn[n]];
    std::ostringstream data;
    for (Eigen::Index i = 0; i < s.translation.size(); ++i) data << Num(s.translation[i]) << ' ' << Num(s.rotation_deg[i]) << '\n';
    const std::string file = ctx.workspace.WriteFile(f.name + "_rpe_" + std::to_string(n) + ".dat", data.str());
    const std::string x = std::to_string(n + 1);
    tics += (n ? ", " : "") + GnuplotString(Num(s.length, 4)) + " " + x;
    trans.push_back(GnuplotString(file) + " using (" + x + "):1 with boxplot lc rgb \"" + kAxisColours[0] + "\"");
    rot.push_back(GnuplotString(file) + " using (" + x + "):2 with boxplot lc rgb \"" + kAxisColours[2] + "\"");
  }
  tics += ")\n";
  const auto join = [](const std::vector<std::string>& plots) {
    std::string s;
    for (std::size_t i = 0; i < plots.size(); ++i) s += (i ? ", \\\n  " : "") + plots[i];
    return s;
  };
  figure.caption = "rpg_trajectory_evaluation's relative errors over sub-trajectories of each length L (the distance "
                   "along the ground truth): the translation error in m and the rotation error in degrees of every "
                   "pair, boxes over the quartiles with the median, whiskers to 1.5 interquartile ranges, points beyond.";
  const std::string range = "set xrange [0.4:" + Num(static_cast<double>(drawn.size()) + 0.6) + "]\n";
  Draw(ctx, figure,
       Preamble(PngPath(ctx, figure.name), 1000, 460) +
           "set style fill solid 0.35 border -1\nset style boxplot outliers pointtype 7\nset boxwidth 0.5\n"
           "set multiplot layout 1,2 title " + GnuplotString(f.name + ": relative error per sub-trajectory length") + "\n" +
           tics + range + "set xlabel \"sub-trajectory length L [m]\"\nset ylabel \"translation error [m]\"\nplot " +
           join(trans) + "\nset ylabel \"rotation error [deg]\"\nplot " + join(rot) + "\nunset multiplot\n");
}

}  // namespace

std::vector<ReportFigure> DrawTrajectoryFigures(const std::vector<FlightTrajectory>& flights, const std::string& figures_dir,
                                                const std::string& gnuplot) {
  std::vector<ReportFigure> out;
  std::unique_ptr<GnuplotWorkspace> workspace;
  if (!gnuplot.empty() && !flights.empty()) workspace = std::make_unique<GnuplotWorkspace>();
  for (const FlightTrajectory& f : flights) {
    ReportFigure top{"trajectory_top_" + f.name, f.name + ": trajectory, top view",
                     "Top view of the ground truth and the aligned VO estimate of " + f.name, "", false, "", false};
    ReportFigure axes{"trajectory_axes_" + f.name, f.name + ": position per axis",
                      "x, y and z of the ground truth and the aligned VO estimate of " + f.name + " against time", "", false,
                      "", false};
    ReportFigure path{"error_along_path_" + f.name, f.name + ": position error along the path",
                      "Position error of " + f.name + " against the distance travelled", "", false, "", false};
    ReportFigure boxes{"rpe_boxplots_" + f.name, f.name + ": relative error per sub-trajectory length",
                       "Box plots of the relative translation and rotation errors of " + f.name + " per length", "", false,
                       "", false};
    std::vector<ReportFigure*> figures = {&top, &axes, &path, &boxes};
    if (gnuplot.empty()) {
      for (ReportFigure* fig : figures) fig->missing = "no gnuplot executable was given, so no figure is drawn";
    } else if (f.t.size() < 2) {
      for (ReportFigure* fig : figures) fig->missing = "nothing to draw: fewer than two pairs";
    } else {
      const Context ctx{*workspace, figures_dir, gnuplot};
      const std::string data = SeriesFile(ctx, f);
      DrawTop(ctx, f, data, top);
      DrawAxes(ctx, f, data, axes);
      DrawErrorAlongPath(ctx, f, data, path);
      DrawRpeBoxplots(ctx, f, boxes);
    }
    for (ReportFigure* fig : figures) {
      if (fig->fatal) throw std::runtime_error(fig->missing + "; report.html was not written (an earlier one is kept).");
      out.push_back(*fig);
    }
  }
  for (const ReportFigure& figure : out) {
    if (figure.drawn) continue;
    std::error_code ignored;
    fs::remove(fs::path(figures_dir) / (figure.name + ".png"), ignored);
  }
  return out;
}

}  // namespace vodoe::results
