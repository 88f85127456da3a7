// The analysis of a campaign of real flights (`vodoe analyze MANIFEST`): every flight of a
// manifest (doe/manifest.h) is ingested — its VO and MOCAP logs read, the MOCAP position
// associated with each VO time, the VO track aligned to the MOCAP frame over the whole flight,
// the VO error formed as VO − MOCAP (the thesis' definition: VO position minus the MOCAP
// "ground truth", sections 1.3.4–1.3.5), its timing checked and, when the frames are not uniform,
// resampled — and then analysed exactly as `vodoe run` analyses a simulated flight: the Allan
// variance and noise-term fit per axis (doe::AnalyzeAxisNoise), the PO-MOESP model from the VO
// position to the VO error (doe::IdentifyFlightModel), and the ANOVA of every response over
// the flights (doe::AnalyzeCampaigns), so that the results file and report are those of a
// simulated campaign with one Monte Carlo replicate.
//
//   Manifest m = LoadManifestFile("campaign.yaml");
//   LoggedCampaign c = AnalyzeLoggedCampaignDetailed(m);
//   results::WriteCampaignHdf5("out/results.h5", c.results);
//   c.flights[0].alignment.rms;  c.results.flights[0].noise[2].fit.n;
//
// The per-flight steps, in order:
//  1. read both logs (doe/flight_log.h);
//  2. associate (estimation/ingest/time_association.h) with the flight's time offset: VO times
//     the MOCAP cannot cover are dropped and counted;
//  3. align the associated VO positions onto the MOCAP positions with the manifest's alignment
//     (estimation/ingest/trajectory_alignment.h) — one transform for the whole flight, fitted on
//     every pair or on those of the first ingest.align_seconds (origin: the first VO pose put
//     onto the first MOCAP pose, evo's align_origin, which needs both logs' orientations);
//  4. error = aligned VO − MOCAP at each kept VO time; its norms give the ATE statistics, and the
//     VO and MOCAP poses (MOCAP orientation slerped as its position is interpolated) the rotation
//     APE (evo's angle) and the RPE at the manifest's sub-trajectory lengths
//     (estimation/ingest/trajectory_error.h) when both logs carry orientations; a Sim(3)
//     alignment on the alignment's pairs gives the scale (TrajectoryErrorResult::sim3_scale);
//  5. timing of the kept VO times (estimation/ingest/sample_timing.h) — one pair per time: with
//     duplicate_times keep_all the pairs of a repeated time count in step 4, the first of them
//     here —: when resampling applies, the error and the aligned VO position are interpolated
//     onto the grid at the median rate, and that is the analysis rate; otherwise the samples are
//     taken as they are at the mean rate F_s = (n_s − 1)/T (thesis eq. 1.3). The share of grid
//     samples that lie between VO samples is the flight's interpolated_fraction, warned about
//     above ingest.max_interpolated_fraction;
//  6. AnalyzeAxisNoise per axis at that rate and IdentifyFlightModel(u = aligned VO position,
//     y = error), as doe/flight_analysis.h does for a simulated flight.
//
// The runs: run k is the manifest's k-th flight (1-based), design_point the index of its level
// combination in the full factorial of the manifest's factors (standard order, first factor
// fastest, as BuildDesign numbers a full design; design_points is the full factorial's size),
// replicate the number of earlier flights at the same combination. One campaign (campaign 0).
// FlightResult: status "logged", truth_known = false and zero truth (there is no generator),
// duration = the span of the analysed VO times, tracking_rms = NaN (no reference trajectory),
// name = the manifest's flight name, trajectory = ATE and RPE, notes = the ingest notes.
//
// Notes, and what is refused (issue 14's "a VO log that is a 240 Hz MOCAP file"): a flight
// whose VO and MOCAP name one file, or whose VO error is exactly zero at every sample (the VO log
// is a copy of the MOCAP log), is refused — there is no VO error to analyse. A VO log sampled
// faster than its MOCAP log, or faster than 100 Hz, runs with a warning note printed in the
// table and stored with the flight: camera VO runs at 10–60 Hz and MOCAP at 100–360 Hz, so the
// logs are probably swapped or the VO path names a MOCAP file; but VIO estimators can publish at
// the IMU rate (200–400 Hz), so rate alone is not proof, and the analysis goes on. Also noted:
// repeated timestamps resolved by duplicate_times, VO samples the MOCAP could not cover, a
// MOCAP log that spans less than the VO log, and why the RPE was not computed.
//
// Gravity and posyaw: posyaw fits a yaw about one axis (z, or ingest.gravity's), which is right
// only when both frames have gravity along it. With gravity auto a warning note is added when a
// log is a KITTI pose file (camera frame: gravity along y), or when the MOCAP trajectory's motion
// is planar (least spread ≤ half the middle one, as a flight, a handheld camera at a desk or a car
// is) with its normal more than 30° from z; and with any setting when the rigid alignment of the
// same pairs tilts the vertical axis by more than 10° — the VO frame's vertical is then not the
// MOCAP's, which no yaw removes (TUM fr2/desk with ORB-SLAM: 62°, posyaw 1.96 m against rigid
// 8 mm). The checks fire on KITTI 00 and fr2/desk and not on EuRoC V1_02 or rpg's V1_02.
//
// A manifest without a design (HasDesign false) is analysed flight by flight as any other, with
// no ANOVA: a single flight, or trials of one condition.
//
// Why a bad flight is an error here and not a recorded status as in `vodoe run`: a simulated
// campaign of thousands of flights must not end because one replicate crashed, and the crash is
// itself a result; a logged flight that cannot be read, associated, aligned or Allan-analysed is
// a defect of the user's data or manifest that only the user can fix, and an analysis that
// silently left it out would change the design the ANOVA assumes. So a LoggedFlightError names
// the flight, the file and what was wrong. An identification that fails is still recorded
// (ident.ok = false), as for simulated flights: that is a finding about the data, not a defect.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "doe/campaign_result.h"
#include "doe/design.h"
#include "doe/manifest.h"
#include "doe/scenario.h"
#include "estimation/ingest/sample_timing.h"
#include "estimation/ingest/trajectory_alignment.h"

