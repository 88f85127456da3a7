// `vodoe analyze MANIFEST [--out DIR] [--format table|json] [--no-report] [--write-errors]
// [--threads T]`: the
// analysis of a campaign of real flights (doe/logged_campaign.h) — every flight's VO and MOCAP
// logs associated, aligned and turned into the VO error VO − MOCAP, then analysed as `vodoe run`
// analyses a simulated flight (Allan variance and noise-term fit per axis, PO-MOESP model, its
// characteristics and Kalman predictor), and the ANOVA of every response over the flights —
// written to DIR/results.h5 (results/campaign_store.h) with DIR/report.html (results/report.h)
// beside it. DIR defaults to vodoe-out/<manifest name>. The analysis is a pure function of the
// manifest and the logs, so an existing results file in DIR is replaced (fix a log, run again).
//
// --write-errors writes two files per flight, so that the ingest can be checked (plotted against
// the raw logs) before its numbers are trusted:
//  - DIR/errors/<flight>.at_vo_times.csv, the raw errors: one row per associated pair — t (s,
//    MOCAP clock), vo_row (0-based row of the VO log as read), vo_x, vo_y, vo_z (the VO position
//    after the alignment, m), mocap_x … (the MOCAP position at that time), err_x … (VO − MOCAP);
//    the pairs of the ATE, RPE and rotation error;
//  - DIR/errors/<flight>.analysed.csv, the series the noise analysis used (Allan variance, fit,
//    identification): t, vo_x …, err_x …, interpolated (1 where the sample lies between VO
//    samples — resampling across missing frames —, 0 on a logged sample); the same pairs as above
//    (first of each repeated time) when the VO times were regular enough not to be resampled.
//
// Output: per flight the samples read and analysed, the analysis rate, what the association
// dropped, the alignment and its RMS, the ATE RMSE and the fitted N per axis; then per flight the
// ATE statistics and the RPE at each sub-trajectory length (estimation/ingest/trajectory_error.h),
// the notes of the ingest (repeated timestamps, dropped samples, rate warnings), and the ANOVA
// sources significant at analysis.anova.alpha; "0 (bound)" where N sits at its bound and a
// "warning:" line for every axis whose model does not describe the data (reduced χ² above its
// 99.9 % point, estimation/allan/noise_fit.h). JSON (besides the keys below, per flight
// "vo_format", "mocap_format", "duplicates":{"vo","mocap"}, "aligned_on", "ate":{"rmse","mean",
// "median","std","min","max","pairs"}, "rotation_ape_deg":{the same}, "sim3_scale",
// "interpolated_fraction", "repeated_times_left_out", "rpe":[{"length","pairs","trans":{…},
// "trans_perc":{…}, "rot_deg":{…}}], "evo_rpe":[{"delta","delta_unit","all_pairs","pairs_from_reference",
// "delta_tol","relation","unit","pairs","rmse","mean","median","std","min","max"}] (ingest.evo_rpe), "notes":[…]; at the top "pooled":[{"quantity","unit",
// "flights","mean","sd","min","max"}] (doe/pooled_flights.h), "pooled_cells":[{"design_point","levels",
// "flights":[names],"pooled":[as "pooled"]}] (the trials of each cell; empty without a design), and "anova" null when the manifest
// has no design — no factor with two levels: one flight, or trials of one condition):
// {"manifest","flights":[{"name","run","design_point","replicate","levels":{factor: label},
//  "vo_path","mocap_path","vo_rows","mocap_rows","time_offset","associated","dropped":{"outside",
//  "in_gap","unmatched"},"largest_mocap_interval","timing":{"median_rate_hz","mean_rate_hz",
//  "max_relative_deviation"},"resampled","rate_hz","samples","alignment":{"kind","rotation"
//  (3 rows),"translation","scale","rms"},"N":[x,y,z],"N_se":[…],"fit":[per axis {"model",
//  "reduced_chi2","misfit_threshold","misfit","warning","at_bound":{"N","K","T_B","Q_B","R"},
//  "aicc":{"nk","nkgm","nkgmr"} (auto only)}],"ident_ok","ident_error"}],
//  "anova":{"model","sstype","alpha","responses":[{"response","ok","error","significant":[…]}]},
//  "paths":{"out","results","report","errors"}}; numbers that do not exist are null.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include <numbers>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "cli/commands.h"
#include "cli/options.h"
#include "cli/output_checks.h"
#include "cli/threads_option.h"
#include "doe/logged_campaign.h"
#include "doe/manifest.h"
#include "doe/pooled_flights.h"
#include "results/atomic_file.h"
#include "results/campaign_store.h"
#include "results/report.h"

