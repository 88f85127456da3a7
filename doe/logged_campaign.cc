#include "doe/logged_campaign.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <map>
#include <sstream>
#include <vector>

#include <Eigen/Eigenvalues>
#include <omp.h>

#include "doe/campaign_runner.h"
#include "doe/flight_analysis.h"
#include "doe/flight_log.h"
#include "estimation/ingest/first_pose_alignment.h"
#include "estimation/ingest/relative_pose_error.h"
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
         [&]() -> std::string {
           switch (policy) {
             case DuplicateTimes::kAverage: return "averaged into the first line of each repeat";
             case DuplicateTimes::kKeepLast: return "kept the last line of each, dropped " + std::to_string(log.duplicates);
             case DuplicateTimes::kKeepAll:
               return "kept every line (" + std::to_string(log.duplicates) +
                      " more than distinct times), each its own pair as evo pairs them";
             default: return "kept the first line of each, dropped " + std::to_string(log.duplicates);
           }
         }() +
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

// The same as rotation matrices: a sample's own matrix (as the log gave it, PoseLog::rotation)
// where the pair is on a sample, the slerped quaternion's otherwise.
std::vector<Eigen::Matrix3d> AssociatedRotations(const PoseLog& mocap, const estimation::Association& a,
                                                 const std::vector<Eigen::Quaterniond>& q) {
  std::vector<Eigen::Matrix3d> r;
  r.reserve(q.size());
  for (std::size_t k = 0; k < q.size(); ++k) {
    const auto j = static_cast<std::size_t>(a.mocap_row[k]);
    r.push_back(a.mocap_weight[k] == 0.0 ? mocap.rotation[j] : q[k].toRotationMatrix());
  }
  return r;
}

const char* const kAxisLetters[] = {"x", "y", "z"};

// The motion of a trajectory is "planar" — its least spread at most half its middle one — when
// it is flown or driven mostly horizontally, as a quadrotor's, a handheld camera's at a desk or
// a car's is; the normal of that plane is then where gravity is. 30° from the posyaw axis is far
// beyond a tilted floor or a climb, and 10° of tilt between the VO and the MOCAP frames is more
// than a VIO's gravity estimate is ever off by (their roll and pitch are observable).
constexpr double kPlanarSpreadRatio = 0.5;
constexpr double kGravityAngleWarningDeg = 30.0;
constexpr double kVerticalTiltWarningDeg = 10.0;

double Degrees(double rad) { return rad * 180.0 / 3.14159265358979323846; }

