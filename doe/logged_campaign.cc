#include "doe/logged_campaign.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <map>
#include <sstream>
#include <vector>

#include <omp.h>

#include "doe/campaign_runner.h"
#include "doe/flight_analysis.h"
#include "doe/flight_log.h"
#include "estimation/ingest/time_association.h"

namespace vodoe::doe {
namespace {

std::string Number(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

std::string FlightLabel(const ManifestFlight& f) { return "Flight '" + f.name + "' (" + f.where + ")"; }

// The fewest associated samples a flight may have: the Allan fit needs several octaves and the
// identification block rows; AnalyzeAxisNoise reports its own, larger, need.
constexpr Eigen::Index kMinimumSamples = 16;

}  // namespace

namespace {

PoseLog ReadLog(const Manifest& manifest, const ManifestFlight& flight, const LogSpec& log) {
  PoseLogOptions o;
  o.format = log.format;
  o.columns = manifest.ingest.columns;
  o.times_path = log.times_path;
  o.duplicate_times = manifest.ingest.duplicate_times;
  try {
    return ReadPoseLog(log.path, o);
  } catch (const LogFormatError& e) {
    throw LoggedFlightError(FlightLabel(flight) + ": " + e.what());
  }
}

double MedianRate(const Eigen::VectorXd& t) {
  if (t.size() < 2) return 0.0;
  std::vector<double> dt(static_cast<std::size_t>(t.size() - 1));
  for (Eigen::Index i = 0; i + 1 < t.size(); ++i) dt[static_cast<std::size_t>(i)] = t[i + 1] - t[i];
  std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2), dt.end());
  const double median = dt[dt.size() / 2];
  return median > 0.0 ? 1.0 / median : 0.0;
}

std::string DuplicateNote(const std::string& which, const PoseLog& log, DuplicateTimes policy) {
  std::string lines;
  for (int l : log.duplicate_lines) lines += (lines.empty() ? "" : ", ") + std::to_string(l);
  if (log.duplicates > static_cast<Eigen::Index>(log.duplicate_lines.size())) lines += ", …";
  return "the " + which + " log " + log.source + " repeats " + std::to_string(log.duplicates) + " timestamp" +
         (log.duplicates == 1 ? "" : "s") + " (line" + (log.duplicates == 1 ? " " : "s ") + lines + "): " +
         (policy == DuplicateTimes::kAverage ? "averaged into the first line of each repeat"
                                             : "kept the first line of each, dropped " + std::to_string(log.duplicates)) +
         " (ingest.duplicate_times: " + DuplicateTimesName(policy) + ")";
}

// The MOCAP orientation at each associated VO time, slerped between the samples around it.
std::vector<Eigen::Quaterniond> AssociatedOrientations(const PoseLog& mocap, const estimation::Association& a) {
  std::vector<Eigen::Quaterniond> q;
  q.reserve(a.mocap_row.size());
  for (std::size_t k = 0; k < a.mocap_row.size(); ++k) {
    const auto j = static_cast<std::size_t>(a.mocap_row[k]);
    const double w = a.mocap_weight[k];
    q.push_back(w == 0.0 ? mocap.orientation[j] : mocap.orientation[j].slerp(w, mocap.orientation[j + 1]));
  }
  return q;
}

}  // namespace