namespace vodoe::doe {

class LoggedFlightError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What the ingest of one flight did, and the series it produced.
struct IngestedFlight {
  std::string name;
  std::string vo_path, mocap_path;
  LogFormat vo_format = LogFormat::kTum, mocap_format = LogFormat::kTum;
  Eigen::Index vo_rows = 0, mocap_rows = 0;  // samples read from each log (after duplicate_times)
  Eigen::Index vo_duplicates = 0, mocap_duplicates = 0;  // lines dropped or merged by duplicate_times
  double vo_rate_hz = 0.0, mocap_rate_hz = 0.0;          // median rates of the logs as read
  double time_offset = 0.0;                  // s, added to the VO times
  // Association: VO samples kept, and dropped by reason (estimation::Association).
  Eigen::Index associated = 0;
  Eigen::Index dropped_outside = 0, dropped_in_gap = 0, dropped_unmatched = 0;
  double largest_mocap_interval = 0.0;       // s
  estimation::Alignment alignment;           // VO frame → MOCAP frame; rms = RMS over the pairs it was fitted on
  Eigen::Index aligned_on = 0;               // pairs the alignment was fitted on (all, or the first align_seconds)
  TrajectoryErrorResult trajectory;          // ATE over every pair, RPE
  std::vector<std::string> notes;            // one sentence each (see above)
  estimation::SampleTiming timing;           // of the associated VO times
  bool resampled = false;
  double rate_hz = 0.0;                      // the rate of the analysed series

  // One row per associated VO sample, on the MOCAP clock: the row of the VO log it came from,
  // the aligned VO position, the MOCAP position at that time, and the error VO − MOCAP (what
  // --write-errors writes).
  std::vector<Eigen::Index> vo_index;
  Eigen::VectorXd t;
  Eigen::MatrixX3d vo, mocap, error;
  // The series analysed: the rows above (the first of each repeated time), or their resampling
  // onto the uniform grid; analysed_interpolated says which of its samples lie between VO
  // samples (estimation::kInterpolatedWeight), their share is trajectory.interpolated_fraction.
  Eigen::VectorXd analysed_t;
  Eigen::MatrixX3d analysed_vo, analysed_error;
  std::vector<bool> analysed_interpolated;
  Eigen::Index repeated_times_left_out = 0;  // pairs at a time equal to the one before, not analysed
};

// Steps 1–5 for one flight of the manifest. Throws LoggedFlightError naming the flight and file.
IngestedFlight IngestFlight(const Manifest& manifest, const ManifestFlight& flight);

// Step 5 alone, on the pairs f.t, f.vo, f.error already formed: the repeated times left out,
// the timing measured, the resampling and the analysed_* series, with their notes — so that
// vodoe check analyses a simulated error on a logged flight's pairs as the logged one was.
// Throws LoggedFlightError starting with `label`.
void FormAnalysedSeries(const IngestSpec& spec, const std::string& label, IngestedFlight& f);

// The run sheet of the manifest's flights (see above) and a Scenario carrying the manifest's
// name, text, factors and analysis — what AnalyzeCampaigns and ResolveAnovaModel read.
Design LoggedDesign(const Manifest& manifest);
Scenario LoggedScenario(const Manifest& manifest);

struct LoggedCampaign {
  CampaignResults results;              // as `vodoe run` fills it; campaigns = 1
  std::vector<IngestedFlight> flights;  // in manifest order (results.flights[k] is flights[k])
};

// True when some factor of the manifest has two or more levels, so that the flights form a design
// and get an ANOVA (over those factors; one-level factors are constant and left out). Without one
// — no factors, or one level each: trials of one condition, or a single flight — every flight is
// analysed all the same, the results carry no ANOVA (anova_model "none") and the report none.
bool HasDesign(const Manifest& manifest);

// Every flight ingested and analysed, then the campaign ANOVA (when HasDesign). The flights are read and analysed
// on `threads` OpenMP threads (0: the OpenMP default); each is a pure function of its logs, so no
// result depends on the count. Throws LoggedFlightError for the first flight of the manifest that
// cannot be analysed (the same one on any thread count).
LoggedCampaign AnalyzeLoggedCampaignDetailed(const Manifest& manifest, int threads = 0);
CampaignResults AnalyzeLoggedCampaign(const Manifest& manifest, int threads = 0);

}  // namespace vodoe::doe
