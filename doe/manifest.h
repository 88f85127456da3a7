// A campaign manifest: the real flights of a campaign — for each, its VO log, its motion-capture
// log and the factor levels it was flown at — with the factors, how to ingest the logs and the
// analysis, read from a YAML file with the strict checks of a scenario file (doe/scenario.h).
// `vodoe analyze MANIFEST` (doe/logged_campaign.h) analyses it as `vodoe run` analyses a
// simulated campaign.
//
//   name: my-campaign                     # default: the file's stem
//   factors:                              # the syntax of a scenario's factors; optional: without
//     - {name: height, unit: m, levels: [1, 2]}   # factors (or with one level each) the flights are
//     - {name: yf, levels: ["no", "yes"]}         # trials of one condition and get no ANOVA
//   ingest:                               # every key optional; these are the defaults (preset thesis)
//     preset: thesis                      # thesis | evo | rpg: the defaults of the keys below (see IngestPreset)
//     format: tum                         # tum | euroc | kitti | csv: of every log without its own
//     columns: {t: t, x: x, y: y, z: z}   # csv: header names (also qx, qy, qz, qw: the orientation)
//     duplicate_times: keep_first         # keep_first | keep_last | keep_all | average | error (doe/flight_log.h)
//     time_offset: 0.0                    # s, added to the VO times (VO clock → MOCAP clock)
//     alignment: none                     # none | translation | rigid (se3) | similarity (sim3) | posyaw | origin
//     align_seconds: 0                    # s: fit the alignment on the first N s only; 0 = whole flight
//     align_frames: 0                     # or on the first N pairs (evo --n_to_align, rpg align_num_frames);
//                                         # 1 = the first pose, with its orientation (rpg's single-frame se3 / posyaw)
//     association: interpolate            # interpolate | nearest (TUM associate.py, rpg) | evo (evo's sync)
//     max_difference: 0.02                # s, nearest and evo: largest time difference of a pair
//     max_gap: 0.1                        # s, interpolate: longest MOCAP interval bridged
//     gravity: auto                       # auto | x | y | z | -x | -y | -z: the axis gravity is along
//     resample: auto                      # auto | always | never (estimation/ingest/sample_timing.h)
//     resample_tolerance: 0.5             # auto: largest relative interval deviation kept as is
//     max_interpolated_fraction: 0.25     # warn when more of the analysed series is interpolated
//     refuse_interpolated_fraction: 0.5   # refuse the flight's noise analysis above this (1 = never)
//     rpe_lengths: auto                   # m: sub-trajectory lengths of the RPE; auto = 10 … 50 % of the path
//     rpe_max_length_difference: 0.2      # fraction of a length (rpg's max_dist_diff)
//     evo_rpe:                            # evo_rpe's relative pose error; absent = not computed; a list for several deltas
//       - {delta: 1, delta_unit: f, relations: [trans_part, angle_deg], all_pairs: false, delta_tol: 0.1,
//          pairs_from_reference: false}   # evo -d, -u (f | m), -r (any of evo's 7 words), --all_pairs, -t
//   analysis: {...}                       # as a scenario's (doe/analysis_spec.h)
//   flights:
//     - {name: run01, vo: logs/run01_vo.txt, mocap: logs/run01_mocap.txt,
//        levels: {height: 1, yf: "no"}, time_offset: 0.013}   # time_offset: this flight's own
//     - name: run02                       # a log as a mapping: its own format (and KITTI times)
//       vo: {path: logs/run02/00.txt, format: kitti, times: logs/run02/times.txt}
//       mocap: {path: logs/run02/data.csv, format: euroc}
//       levels: {height: 2, yf: "no"}
//
//   Manifest m = LoadManifestFile("campaign.yaml");
//   m.flights[0].vo_path;                 // resolved against the manifest's directory
//
// Why alignment defaults to none: the thesis logged VO and MOCAP in one East-North-Up frame
// (section 1.3.5), and any alignment fitted over the flight also absorbs the part of the VO
// error that looks like a rigid motion (its mean, a slow rotation of the drift), which changes
// the error being analysed; choose rigid (or similarity for monocular VO) only when the frames
// really differ. The printed alignment RMS shows when they do.
//
// Errors are ScenarioErrors "file:line:column: key: message"; unknown keys are errors. Every
// flight names every factor with one of its levels (no levels: mapping without factors); flight names are unique and usable as file
// names (letters, digits, '_', '-', '.').
#pragma once