namespace po = boost::program_options;

namespace vodoe::cli {
namespace {

// The version `vodoe --version` prints (cli/command_table.cc), stored with the results.

nlohmann::ordered_json Finite(double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr); }

nlohmann::ordered_json Stats(const estimation::ErrorStatistics& s) {
  return {{"rmse", Finite(s.rmse)}, {"mean", Finite(s.mean)}, {"median", Finite(s.median)},
          {"std", Finite(s.std)},   {"min", Finite(s.min)},   {"max", Finite(s.max)}};
}

// Writes `path` through a partial file renamed into place; `body` writes the rows.
template <typename Body>
void WriteCsvAtomically(const std::string& path, const char* header, Body body) {
  const std::string partial = path + ".partial";
  results::PreparePartialPath(partial);  // a planted symbolic link is refused, never followed
  {
    std::ofstream out(partial, std::ios::binary);
    if (!out) throw std::runtime_error("Cannot write the error file '" + partial + "'; check the --out directory.");
    out << header << '\n';
    body(out);
    if (!out.flush()) throw std::runtime_error("Writing the error file '" + partial + "' failed (disk full?).");
  }
  std::error_code ec;
  std::filesystem::rename(partial, path, ec);
  if (ec) throw std::runtime_error("Cannot rename '" + partial + "' to '" + path + "' (" + ec.message() + ").");
}

// The two error files of a flight (see the top of this file).
void WriteErrorFiles(const std::filesystem::path& dir, const doe::IngestedFlight& f) {
  WriteCsvAtomically((dir / (f.name + ".at_vo_times.csv")).string(),
                     "t,vo_row,vo_x,vo_y,vo_z,mocap_x,mocap_y,mocap_z,err_x,err_y,err_z", [&](std::ofstream& out) {
                       for (Eigen::Index i = 0; i < f.t.size(); ++i) {
                         out << std::setprecision(17) << f.t[i] << ',' << f.vo_index[static_cast<std::size_t>(i)]
                             << std::setprecision(12);
                         for (const Eigen::MatrixX3d* m : {&f.vo, &f.mocap, &f.error}) {
                           for (int a = 0; a < 3; ++a) out << ',' << (*m)(i, a);
                         }
                         out << '\n';
                       }
                     });
  WriteCsvAtomically((dir / (f.name + ".analysed.csv")).string(), "t,vo_x,vo_y,vo_z,err_x,err_y,err_z,interpolated",
                     [&](std::ofstream& out) {
                       for (Eigen::Index i = 0; i < f.analysed_t.size(); ++i) {
                         out << std::setprecision(17) << f.analysed_t[i] << std::setprecision(12);
                         for (const Eigen::MatrixX3d* m : {&f.analysed_vo, &f.analysed_error}) {
                           for (int a = 0; a < 3; ++a) out << ',' << (*m)(i, a);
                         }
                         out << ',' << (f.analysed_interpolated[static_cast<std::size_t>(i)] ? 1 : 0) << '\n';
                       }
                     });
}

// The series of a flight's trajectory figures (results/trajectory_figures.h): every pair.
results::FlightTrajectory TrajectoryOf(const doe::IngestedFlight& f) {
  results::FlightTrajectory t;
  t.name = f.name;
  t.t = f.t;
  t.estimate = f.vo;
  t.ground_truth = f.mocap;
  t.alignment = estimation::AlignmentKindName(f.alignment.kind);
  for (const estimation::RelativeError& e : f.trajectory.rpe) {
    t.rpe.push_back({e.length, e.translation_errors, e.rotation_errors_deg});
  }
  return t;
}

std::string Levels(const doe::Design& design, const doe::DesignRun& run) {
  std::string s;
  for (std::size_t i = 0; i < design.factors.size(); ++i) {
    s += (s.empty() ? "" : " ") + design.factors[i].name + "=" + run.levels[i].label;
  }
  return s;
}

std::string Fixed(double v, int digits) {
  if (!std::isfinite(v)) return "-";
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

std::string Scientific(double v) {
  if (!std::isfinite(v)) return "-";
  std::ostringstream s;
  s << std::scientific << std::setprecision(2) << v;
  return s.str();
}

// Before the analysis: no file analyze writes in `dir` may be (or link to) the manifest or a log
// it reads — `--out logs` with a flight's log at logs/results.h5 would be overwritten.
void RefuseOutputsOverInputs(const std::filesystem::path& dir, const doe::Manifest& manifest,
                             const po::variables_map& vm) {
  const std::vector<InputFile> inputs = ManifestInputs(manifest, vm["manifest"].as<std::string>());
  std::vector<std::string> outputs = {(dir / "results.h5").string()};
  if (!vm["no-report"].as<bool>()) outputs.push_back((dir / "report.html").string());
  if (vm["write-errors"].as<bool>()) {
    for (const doe::ManifestFlight& f : manifest.flights) {
      for (const char* suffix : {".at_vo_times.csv", ".analysed.csv"}) {
        outputs.push_back((dir / "errors" / (f.name + suffix)).string());
      }
    }
  }
  for (const std::string& output : outputs) RefuseOutputOverInputs("--out", output, inputs);
}

}  // namespace

int RunAnalyzeCommand(const std::vector<std::string>& args, std::ostream& out) {
  po::options_description desc(
      "vodoe analyze MANIFEST [options]\n"
      "Analyses a campaign of real flights — VO and motion-capture logs listed in a manifest — as vodoe run "
      "analyses simulated ones: VO error = VO − MOCAP, noise-term fits, models, ANOVA, report");
  desc.add_options()("manifest", po::value<std::string>()->required(), "campaign manifest (YAML)")(
      "out", po::value<std::string>(), "output directory (default: vodoe-out/<manifest name>)")(
      "no-report", po::bool_switch(), "do not write report.html")(
      "write-errors", po::bool_switch(),
      "also write DIR/errors/<flight>.at_vo_times.csv (t, VO, MOCAP, VO − MOCAP per pair) and "
      "<flight>.analysed.csv (the series the noise analysis used, with a column marking interpolated samples)")(
      "threads", po::value<int>()->default_value(0), "OpenMP threads over flights (0: all cores); no result depends on it");
  const std::vector<std::string> formats = {"table", "json"};
  AddFormatOption(desc, formats);
  po::variables_map vm;
  if (!ParseCommandLine(args, desc, {"manifest"}, vm, out)) return 0;
  const OutputFormat format = ParseFormat(vm, formats);

  const doe::Manifest manifest = doe::LoadManifestFile(vm["manifest"].as<std::string>());
  const int threads = ThreadsOption(vm);
  namespace fs = std::filesystem;
  const fs::path dir = vm.count("out") ? fs::path(vm["out"].as<std::string>()) : fs::path("vodoe-out") / manifest.name;
  RefuseOutputsOverInputs(dir, manifest, vm);
  doe::LoggedCampaign campaign = doe::AnalyzeLoggedCampaignDetailed(manifest, threads);
  doe::CampaignResults& results = campaign.results;
  results.vodoe_version = kVodoeVersion;

  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("Cannot create the output directory '" + dir.string() + "' (" + ec.message() + ").");
  const std::string results_path = (dir / "results.h5").string();
  results::WriteCampaignHdf5(results_path, results);
  std::string report_path;
  if (!vm["no-report"].as<bool>()) {
    results::ReportOptions report;
    report.alpha = manifest.analysis.anova.alpha;
    report.title = "vodoe logged campaign: " + manifest.name;
    report.threads = threads;
    for (const doe::IngestedFlight& f : campaign.flights) report.trajectories.push_back(TrajectoryOf(f));
    report_path = results::WriteReport(results, dir.string(), report);
  }
  std::string errors_dir;
  if (vm["write-errors"].as<bool>()) {
    errors_dir = (dir / "errors").string();
    fs::create_directories(errors_dir, ec);
    if (ec) throw std::runtime_error("Cannot create the directory '" + errors_dir + "' (" + ec.message() + ").");
    for (const doe::IngestedFlight& f : campaign.flights) WriteErrorFiles(fs::path(errors_dir), f);
  }

  const double alpha = manifest.analysis.anova.alpha;
  const doe::Design& design = results.design;
  const bool has_design = doe::HasDesign(manifest);
  const std::vector<doe::PooledStatistic> pooled_statistics = doe::PoolFlights(results.flights, results.noise_model);
  if (format == OutputFormat::kJson) {
    nlohmann::ordered_json j;
    j["manifest"] = manifest.name;
    nlohmann::ordered_json flights = nlohmann::ordered_json::array();
    for (std::size_t k = 0; k < campaign.flights.size(); ++k) {
      const doe::IngestedFlight& f = campaign.flights[k];
      const doe::FlightResult& r = results.flights[k];
      const doe::DesignRun& run = design.runs[k];
      nlohmann::ordered_json levels = nlohmann::ordered_json::object();
      for (std::size_t i = 0; i < design.factors.size(); ++i) levels[design.factors[i].name] = run.levels[i].label;
      nlohmann::ordered_json rotation = nlohmann::ordered_json::array();
      for (int i = 0; i < 3; ++i) {
        rotation.push_back({f.alignment.rotation(i, 0), f.alignment.rotation(i, 1), f.alignment.rotation(i, 2)});
      }
      nlohmann::ordered_json ate = Stats(f.trajectory.ate);
      ate["pairs"] = f.trajectory.ate.count;
      nlohmann::ordered_json rot = Stats(f.trajectory.rotation_deg);
      rot["pairs"] = f.trajectory.rotation_deg.count;
      nlohmann::ordered_json rpe = nlohmann::ordered_json::array();
      for (const estimation::RelativeError& e : f.trajectory.rpe) {
        rpe.push_back({{"length", e.length},
                       {"pairs", e.translation.count},
                       {"trans", Stats(e.translation)},
                       {"trans_perc", Stats(e.translation_percent)},
                       {"rot_deg", Stats(e.rotation_deg)}});
      }
      nlohmann::ordered_json evo_rpe = nlohmann::ordered_json::array();
      for (const estimation::RelativePoseErrorResult& e : f.trajectory.evo_rpe) {
        nlohmann::ordered_json entry = {{"delta", e.options.delta},
                                        {"delta_unit", estimation::DeltaUnitName(e.options.unit)},
                                        {"all_pairs", e.options.all_pairs},
                                        {"pairs_from_reference", e.options.pairs_from_reference},
                                        {"delta_tol", e.options.relative_tolerance},
                                        {"relation", estimation::PoseRelationName(e.relation)},
                                        {"unit", estimation::PoseRelationUnit(e.relation)},
                                        {"pairs", e.statistics.count}};
        entry.update(Stats(e.statistics));
        evo_rpe.push_back(entry);
      }
      nlohmann::ordered_json n = nlohmann::ordered_json::array(), n_se = nlohmann::ordered_json::array();
      for (int a = 0; a < doe::kAxes; ++a) {
        n.push_back(Finite(r.noise[a].fit.n));
        n_se.push_back(Finite(r.noise[a].se.n));
      }
      nlohmann::ordered_json fits = nlohmann::ordered_json::array();
      for (int a = 0; a < doe::kAxes; ++a) {
        const doe::AxisNoiseResult& x = r.noise[a];
        const std::string warning = estimation::NoiseFitWarning(x.model, x.reduced_chi2, x.misfit_threshold, x.point_misfit, x.worst_point_ratio, x.worst_point_tau);
        nlohmann::ordered_json bound = {{"N", (x.at_bound & estimation::kBoundN) != 0},
                                        {"K", (x.at_bound & estimation::kBoundK) != 0},
                                        {"T_B", (x.at_bound & estimation::kBoundTB) != 0},
                                        {"Q_B", (x.at_bound & estimation::kBoundQB) != 0},
                                        {"R", (x.at_bound & estimation::kBoundR) != 0}};
        nlohmann::ordered_json entry = {{"model", estimation::NoiseModelName(x.model)},
                                        {"reduced_chi2", Finite(x.reduced_chi2)},
                                        {"misfit_threshold", Finite(x.misfit_threshold)},
                                        {"misfit", x.misfit},
                                        {"warning", warning.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(warning)},
                                        {"at_bound", bound}};
        if (manifest.analysis.noise_model == estimation::NoiseModelKind::kAuto) {
          entry["aicc"] = {{"nk", Finite(x.aicc[0])}, {"nkgm", Finite(x.aicc[1])}, {"nkgmr", Finite(x.aicc[2])}};
        }
        fits.push_back(entry);
      }
      flights.push_back({{"name", f.name},
                         {"run", r.run},
                         {"design_point", r.design_point},
                         {"replicate", r.replicate},
                         {"levels", levels},
                         {"vo_path", f.vo_path},
                         {"mocap_path", f.mocap_path},
                         {"vo_rows", f.vo_rows},
                         {"mocap_rows", f.mocap_rows},
                         {"time_offset", f.time_offset},
                         {"associated", f.associated},
                         {"dropped", {{"outside", f.dropped_outside}, {"in_gap", f.dropped_in_gap}, {"unmatched", f.dropped_unmatched}}},
                         {"largest_mocap_interval", f.largest_mocap_interval},
                         {"timing",
                          {{"median_rate_hz", f.timing.median_rate_hz},
                           {"mean_rate_hz", f.timing.mean_rate_hz},
                           {"max_relative_deviation", f.timing.max_relative_deviation}}},
                         {"resampled", f.resampled},
                         {"rate_hz", f.rate_hz},
                         {"samples", r.vo_samples},
                         {"alignment",
                          {{"kind", estimation::AlignmentKindName(f.alignment.kind)},
                           {"rotation", rotation},
                           {"translation", {f.alignment.translation.x(), f.alignment.translation.y(), f.alignment.translation.z()}},
                           {"scale", f.alignment.scale},
                           {"rms", f.alignment.rms}}},
                         {"vo_format", doe::LogFormatName(f.vo_format)},
                         {"mocap_format", doe::LogFormatName(f.mocap_format)},
                         {"duplicates", {{"vo", f.vo_duplicates}, {"mocap", f.mocap_duplicates}}},
                         {"aligned_on", f.aligned_on},
                         {"ate", ate},
                         {"rotation_ape_deg", rot},
                         {"sim3_scale", Finite(f.trajectory.sim3_scale)},
                         {"interpolated_fraction", f.trajectory.interpolated_fraction},
                         {"repeated_times_left_out", f.repeated_times_left_out},
                         {"rpe", rpe},
                         {"evo_rpe", evo_rpe},
                         {"notes", f.notes},
                         {"N", n},
                         {"N_se", n_se},
                         {"fit", fits},
                         {"ident_ok", r.ident.ok},
                         {"ident_error", r.ident.error}});
    }
    j["flights"] = flights;
    nlohmann::ordered_json responses = nlohmann::ordered_json::array();
    if (!results.anova.empty()) {
      for (const doe::ResponseAnova& a : results.anova[0].responses) {
        nlohmann::ordered_json significant = nlohmann::ordered_json::array();
        for (const auto& row : a.sources) {
          if (row.p < alpha) significant.push_back(row.name);
        }
        responses.push_back({{"response", a.response}, {"ok", a.ok}, {"error", a.error}, {"significant", significant}});
      }
    }
    nlohmann::ordered_json pooled = nlohmann::ordered_json::array();
    for (const doe::PooledStatistic& p : pooled_statistics) {
      pooled.push_back({{"quantity", p.name},
                        {"unit", p.unit},
                        {"flights", p.flights},
                        {"mean", Finite(p.mean)},
                        {"sd", Finite(p.sd)},
                        {"min", Finite(p.min)},
                        {"max", Finite(p.max)}});
    }
    j["pooled"] = pooled;
    nlohmann::ordered_json cells = nlohmann::ordered_json::array();
    if (has_design) {
      for (const doe::PooledCell& c : doe::PoolCells(results)) {
        nlohmann::ordered_json names = nlohmann::ordered_json::array(), statistics = nlohmann::ordered_json::array();
        for (std::size_t i : c.flights) names.push_back(doe::FlightName(results.flights[i]));
        for (const doe::PooledStatistic& p : c.statistics) {
          statistics.push_back({{"quantity", p.name}, {"unit", p.unit}, {"flights", p.flights}, {"mean", Finite(p.mean)},
                                {"sd", Finite(p.sd)}, {"min", Finite(p.min)}, {"max", Finite(p.max)}});
        }
        cells.push_back({{"design_point", c.design_point}, {"levels", c.levels}, {"flights", names}, {"pooled", statistics}});
      }
    }
    j["pooled_cells"] = cells;
    if (has_design) {
      j["anova"] = {{"model", results.anova_model},
                    {"sstype", manifest.analysis.anova.sstype},
                    {"alpha", alpha},
                    {"responses", responses}};
    } else {
      j["anova"] = nullptr;  // trials of one condition: no design, no ANOVA
    }
    j["paths"] = {{"out", dir.string()},
                  {"results", results_path},
                  {"report", report_path.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(report_path)},
                  {"errors", errors_dir.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(errors_dir)}};
    out << j.dump(2) << "\n";
    return 0;
  }

  out << "vodoe analyze: " << manifest.name << ", " << campaign.flights.size() << " logged flight"
      << (campaign.flights.size() == 1 ? "" : "s") << (has_design ? "" : " without a design (one condition)")
      << ", preset " << doe::IngestPresetName(manifest.ingest.preset) << ": alignment "
      << estimation::AlignmentKindName(manifest.ingest.alignment) << ", association "
      << estimation::AssociationMethodName(manifest.ingest.association.method);
  if (manifest.ingest.association.method != estimation::AssociationMethod::kInterpolate) {
    out << " (max difference " << manifest.ingest.association.max_difference << " s)";
  }
  out << ", duplicate times " << doe::DuplicateTimesName(manifest.ingest.duplicate_times) << "\n\n";
  std::size_t name_width = 6, level_width = 6;
  for (std::size_t k = 0; k < campaign.flights.size(); ++k) {
    name_width = std::max(name_width, campaign.flights[k].name.size());
    level_width = std::max(level_width, Levels(design, design.runs[k]).size());
  }
  out << std::left << std::setw(static_cast<int>(name_width)) << "flight" << "  " << std::setw(static_cast<int>(level_width))
      << "levels" << std::right << "  " << std::setw(7) << "samples" << "  " << std::setw(7) << "rate Hz" << "  "
      << std::setw(7) << "dropped" << "  " << std::setw(9) << "resampled" << "  " << std::setw(10) << "align RMS"
      << "  " << std::setw(9) << "ATE RMSE" << "  " << std::setw(9) << "N_x" << "  " << std::setw(9) << "N_y" << "  "
      << std::setw(9) << "N_z" << "\n";
  for (std::size_t k = 0; k < campaign.flights.size(); ++k) {
    const doe::IngestedFlight& f = campaign.flights[k];
    const doe::FlightResult& r = results.flights[k];
    out << std::left << std::setw(static_cast<int>(name_width)) << f.name << "  "
        << std::setw(static_cast<int>(level_width)) << Levels(design, design.runs[k]) << std::right << "  "
        << std::setw(7) << r.vo_samples << "  " << std::setw(7) << Fixed(f.rate_hz, 2) << "  " << std::setw(7)
        << (f.dropped_outside + f.dropped_in_gap + f.dropped_unmatched) << "  " << std::setw(9)
        << (f.resampled ? "yes" : "no") << "  " << std::setw(8) << Fixed(f.alignment.rms * 1e3, 2) << "mm"
        << "  " << std::setw(7) << Fixed(f.trajectory.ate.rmse * 1e3, 2) << "mm";
    for (int a = 0; a < doe::kAxes; ++a) {
      out << "  " << std::setw(9)
          << ((r.noise[a].at_bound & estimation::kBoundN) ? std::string("0 (bound)") : Scientific(r.noise[a].fit.n));
    }
    out << "\n";
  }
  out << "\nN in m/sqrt(Hz); align RMS = RMS of VO − MOCAP over the pairs the alignment was fitted on; ATE RMSE over "
         "every pair; dropped = VO samples outside the MOCAP span, in MOCAP gaps or unmatched\n";
  out << "\nTrajectory error (" << estimation::AlignmentKindName(manifest.ingest.alignment) << " alignment"
      << (manifest.ingest.align_seconds > 0.0 ? " on the first " + Fixed(manifest.ingest.align_seconds, 1) + " s" : std::string())
      << (manifest.ingest.align_frames > 0 ? " on the first " + std::to_string(manifest.ingest.align_frames) + " pair" +
                                                 (manifest.ingest.align_frames == 1 ? " (its orientation)" : "s")
                                           : std::string())
      << "): ATE in m as evo's APE statistics; rotation APE in deg (evo's angle_deg); scale = the Sim(3) "
         "alignment's scale on the same pairs (evo's scale correction); interp = share of the analysed series "
         "interpolated between VO samples; RPE over sub-trajectories of length L as rpg_trajectory_evaluation, "
         "mean translation error (m and % of L) and mean rotation error (deg)\n";
  out << std::left << std::setw(static_cast<int>(name_width)) << "flight" << std::right << "  " << std::setw(6) << "pairs"
      << "  " << std::setw(9) << "ATE rmse" << "  " << std::setw(9) << "mean" << "  " << std::setw(9) << "median" << "  "
      << std::setw(9) << "std" << "  " << std::setw(9) << "max" << "  " << std::setw(9) << "rot rmse" << "  "
      << std::setw(9) << "rot max" << "  " << std::setw(9) << "scale" << "  " << std::setw(6) << "interp"
      << "  RPE (L m: trans m, %, rot deg)\n";
  for (const doe::IngestedFlight& f : campaign.flights) {
    const estimation::ErrorStatistics& a = f.trajectory.ate;
    out << std::left << std::setw(static_cast<int>(name_width)) << f.name << std::right << "  " << std::setw(6) << a.count
        << "  " << std::setw(9) << Fixed(a.rmse, 5) << "  " << std::setw(9) << Fixed(a.mean, 5) << "  " << std::setw(9)
        << Fixed(a.median, 5) << "  " << std::setw(9) << Fixed(a.std, 5) << "  " << std::setw(9) << Fixed(a.max, 5) << "  "
        << std::setw(9) << Fixed(f.trajectory.rotation_deg.rmse, 4) << "  " << std::setw(9)
        << Fixed(f.trajectory.rotation_deg.max, 4) << "  " << std::setw(9) << Fixed(f.trajectory.sim3_scale, 5) << "  "
        << std::setw(5) << Fixed(100.0 * f.trajectory.interpolated_fraction, 0) << "%  ";
    if (f.trajectory.rpe.empty()) out << "-";
    for (std::size_t j = 0; j < f.trajectory.rpe.size(); ++j) {
      const estimation::RelativeError& e = f.trajectory.rpe[j];
      out << (j ? "; " : "") << Fixed(e.length, 2) << ": " << Fixed(e.translation.mean, 4) << ", "
          << Fixed(e.translation_percent.mean, 2) << ", " << Fixed(e.rotation_deg.mean, 3);
    }
    out << "\n";
  }
  bool any_evo_rpe = false;
  for (const doe::IngestedFlight& f : campaign.flights) any_evo_rpe = any_evo_rpe || !f.trajectory.evo_rpe.empty();
  if (any_evo_rpe) {
    out << "\nRelative pose error as evo_rpe (ingest.evo_rpe: pairs by delta in frames f or metres m, on the aligned poses)\n";
    out << std::left << std::setw(static_cast<int>(name_width)) << "flight" << std::right << "  " << std::setw(14) << "delta"
        << "  " << std::left << std::setw(26) << "relation" << std::right << "  " << std::setw(6) << "pairs" << "  "
        << std::setw(10) << "rmse" << "  " << std::setw(10) << "mean" << "  " << std::setw(10) << "median" << "  "
        << std::setw(10) << "std" << "  " << std::setw(10) << "max" << "\n";
    for (const doe::IngestedFlight& f : campaign.flights) {
      for (const estimation::RelativePoseErrorResult& e : f.trajectory.evo_rpe) {
        std::ostringstream delta;
        delta << e.options.delta << " " << estimation::DeltaUnitName(e.options.unit) << (e.options.all_pairs ? " all" : "")
              << (e.options.pairs_from_reference ? " ref" : "");
        const std::string unit = estimation::PoseRelationUnit(e.relation);
        const estimation::ErrorStatistics& st = e.statistics;
        out << std::left << std::setw(static_cast<int>(name_width)) << f.name << std::right << "  " << std::setw(14)
            << delta.str() << "  " << std::left << std::setw(26)
            << (std::string(estimation::PoseRelationName(e.relation)) + (unit.empty() ? "" : " [" + unit + "]")) << std::right
            << "  " << std::setw(6) << st.count << "  " << std::setw(10) << Scientific(st.rmse) << "  " << std::setw(10)
            << Scientific(st.mean) << "  " << std::setw(10) << Scientific(st.median) << "  " << std::setw(10)
            << Scientific(st.std) << "  " << std::setw(10) << Scientific(st.max) << "\n";
      }
    }
  }
  for (std::size_t k = 0; k < campaign.flights.size(); ++k) {
    const doe::IngestedFlight& f = campaign.flights[k];
    if (f.alignment.kind != estimation::AlignmentKind::kNone) {
      const Eigen::AngleAxisd rotation(f.alignment.rotation);
      out << "note: " << f.name << ": VO → MOCAP " << estimation::AlignmentKindName(f.alignment.kind) << ": rotation "
          << Fixed(rotation.angle() * 180.0 / std::numbers::pi, 3) << " deg, translation [" << Fixed(f.alignment.translation.x(), 4)
          << ", " << Fixed(f.alignment.translation.y(), 4) << ", " << Fixed(f.alignment.translation.z(), 4) << "] m";
      if (f.alignment.kind == estimation::AlignmentKind::kSimilarity) out << ", scale " << Fixed(f.alignment.scale, 5);
      out << "\n";
    }
    if (f.resampled) {
      out << "note: " << f.name << ": the VO intervals deviate from their median by up to "
          << Fixed(100.0 * f.timing.max_relative_deviation, 0) << " % (largest " << Fixed(f.timing.largest_interval, 3)
          << " s): the error was resampled at " << Fixed(f.rate_hz, 3) << " Hz\n";
    }
    for (const std::string& note : f.notes) {
      // A note that is a warning is printed as one, with the flight's name after the word.
      const bool warning = note.rfind("warning: ", 0) == 0;
      out << (warning ? "warning: " : "note: ") << f.name << ": " << (warning ? note.substr(9) : note) << "\n";
    }
    for (int a = 0; a < doe::kAxes; ++a) {
      const doe::AxisNoiseResult& x = results.flights[k].noise[a];
      if (x.misfit) {
        out << "warning: " << f.name << ": axis " << doe::kAxisNames[a] << ": "
            << estimation::NoiseFitWarning(x.model, x.reduced_chi2, x.misfit_threshold, x.point_misfit, x.worst_point_ratio, x.worst_point_tau) << "\n";
      }
    }
    if (!results.flights[k].ident.ok) out << "note: " << f.name << ": identification failed: " << results.flights[k].ident.error << "\n";
  }
  out << "\nPooled over the " << results.flights.size() << " flight" << (results.flights.size() == 1 ? "" : "s")
      << (has_design ? "" : " (one condition)") << ": mean, sample sd, min, max\n";
  for (const doe::PooledStatistic& p : pooled_statistics) {
    out << "  " << std::left << std::setw(22) << (p.name + (p.unit.empty() ? "" : " [" + p.unit + "]")) << std::right
        << "  n " << std::setw(3) << p.flights << "  " << std::setw(10) << Scientific(p.mean) << "  " << std::setw(10)
        << Scientific(p.sd) << "  " << std::setw(10) << Scientific(p.min) << "  " << std::setw(10) << Scientific(p.max)
        << "\n";
  }
  if (has_design) {
    for (const doe::PooledCell& c : doe::PoolCells(results)) {
      if (c.flights.size() < 2) continue;
      out << "\nPooled over the " << c.flights.size() << " trials of cell " << c.levels << " (design point "
          << c.design_point << "): mean, sample sd, min, max\n";
      for (const doe::PooledStatistic& p : c.statistics) {
        if (p.flights == 0) continue;
        out << "  " << std::left << std::setw(22) << (p.name + (p.unit.empty() ? "" : " [" + p.unit + "]")) << std::right
            << "  n " << std::setw(3) << p.flights << "  " << std::setw(10) << Scientific(p.mean) << "  " << std::setw(10)
            << Scientific(p.sd) << "  " << std::setw(10) << Scientific(p.min) << "  " << std::setw(10) << Scientific(p.max)
            << "\n";
      }
    }
  }
  static const char* const kTypes[] = {"", "I", "II", "III"};
  if (!has_design) {
    out << "\nNo ANOVA: the flights are trials of one condition (no factor with two or more levels); list factors "
           "with their levels in the manifest to compare conditions\n";
  } else {
    out << "\nANOVA over the flights: " << results.anova_model << " model, Type " << kTypes[manifest.analysis.anova.sstype]
        << " sums of squares, significance level " << alpha << "\n";
  }
  bool no_error_df = false;
  if (has_design && !results.anova.empty()) {
    for (const doe::ResponseAnova& a : results.anova[0].responses) {
      std::string significant;
      for (const auto& row : a.sources) {
        if (row.p < alpha) significant += (significant.empty() ? "" : ", ") + row.name;
      }
      out << "  " << std::left << std::setw(14) << a.response << std::right << "  "
          << (a.ok ? (significant.empty() ? "-" : significant) : "not analysed: " + a.error) << "\n";
      no_error_df = no_error_df || (!a.ok && a.error.find("no degrees of freedom") != std::string::npos);
    }
  }
  if (no_error_df) {
    out << "hint: the manifest's analysis.anova.model chooses the model (auto, main, 2way or full); "
           "more flights per cell leave degrees of freedom for the error\n";
  }
  out << "\nwrote " << results_path;
  if (!report_path.empty()) out << " and " << report_path;
  if (!errors_dir.empty()) out << "; error series in " << errors_dir;
  out << "\n";
  return 0;
}

}  // namespace vodoe::cli