IngestedFlight IngestFlight(const Manifest& manifest, const ManifestFlight& flight) {
  const IngestSpec& spec = manifest.ingest;
  IngestedFlight f;
  f.name = flight.name;
  f.vo_path = flight.vo.path;
  f.mocap_path = flight.mocap.path;
  f.vo_format = flight.vo.format;
  f.mocap_format = flight.mocap.format;
  f.time_offset = flight.time_offset;
  const PoseLog vo = ReadLog(manifest, flight, flight.vo);
  const PoseLog mocap = ReadLog(manifest, flight, flight.mocap);
  f.vo_rows = vo.t.size();
  f.mocap_rows = mocap.t.size();
  f.vo_duplicates = vo.duplicates;
  f.mocap_duplicates = mocap.duplicates;
  if (vo.duplicates > 0) f.notes.push_back(DuplicateNote("VO", vo, spec.duplicate_times));
  if (mocap.duplicates > 0) f.notes.push_back(DuplicateNote("MOCAP", mocap, spec.duplicate_times));
  if (vo.position.rows() == mocap.position.rows() && vo.position == mocap.position) {
    throw LoggedFlightError(FlightLabel(flight) + ": the VO log " + f.vo_path + " holds the same " +
                            std::to_string(vo.position.rows()) + " positions as the MOCAP log " + f.mocap_path +
                            ", so the VO error would be that of a log against itself; the vo: entry names a copy of the "
                            "MOCAP track, not a VO estimate.");
  }
  f.vo_rate_hz = MedianRate(vo.t);
  f.mocap_rate_hz = MedianRate(mocap.t);
  if (f.vo_rate_hz > f.mocap_rate_hz * 1.05) {
    f.notes.push_back("warning: the VO log (" + Number(f.vo_rate_hz) + " Hz) samples faster than the MOCAP log (" +
                      Number(f.mocap_rate_hz) + " Hz): are vo and mocap swapped? The MOCAP is interpolated to every VO time all the same");
  } else if (f.vo_rate_hz > 100.0) {
    f.notes.push_back("warning: the VO log samples at " + Number(f.vo_rate_hz) +
                      " Hz, a motion-capture or IMU rate (camera VO runs at 10–60 Hz): check that vo: names the VO "
                      "estimate and not a MOCAP file");
  }

  estimation::AssociationOptions association = spec.association;
  association.time_offset = flight.time_offset;
  estimation::Association a;
  try {
    a = estimation::AssociateTimes(vo.t, mocap.t, mocap.position, association);
  } catch (const std::invalid_argument& e) {
    throw LoggedFlightError(FlightLabel(flight) + ": associating " + f.vo_path + " with " + f.mocap_path +
                            " failed: " + e.what());
  }
  f.associated = a.Kept();
  f.dropped_outside = a.dropped_outside;
  f.dropped_in_gap = a.dropped_in_gap;
  f.dropped_unmatched = a.dropped_unmatched;
  f.largest_mocap_interval = a.largest_mocap_interval;
  if (a.Kept() < kMinimumSamples) {
    throw LoggedFlightError(
        FlightLabel(flight) + ": only " + std::to_string(a.Kept()) + " of the " + std::to_string(vo.t.size()) +
        " VO samples of " + f.vo_path + " could be associated with " + f.mocap_path + " (VO times " +
        Number(vo.t[0] + flight.time_offset) + " … " + Number(vo.t[vo.t.size() - 1] + flight.time_offset) +
        " s with the offset " + Number(flight.time_offset) + " s, MOCAP times " + Number(mocap.t[0]) + " … " +
        Number(mocap.t[mocap.t.size() - 1]) + " s; " + std::to_string(a.dropped_outside) + " outside the MOCAP span, " +
        std::to_string(a.dropped_in_gap) + " in MOCAP gaps, " + std::to_string(a.dropped_unmatched) +
        " without a partner); check the time_offset, the time unit (seconds) and that the logs belong together.");
  }
  if (a.Dropped() > 0) {
    f.notes.push_back(std::to_string(a.Dropped()) + " of the " + std::to_string(vo.t.size()) +
                      " VO samples were not associated (" + std::to_string(a.dropped_outside) + " outside the MOCAP span, " +
                      std::to_string(a.dropped_in_gap) + " in MOCAP gaps longer than max_gap, " +
                      std::to_string(a.dropped_unmatched) + " without a partner within max_difference)");
  }
  Eigen::MatrixX3d vo_kept(a.Kept(), 3);
  for (Eigen::Index k = 0; k < a.Kept(); ++k) vo_kept.row(k) = vo.position.row(a.vo_index[static_cast<std::size_t>(k)]);
  if ((vo_kept - a.mocap).cwiseAbs().maxCoeff() == 0.0) {
    throw LoggedFlightError(FlightLabel(flight) + ": the VO log " + f.vo_path + " equals the MOCAP log " + f.mocap_path +
                            " at every one of the " + std::to_string(a.Kept()) +
                            " associated samples, so the VO error is zero; the vo: entry names a copy of the MOCAP "
                            "track, not a VO estimate.");
  }

  // The pairs the alignment is fitted on: all, or those of the first align_seconds.
  Eigen::Index fit_rows = a.Kept();
  if (spec.align_seconds > 0.0) {
    fit_rows = 0;
    while (fit_rows < a.Kept() && a.t[fit_rows] - a.t[0] <= spec.align_seconds) ++fit_rows;
  }
  f.aligned_on = fit_rows;
  try {
    f.alignment = estimation::AlignPointSets(vo_kept.topRows(fit_rows), a.mocap.topRows(fit_rows), spec.alignment);
  } catch (const std::invalid_argument& e) {
    throw LoggedFlightError(FlightLabel(flight) + ": the " + estimation::AlignmentKindName(spec.alignment) +
                            " alignment of " + f.vo_path + " onto " + f.mocap_path +
                            (fit_rows < a.Kept() ? " on its first " + Number(spec.align_seconds) + " s (" +
                                                       std::to_string(fit_rows) + " pairs)"
                                                 : std::string()) +
                            " failed: " + e.what());
  }
  f.vo_index = a.vo_index;
  f.t = a.t;
  f.vo = f.alignment.Apply(vo_kept);
  f.mocap = a.mocap;
  f.error = f.vo - f.mocap;

  f.trajectory.computed = true;
  f.trajectory.ate = estimation::ComputeErrorStatistics(f.error.rowwise().norm());
  if (!vo.HasOrientation() || !mocap.HasOrientation()) {
    f.notes.push_back(std::string("RPE not computed: the ") + (vo.HasOrientation() ? "MOCAP" : "VO") +
                      " log has no orientation (csv: add the qx, qy, qz, qw columns)");
  } else {
    std::vector<Eigen::Quaterniond> vo_q;
    vo_q.reserve(a.vo_index.size());
    for (Eigen::Index i : a.vo_index) vo_q.push_back(vo.orientation[static_cast<std::size_t>(i)]);
    const std::vector<Eigen::Quaterniond> mocap_q = AssociatedOrientations(mocap, a);
    const std::vector<double> lengths =
        spec.rpe_lengths.empty() ? estimation::DefaultSubtrajectoryLengths(mocap.position) : spec.rpe_lengths;
    estimation::RelativeErrorOptions ro;
    ro.max_length_difference = spec.rpe_max_length_difference;
    ro.scale = f.alignment.scale;
    std::string skipped;
    for (double length : lengths) {
      if (!(length > 0.0)) continue;  // a path too short for the default lengths (they truncate to 0)
      f.trajectory.rpe.push_back(estimation::RelativeTrajectoryError(vo_kept, vo_q, a.mocap, mocap_q, length, ro));
      if (f.trajectory.rpe.back().translation.count == 0) skipped += (skipped.empty() ? "" : ", ") + Number(length);
    }
    if (!skipped.empty()) {
      f.notes.push_back("RPE: too few sub-trajectories (< 2) of length " + skipped + " m on a MOCAP path of " +
                        Number(estimation::DistanceFromStart(a.mocap)[a.Kept() - 1]) + " m");
    }
  }

  try {
    f.timing = estimation::MeasureSampleTiming(f.t);
  } catch (const std::invalid_argument& e) {
    throw LoggedFlightError(FlightLabel(flight) + ": the VO times of " + f.vo_path + ": " + e.what());
  }
  f.resampled = estimation::ShouldResample(f.timing, spec.resample, spec.resample_tolerance);
  if (f.resampled) {
    Eigen::MatrixXd both(f.t.size(), 6);
    both << f.vo, f.error;
    const estimation::UniformSeries u = estimation::ResampleUniform(f.t, both, f.timing.median_rate_hz);
    f.rate_hz = u.rate_hz;
    f.analysed_t = u.t;
    f.analysed_vo = u.values.leftCols(3);
    f.analysed_error = u.values.rightCols(3);
  } else {
    f.rate_hz = f.timing.mean_rate_hz;  // thesis eq. 1.3
    f.analysed_t = f.t;
    f.analysed_vo = f.vo;
    f.analysed_error = f.error;
  }
  return f;
}

