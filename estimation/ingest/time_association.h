// Time association of a VO log with a motion-capture (MOCAP) log: the MOCAP position at each VO
// sample time, so that the VO error VO − MOCAP can be formed sample by sample. Two methods:
//
//  - interpolate (the default): the MOCAP position at the VO time t + offset by linear
//    interpolation between the two MOCAP samples around it. MOCAP runs at ~240 Hz against
//    15–30 Hz VO, so the interpolation error is a·h²/8 for acceleration a and MOCAP period h
//    (under 1 µm at 1 m/s² and 240 Hz) — far below the sub-millimetre MOCAP noise. VO times
//    outside the MOCAP span, and VO times inside a MOCAP interval longer than max_gap (markers
//    lost), are dropped — never extrapolated or bridged — and counted by reason.
//  - nearest: the semantics of associate.py of the TUM RGB-D benchmark tools — every pair
//    (VO sample, MOCAP sample) with |t_mocap − (t_vo + offset)| < max_difference is a candidate;
//    candidates are taken greedily in order of increasing time difference, each sample used at
//    most once; the VO samples left without a partner are dropped. The MOCAP position is then
//    that of a sample up to max_difference away in time, which adds velocity × difference to the
//    error (2 mm at 1 m/s and 2 ms): use it to reproduce TUM-tool numbers, not for noise analysis.
//
//   AssociationOptions o{.time_offset = 0.013};          // VO clock + 13 ms = MOCAP clock
//   Association a = AssociateTimes(vo_t, mocap_t, mocap_xyz, o);
//   for (Eigen::Index k = 0; k < a.t.size(); ++k)
//     error.row(k) = vo_xyz.row(a.vo_index[k]) - a.mocap.row(k);
//
// Differences from associate.py: the offset is added to the VO times here as TUM adds its
// --offset to the second file's times (evaluate_ate.py passes the estimate second), so the same
// number means the same thing; the TUM tools read the logs into dictionaries (duplicate
// timestamps silently keep the last line, order is restored by sorting) while here both time
// vectors must be strictly increasing (the log reader reports the offending line); ties in the
// time difference are broken by MOCAP time then VO time, as associate.py's tuple order does with
// the ground truth as its first file (evaluate_ate.py's order).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace vodoe::estimation {

enum class AssociationMethod {
  kInterpolate,  // "interpolate": linear interpolation of MOCAP at each VO time
  kNearest,      // "nearest": TUM associate.py, greedy nearest pairs within max_difference
};

struct AssociationOptions {
  AssociationMethod method = AssociationMethod::kInterpolate;
  // s, added to every VO time to put it on the MOCAP clock (TUM associate.py --offset). Find it
  // as the offset that minimises the alignment residual if the clocks were not synchronised.
  double time_offset = 0.0;
  // s, interpolate only: the longest MOCAP interval a VO time may fall in. Several MOCAP periods
  // (0.1 s = 24 samples at 240 Hz) tolerate a few dropped frames; longer gaps are occlusions,
  // across which a straight line would be wrong by the flight's curvature.
  double max_gap = 0.1;
  // s, nearest only: largest |t_mocap − (t_vo + offset)| of a pair (TUM default 0.02).
  double max_difference = 0.02;

  // Throws std::invalid_argument naming the option and its rule.
  void Validate() const;
};

struct Association {
  std::vector<Eigen::Index> vo_index;  // the VO rows kept, increasing
  Eigen::VectorXd t;                   // their times on the MOCAP clock (VO time + offset), s
  Eigen::MatrixX3d mocap;              // the MOCAP position at each kept VO sample
  // Where each kept VO time falls in the MOCAP log: it lies at (1 − w) · row j + w · row j + 1
  // (w = 0 on a sample, and always for nearest), so that other MOCAP quantities (the orientation,
  // by slerp) can be interpolated exactly as the position was.
  std::vector<Eigen::Index> mocap_row;
  std::vector<double> mocap_weight;
  Eigen::Index dropped_outside = 0;    // interpolate: VO times before the first or after the last MOCAP time
  Eigen::Index dropped_in_gap = 0;     // interpolate: VO times inside a MOCAP interval longer than max_gap
  Eigen::Index dropped_unmatched = 0;  // nearest: VO samples with no partner within max_difference
  double largest_mocap_interval = 0.0; // s, over the whole MOCAP log (a gap report)

  Eigen::Index Kept() const { return static_cast<Eigen::Index>(vo_index.size()); }
  Eigen::Index Dropped() const { return dropped_outside + dropped_in_gap + dropped_unmatched; }
};

// Associates every VO time with the MOCAP series (mocap_position: one row per mocap_t).
// Throws std::invalid_argument for bad options, empty series, sizes that differ, non-finite or
// non-increasing times (naming the index).
Association AssociateTimes(const Eigen::VectorXd& vo_t, const Eigen::VectorXd& mocap_t,
                           const Eigen::MatrixX3d& mocap_position, const AssociationOptions& options);

// "interpolate" / "nearest" and back; the parser throws std::invalid_argument naming the word.
const char* AssociationMethodName(AssociationMethod method);
AssociationMethod ParseAssociationMethod(const std::string& name);

}  // namespace vodoe::estimation