#include <string>
#include <vector>

#include "doe/analysis_spec.h"
#include "doe/factor.h"
#include "doe/flight_log.h"
#include "estimation/ingest/relative_pose_error.h"
#include "estimation/ingest/sample_timing.h"
#include "estimation/ingest/time_association.h"
#include "estimation/ingest/trajectory_alignment.h"

namespace vodoe::doe {

// The defaults of the association, its tolerance, the duplicate rule and the alignment, set
// together so that the trajectory errors are those of a peer tool; any of these keys given in
// the manifest overrides its preset value.
//   thesis (default)  interpolate, max_gap 0.1 s, keep_first, alignment none — the thesis' setup
//                     (one frame, MOCAP interpolated to the VO times), right for the noise analysis;
//   evo               association evo, max_difference 0.01 s, keep_all, alignment rigid — what
//                     `evo_ape REF EST -a` computes (evo v1.36.5: sync.associate_trajectories with
//                     its default t_max_diff, readers that keep every row, Umeyama SE(3)); add
//                     `alignment: similarity` for `-as`, `none` for no -a;
//   rpg               association nearest, max_difference 0.02 s, keep_all, alignment similarity
//                     — rpg_trajectory_evaluation's defaults (associate_timestamps.py with
//                     max_diff 0.02 and uniqueness, np.loadtxt keeps every row, align_type sim3);
//                     its eval_cfg.yaml align_type se3 / posyaw is `alignment: rigid` / `posyaw`.
// evo and rpg also set refuse_interpolated_fraction 1 (warn, never refuse): their trajectory
// figures use the pairs as logged, and public estimates with timestamp jitter and a dropped frame
// (TUM fr1/xyz with RGBD-SLAM: 90 % of the resampled grid between samples) are what they are for;
// the noise analysis of such a log then runs with the interpolation warning.
enum class IngestPreset { kThesis, kEvo, kRpg };
const char* IngestPresetName(IngestPreset preset);

// The `ingest:` section: how the logs of every flight are read and turned into a VO error.
struct IngestSpec {
  IngestPreset preset = IngestPreset::kThesis;
  LogFormat format = LogFormat::kTum;  // of every log that does not name its own
  LogColumns columns;                  // csv: the header names of t, x, y, z (and qx, qy, qz, qw)
  // Repeated timestamps in a log: keep_first (evo and the TUM tools accept such files; every
  // drop is counted in the flight's notes), average, or error (doe/flight_log.h).
  DuplicateTimes duplicate_times = DuplicateTimes::kKeepFirst;
  // interpolate (default) or nearest; time_offset 0 s (the default of every flight; a flight's
  // own time_offset replaces it); max_gap 0.1 s; max_difference 0.02 s
  // (estimation/ingest/time_association.h).
  estimation::AssociationOptions association;
  // none: the thesis' single frame (see above). rigid costs nothing more but changes the error.
  estimation::AlignmentKind alignment = estimation::AlignmentKind::kNone;
  // s: fit the alignment on the associated samples of the first align_seconds of the flight only
  // (rpg's align_num_frames, evo's --n_to_align, in time), and apply it to the whole flight, so
  // that the drift after it stays in the error; 0 = every sample.
  double align_seconds = 0.0;
  // Fit the alignment on the first align_frames associated pairs (evo's --n_to_align, rpg's
  // align_num_frames; exclusive with align_seconds); 0 = every pair. 1 is rpg's single-frame
  // alignment, which uses the first poses' orientations: rigid puts the first VO pose onto the
  // first MOCAP pose (= alignment origin), posyaw the yaw between the first orientations, translation
  // the first positions; similarity needs 2 or more (estimation/ingest/first_pose_alignment.h).
  int align_frames = 0;
  // The RPE (estimation/ingest/trajectory_error.h): sub-trajectory lengths in m; empty = rpg's
  // default, 10, 20, 30, 40, 50 % of the path length of the whole MOCAP log as read (as rpg takes
  // its raw ground truth), each truncated to cm; the MOCAP noise adds to that path (0.2 mm white
  // at 240 Hz: ~0.1 m/s), so name lengths for noisy high-rate logs. Computed only when both logs
  // carry orientations.
  std::vector<double> rpe_lengths;
  double rpe_max_length_difference = 0.2;
  // evo_rpe's relative pose errors (estimation/ingest/relative_pose_error.h): per entry the pairs
  // of one delta setting and the errors of each of its pose relations, on the aligned poses;
  // computed only when both logs carry orientations. Empty: none.
  struct EvoRpe {
    estimation::RelativePoseErrorOptions options;
    std::vector<estimation::PoseRelation> relations = {estimation::PoseRelation::kTranslationPart,
                                                       estimation::PoseRelation::kAngleDeg};
  };
  std::vector<EvoRpe> evo_rpe;
  // auto: resample onto a uniform grid at the median rate only when an interval deviates from
  // the median by more than resample_tolerance (dropped frames, MOCAP gaps); jitter below it is
  // left alone, since interpolation would smooth white noise (estimation/ingest/sample_timing.h).
  estimation::ResamplePolicy resample = estimation::ResamplePolicy::kAuto;
  double resample_tolerance = 0.5;
  // A warning when more than this fraction of the analysed (resampled) series lies between VO
  // samples rather than on one (doe/logged_campaign.h, interpolated_fraction): such a series is
  // mostly the resampler's straight lines, whose Allan variance at short τ is not the VO's.
  double max_interpolated_fraction = 0.25;
  // Above this fraction the flight's noise analysis is refused (LoggedFlightError naming the
  // fraction, the rate and the largest gap): a series that is more interpolated than logged — a
  // keyframe log at 2.8–3.7 Hz with gaps up to 2 s resampled at its median rate — has the Allan
  // variance of the resampler's straight lines at every short τ, not a biased VO figure. 1 never
  // refuses; `resample: never` takes the samples as they are instead (doe/logged_campaign.h).
  double refuse_interpolated_fraction = 0.5;
  // The axis of the logs' frames that gravity is along: 0, 1, 2 for x, y, z (the sign does not
  // matter here), or −1 (`auto`): stated by a KITTI log's format (its camera frame has y down),
  // else estimated from the MOCAP trajectory's motion. posyaw yaws about this axis when it is
  // stated, and is warned about when gravity is not along its axis (doe/logged_campaign.h).
  int gravity_axis = -1;
};

// One log of a flight: `vo: PATH` or `vo: {path: PATH, format: F, times: PATH}`.
struct LogSpec {
  std::string path;        // as resolved against the manifest's directory
  LogFormat format = LogFormat::kTum;  // its own format:, or ingest.format
  std::string times_path;  // kitti: the times file (resolved); required for kitti
};

struct ManifestFlight {
  std::string name;
  LogSpec vo, mocap;
  std::string vo_path, mocap_path;  // = vo.path, mocap.path
  std::vector<int> level_index;     // per factor of the manifest: index into Factor::labels
  double time_offset = 0.0;         // s: the flight's time_offset, or ingest.time_offset
  std::string where;                // "file:line:column" of the flight's entry, for messages
};

struct Manifest {
  std::string name;
  std::string description;
  std::string source;      // the file name, for messages
  std::string text;        // the YAML as read, stored with the results for provenance
  std::string directory;   // the relative log paths are resolved against it
  std::vector<Factor> factors;
  IngestSpec ingest;
  AnalysisSpec analysis;
  std::vector<ManifestFlight> flights;
};

Manifest LoadManifestFile(const std::string& path);
// `directory` resolves the relative log paths ("" = the working directory).
Manifest LoadManifestText(const std::string& text, const std::string& source, const std::string& directory);

}  // namespace vodoe::doe