// The notes of the posyaw check (doe/logged_campaign.h, "Gravity and posyaw").
void CheckPosYawGravity(const IngestSpec& spec, const ManifestFlight& flight, const Eigen::MatrixX3d& vo,
                        const Eigen::MatrixX3d& mocap, const estimation::Alignment& posyaw,
                        std::vector<std::string>& notes) {
  const int axis = spec.gravity_axis >= 0 ? spec.gravity_axis : 2;
  const std::string about = std::string("posyaw yaws about ") + kAxisLetters[axis];
  if (spec.gravity_axis < 0) {
    if (flight.mocap.format == LogFormat::kKitti || flight.vo.format == LogFormat::kKitti) {
      notes.push_back("warning: " + about + " (gravity along z), but the " +
                      (flight.mocap.format == LogFormat::kKitti ? "MOCAP" : "VO") +
                      " log is a KITTI pose file, whose camera frame has gravity along y (x right, y down, z "
                      "forward): set ingest.gravity: y to yaw about y, or use alignment rigid");
    } else if (mocap.rows() >= 3) {
      const Eigen::RowVector3d mean = mocap.colwise().mean();
      const Eigen::Matrix3d cov = (mocap.rowwise() - mean).transpose() * (mocap.rowwise() - mean) /
                                  static_cast<double>(mocap.rows());
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);  // ascending eigenvalues
      const Eigen::Vector3d spread = eig.eigenvalues().cwiseMax(0.0).cwiseSqrt();
      if (spread[1] > 0.0 && spread[0] <= kPlanarSpreadRatio * spread[1]) {
        const Eigen::Vector3d normal = eig.eigenvectors().col(0);
        const double angle = Degrees(std::acos(std::min(1.0, std::abs(normal[axis]))));
        if (angle > kGravityAngleWarningDeg) {
          std::ostringstream m;
          m.precision(3);
          m << "warning: " << about << " (gravity along z), but the MOCAP trajectory moves least along ["
            << normal[0] << ", " << normal[1] << ", " << normal[2] << "] (spread " << spread[0] << " m against "
            << spread[1] << " and " << spread[2] << " m), " << angle
            << "° from z: gravity is probably not along z in these logs; set ingest.gravity to its axis, or use "
               "alignment rigid";
          notes.push_back(m.str());
        }
      }
    }
  }
  // The VO frame: a rigid alignment that tilts the vertical axis means the VO's vertical is not
  // the MOCAP's, which a yaw cannot remove.
  try {
    const estimation::Alignment rigid = estimation::AlignPointSets(vo, mocap, estimation::AlignmentKind::kRigid);
    const Eigen::Vector3d e = Eigen::Vector3d::Unit(axis);
    const double tilt = Degrees(std::acos(std::min(1.0, std::abs(e.dot(rigid.rotation * e)))));
    if (tilt > kVerticalTiltWarningDeg) {
      std::ostringstream m;
      m.precision(3);
      m << "warning: " << about << ", but the rigid alignment of these logs tilts the VO frame's " << kAxisLetters[axis]
        << " axis by " << tilt << "°: the VO frame's vertical is not the MOCAP's, and a yaw cannot remove a tilt "
        << "(alignment RMS " << posyaw.rms << " m with posyaw against " << rigid.rms
        << " m rigid); use alignment rigid, or state ingest.gravity";
      notes.push_back(m.str());
    }
  } catch (const std::invalid_argument&) {
    // Collinear or too few points: no rigid rotation to judge by; the posyaw alignment stands.
  }
}

// The rows of a series whose time repeats the one before (keep_all) left out, for the noise
// analysis, which needs strictly increasing times; returns how many were left out.
Eigen::Index DropRepeatedTimes(Eigen::VectorXd& t, Eigen::MatrixX3d& a, Eigen::MatrixX3d& b) {
  Eigen::Index kept = 0;
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    if (kept > 0 && t[i] == t[kept - 1]) continue;
    t[kept] = t[i];
    a.row(kept) = a.row(i);
    b.row(kept) = b.row(i);
    ++kept;
  }
  const Eigen::Index dropped = t.size() - kept;
  t.conservativeResize(kept);
  a.conservativeResize(kept, 3);
  b.conservativeResize(kept, 3);
  return dropped;
}

// evo_rpe's relative pose errors of every ingest.evo_rpe entry on the aligned poses (the VO
// orientations turned by the alignment, as evo transforms its poses); a delta that gives no pair is
// noted and stored with no statistics.
void ComputeEvoRpe(const IngestSpec& spec, const ManifestFlight& flight, IngestedFlight& f,
                   const std::vector<Eigen::Matrix3d>& vo_r, const std::vector<Eigen::Matrix3d>& mocap_r) {
  if (spec.evo_rpe.empty()) return;
  estimation::PoseSeries reference{mocap_r, f.mocap};
  estimation::PoseSeries estimate;
  estimate.position = f.vo;
  estimate.rotation.reserve(vo_r.size());
  for (const Eigen::Matrix3d& r : vo_r) estimate.rotation.push_back(f.alignment.rotation * r);
  for (const IngestSpec::EvoRpe& entry : spec.evo_rpe) {
    std::vector<estimation::PosePair> pairs;
    try {
      pairs = estimation::RelativePosePairs(entry.options.pairs_from_reference ? reference.position : estimate.position,
                                            entry.options);
    } catch (const std::invalid_argument& e) {
      f.notes.push_back(std::string("evo RPE not computed: ") + e.what());
    }
    for (estimation::PoseRelation relation : entry.relations) {
      estimation::RelativePoseErrorResult r;
      r.options = entry.options;
      r.relation = relation;
      try {
        r.statistics = estimation::ComputeErrorStatistics(
            pairs.empty() ? Eigen::VectorXd() : estimation::RelativePoseErrors(reference, estimate, pairs, relation));
      } catch (const std::invalid_argument& e) {
        throw LoggedFlightError(FlightLabel(flight) + ": the evo RPE of " + f.vo_path + " failed: " + e.what());
      }
      f.trajectory.evo_rpe.push_back(r);
    }
  }
}

}  // namespace