Design LoggedDesign(const Manifest& manifest) {
  Design d;
  d.factors = manifest.factors;
  int cells = 1;
  for (const Factor& factor : manifest.factors) cells *= factor.LevelCount();
  d.design_points = cells;
  std::map<int, int> seen;  // design point -> flights so far
  for (std::size_t i = 0; i < manifest.flights.size(); ++i) {
    const ManifestFlight& flight = manifest.flights[i];
    DesignRun run;
    run.run = static_cast<int>(i) + 1;
    run.std_order = run.run;
    run.order = run.run;
    run.block = 1;
    int stride = 1;
    run.design_point = 0;
    for (std::size_t j = 0; j < manifest.factors.size(); ++j) {
      const Factor& factor = manifest.factors[j];
      const int level = flight.level_index[j];
      run.design_point += level * stride;
      stride *= factor.LevelCount();
      FactorSetting s;
      s.level_index = level;
      s.value = factor.IsQuantitative() ? factor.values[static_cast<std::size_t>(level)] : std::nan("");
      s.label = factor.labels[static_cast<std::size_t>(level)];
      run.levels.push_back(s);
    }
    run.replicate = seen[run.design_point]++;
    d.runs.push_back(run);
  }
  return d;
}

Scenario LoggedScenario(const Manifest& manifest) {
  Scenario s;
  s.name = manifest.name;
  s.description = manifest.description;
  s.source = manifest.source;
  s.text = manifest.text;
  s.factors = manifest.factors;
  s.analysis = manifest.analysis;
  return s;
}