void FormAnalysedSeries(const IngestSpec& spec, const std::string& label, IngestedFlight& f) {
  // The noise analysis needs one sample per time: the pairs of repeated times (keep_all, evo's
  // rule) count in the trajectory errors above, the first of each in the series analysed here.
  Eigen::VectorXd unique_t = f.t;
  Eigen::MatrixX3d unique_vo = f.vo, unique_error = f.error;
  f.repeated_times_left_out = DropRepeatedTimes(unique_t, unique_vo, unique_error);
  if (f.repeated_times_left_out > 0) {
    f.notes.push_back(std::to_string(f.repeated_times_left_out) + " of the " + std::to_string(f.t.size()) +
                      " pairs repeat the time of the pair before (duplicate_times: keep_all); they count in the ATE, "
                      "RPE and rotation error, the first of each time in the noise analysis");
  }
  try {
    f.timing = estimation::MeasureSampleTiming(unique_t);
  } catch (const std::invalid_argument& e) {
    throw LoggedFlightError(label + ": the VO times of " + f.vo_path + ": " + e.what());
  }
  f.resampled = estimation::ShouldResample(f.timing, spec.resample, spec.resample_tolerance);
  if (f.resampled) {
    Eigen::MatrixXd both(unique_t.size(), 6);
    both << unique_vo, unique_error;
    const estimation::UniformSeries u = estimation::ResampleUniform(unique_t, both, f.timing.median_rate_hz);
    f.rate_hz = u.rate_hz;
    f.analysed_t = u.t;
    f.analysed_vo = u.values.leftCols(3);
    f.analysed_error = u.values.rightCols(3);
    f.analysed_interpolated = u.interpolated;
    f.trajectory.interpolated_fraction = u.InterpolatedFraction();
  } else {
    f.rate_hz = f.timing.mean_rate_hz;  // thesis eq. 1.3
    f.analysed_t = unique_t;
    f.analysed_vo = unique_vo;
    f.analysed_error = unique_error;
    f.analysed_interpolated.assign(static_cast<std::size_t>(unique_t.size()), false);
    f.trajectory.interpolated_fraction = 0.0;
  }
  if (f.trajectory.interpolated_fraction > spec.max_interpolated_fraction) {
    const auto interpolated = std::count(f.analysed_interpolated.begin(), f.analysed_interpolated.end(), true);
    f.notes.push_back("warning: " + Number(std::round(1000.0 * f.trajectory.interpolated_fraction) / 10.0) + " % of the " +
                      std::to_string(f.analysed_t.size()) + " analysed samples (" + std::to_string(interpolated) +
                      ") are interpolated between VO samples, not logged ones (resampled at " + Number(f.rate_hz) +
                      " Hz across intervals up to " + Number(f.timing.largest_interval) +
                      " s): the Allan variance at short τ is that of the resampler's straight lines; "
                      "ingest.max_interpolated_fraction is " + Number(spec.max_interpolated_fraction));
  }
}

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
  association.allow_repeated_times = spec.duplicate_times == DuplicateTimes::kKeepAll;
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
  if (spec.align_frames > 0) {
    if (spec.align_frames > a.Kept()) {
      throw LoggedFlightError(FlightLabel(flight) + ": ingest.align_frames is " + std::to_string(spec.align_frames) +
                              " but only " + std::to_string(a.Kept()) + " pairs were associated; choose fewer frames.");
    }
    fit_rows = spec.align_frames;
  }
  f.aligned_on = fit_rows;
  estimation::AlignmentOptions alignment_options;
  if (spec.gravity_axis >= 0) alignment_options.vertical_axis = spec.gravity_axis;
  const bool oriented = vo.HasOrientation() && mocap.HasOrientation();
  // The MOCAP orientation at each pair (slerped as its position is interpolated), and the VO's.
  std::vector<Eigen::Quaterniond> vo_q, mocap_q;
  std::vector<Eigen::Matrix3d> vo_r, mocap_r;
  if (oriented) {
    for (Eigen::Index i : a.vo_index) {
      vo_q.push_back(vo.orientation[static_cast<std::size_t>(i)]);
      vo_r.push_back(vo.rotation[static_cast<std::size_t>(i)]);
    }
    mocap_q = AssociatedOrientations(mocap, a);
    mocap_r = AssociatedRotations(mocap, a, mocap_q);
  }
  if (spec.alignment == estimation::AlignmentKind::kOrigin && !oriented) {
    throw LoggedFlightError(FlightLabel(flight) + ": the origin alignment puts the first VO pose onto the first MOCAP pose, "
                            "but the " + (vo.HasOrientation() ? f.mocap_path : f.vo_path) +
                            " log has no orientation; use alignment rigid, or a log with orientations.");
  }
  try {
    if (spec.align_frames == 1 && spec.alignment != estimation::AlignmentKind::kOrigin &&
        spec.alignment != estimation::AlignmentKind::kNone) {
      if (!oriented && spec.alignment != estimation::AlignmentKind::kTranslation) {
        throw LoggedFlightError(FlightLabel(flight) + ": align_frames 1 aligns the first poses with their orientations, but the " +
                                (vo.HasOrientation() ? f.mocap_path : f.vo_path) +
                                " log has no orientation; align on 2 or more frames, or use a log with orientations.");
      }
      f.alignment = estimation::AlignFirstPose(spec.alignment, vo_kept.row(0).transpose(),
                                               oriented ? vo_r[0] : Eigen::Matrix3d::Identity(), a.mocap.row(0).transpose(),
                                               oriented ? mocap_r[0] : Eigen::Matrix3d::Identity(), alignment_options);
      f.alignment.rms = (a.mocap.row(0) - f.alignment.Apply(Eigen::MatrixX3d(vo_kept.topRows(1))).row(0)).norm();
    } else if (spec.alignment == estimation::AlignmentKind::kOrigin) {
      f.aligned_on = 1;
      f.alignment = estimation::AlignOrigins(vo_kept.row(0).transpose(), vo_r[0], a.mocap.row(0).transpose(), mocap_r[0]);
      f.alignment.rms = std::sqrt((a.mocap - f.alignment.Apply(vo_kept)).squaredNorm() / static_cast<double>(a.Kept()));
    } else {
      f.alignment = estimation::AlignPointSets(vo_kept.topRows(fit_rows), a.mocap.topRows(fit_rows), spec.alignment,
                                               alignment_options);
    }
  } catch (const std::invalid_argument& e) {
    throw LoggedFlightError(FlightLabel(flight) + ": the " + estimation::AlignmentKindName(spec.alignment) +
                            " alignment of " + f.vo_path + " onto " + f.mocap_path +
                            (fit_rows == a.Kept() ? std::string()
                             : spec.align_frames > 0
                                 ? " on its first " + std::to_string(fit_rows) + " pairs"
                                 : " on its first " + Number(spec.align_seconds) + " s (" + std::to_string(fit_rows) + " pairs)") +
                            " failed: " + e.what());
  }
  f.vo_index = a.vo_index;
  f.t = a.t;
  f.vo = f.alignment.Apply(vo_kept);
  f.mocap = a.mocap;
  f.error = f.vo - f.mocap;

  if (spec.alignment == estimation::AlignmentKind::kPosYaw) {
    CheckPosYawGravity(spec, flight, vo_kept.topRows(fit_rows), a.mocap.topRows(fit_rows), f.alignment, f.notes);
  }

  f.trajectory.computed = true;
  f.trajectory.ate = estimation::ComputeErrorStatistics(f.error.rowwise().norm());
  f.trajectory.rotation_deg = estimation::ComputeErrorStatistics(Eigen::VectorXd());
  try {
    f.trajectory.sim3_scale = f.alignment.kind == estimation::AlignmentKind::kSimilarity
                                  ? f.alignment.scale
                                  : estimation::AlignPointSets(vo_kept.topRows(fit_rows), a.mocap.topRows(fit_rows),
                                                               estimation::AlignmentKind::kSimilarity)
                                        .scale;
  } catch (const std::invalid_argument&) {
    f.trajectory.sim3_scale = std::nan("");  // degenerate pairs: no scale (the alignment itself may need none)
  }
  if (!oriented) {
    f.notes.push_back(std::string("RPE not computed: the ") + (vo.HasOrientation() ? "MOCAP" : "VO") +
                      " log has no orientation (csv: add the qx, qy, qz, qw columns)");
  } else {
    f.trajectory.rotation_deg =
        estimation::ComputeErrorStatistics(estimation::RotationErrorDegrees(vo_r, f.alignment.rotation, mocap_r));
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
    ComputeEvoRpe(spec, flight, f, vo_r, mocap_r);
    if (!skipped.empty()) {
      f.notes.push_back("RPE: too few sub-trajectories (< 2) of length " + skipped + " m on a MOCAP path of " +
                        Number(estimation::DistanceFromStart(a.mocap)[a.Kept() - 1]) + " m");
    }
  }

  FormAnalysedSeries(spec, FlightLabel(flight), f);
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
  if (in.trajectory.interpolated_fraction > manifest.ingest.refuse_interpolated_fraction) {
    const auto interpolated = std::count(in.analysed_interpolated.begin(), in.analysed_interpolated.end(), true);
    throw LoggedFlightError(
        FlightLabel(flight) + ": " + std::to_string(interpolated) + " of the " + std::to_string(in.analysed_t.size()) +
        " samples of the series to analyse (" + Number(std::round(1000.0 * in.trajectory.interpolated_fraction) / 10.0) +
        " %) would be interpolated between VO samples of " + flight.vo.path + " (resampled at " + Number(in.rate_hz) +
        " Hz, intervals up to " + Number(in.timing.largest_interval) +
        " s), more than ingest.refuse_interpolated_fraction " + Number(manifest.ingest.refuse_interpolated_fraction) +
        ": its Allan variance would be that of the resampler's straight lines. Use resample: never to take the samples "
        "as they are at their mean rate, or raise refuse_interpolated_fraction (1 = never refuse) to analyse it anyway.");
  }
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