namespace {

// One flight of the manifest, ingested and analysed (throws LoggedFlightError naming it).
FlightResult AnalyzeLoggedFlight(const Manifest& manifest, const Design& design, std::size_t i, IngestedFlight& in) {
  const ManifestFlight& flight = manifest.flights[i];
  in = IngestFlight(manifest, flight);
  FlightResult r;
  r.campaign = 0;
  r.run = design.runs[i].run;
  r.design_point = design.runs[i].design_point;
  r.replicate = design.runs[i].replicate;
  r.status = "logged";
  r.name = flight.name;
  r.trajectory = in.trajectory;
  for (const std::string& note : in.notes) r.notes += (r.notes.empty() ? "" : "\n") + note;
  r.duration = in.analysed_t[in.analysed_t.size() - 1] - in.analysed_t[0];
  r.tracking_rms = std::nan("");
  r.vo_samples = static_cast<int>(in.analysed_t.size());
  for (int axis = 0; axis < kAxes; ++axis) {
    try {
      r.noise[axis] = AnalyzeAxisNoise(in.analysed_error.col(axis), in.rate_hz, manifest.analysis);
    } catch (const std::exception& e) {
      throw LoggedFlightError(FlightLabel(flight) + ": the Allan analysis of axis " + kAxisNames[axis] +
                              " of the VO error (" + flight.vo.path + " − " + flight.mocap.path + ", " +
                              std::to_string(r.vo_samples) + " samples at " + Number(in.rate_hz) +
                              " Hz) failed: " + e.what());
    }
  }
  r.ident = IdentifyFlightModel(in.analysed_vo, in.analysed_error, manifest.analysis);
  return r;
}

}  // namespace

LoggedCampaign AnalyzeLoggedCampaignDetailed(const Manifest& manifest, int threads) {
  const Design design = LoggedDesign(manifest);
  const Scenario scenario = LoggedScenario(manifest);
  LoggedCampaign c;
  const std::size_t count = manifest.flights.size();
  c.results.flights.resize(count);
  c.flights.resize(count);
  std::vector<std::exception_ptr> errors(count);
  // Eigen does not thread inside a flight (EIGEN_DONT_PARALLELIZE): flights are the unit.
#pragma omp parallel for schedule(dynamic) num_threads(threads > 0 ? threads : omp_get_max_threads())
  for (std::int64_t k = 0; k < static_cast<std::int64_t>(count); ++k) {
    const auto i = static_cast<std::size_t>(k);
    try {
      c.results.flights[i] = AnalyzeLoggedFlight(manifest, design, i, c.flights[i]);
    } catch (...) {
      errors[i] = std::current_exception();
    }
  }
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  CampaignResults& res = c.results;
  res.scenario_name = manifest.name;
  res.scenario_text = manifest.text;
  res.seed = 0;  // no random stream was drawn
  res.design = design;
  res.campaigns = 1;
  res.noise_model = manifest.analysis.noise_model;
  res.anova_model = ResolveAnovaModel(scenario, design);
  res.shard_index = 0;
  res.shard_count = 1;
  res.anova = AnalyzeCampaigns(scenario, design, res.flights);
  return c;
}

CampaignResults AnalyzeLoggedCampaign(const Manifest& manifest, int threads) {
  return AnalyzeLoggedCampaignDetailed(manifest, threads).results;
}

}  // namespace vodoe::doe