bool HasDesign(const Manifest& manifest) {
  for (const Factor& factor : manifest.factors) {
    if (factor.LevelCount() >= 2) return true;
  }
  return false;
}

namespace {

// The design and scenario the ANOVA sees: the factors with two or more levels only (a factor
// with one level is constant over the flights, a column of zeros in a sum-to-zero coding).
std::pair<Design, Scenario> AnovaDesignOf(const Design& design, const Scenario& scenario) {
  Design d = design;
  Scenario s = scenario;
  d.factors.clear();
  s.factors.clear();
  std::vector<std::size_t> kept;
  for (std::size_t j = 0; j < design.factors.size(); ++j) {
    if (design.factors[j].LevelCount() < 2) continue;
    kept.push_back(j);
    d.factors.push_back(design.factors[j]);
    s.factors.push_back(design.factors[j]);
  }
  for (DesignRun& run : d.runs) {
    std::vector<FactorSetting> levels;
    for (std::size_t j : kept) levels.push_back(run.levels[j]);
    run.levels = levels;
  }
  return {d, s};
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
  res.shard_index = 0;
  res.shard_count = 1;
  if (HasDesign(manifest)) {
    const auto [anova_design, anova_scenario] = AnovaDesignOf(design, scenario);
    res.anova_model = ResolveAnovaModel(anova_scenario, anova_design);
    res.anova = AnalyzeCampaigns(anova_scenario, anova_design, res.flights);
  } else {
    res.anova_model = "none";  // trials of one condition: nothing to compare, no ANOVA
  }
  return c;
}

CampaignResults AnalyzeLoggedCampaign(const Manifest& manifest, int threads) {
  return AnalyzeLoggedCampaignDetailed(manifest, threads).results;
}

}  // namespace vodoe::doe
