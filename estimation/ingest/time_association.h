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
//    rpg_trajectory_evaluation's associate_timestamps.py is the same rule (its tuples put the
//    estimate first, which changes only how exact ties in the difference are broken).
//  - evo: the semantics of evo's sync.associate_trajectories / matching_time_indices (evo
//    v1.36.5, evo/core/sync.py) — the shorter of the two logs is walked (the VO log when both
//    have as many samples), and each of its samples is paired with the sample of the longer log
//    whose time is nearest (numpy's argmin: the first of equal differences) if
//    |Δt| ≤ max_difference (inclusive); there is no uniqueness rule, so one sample of the longer
//    log can be the partner of several, and a repeated time of the shorter log (duplicate_times:
//    keep_all, as evo reads files) gives a pair per repeat. The offset is applied as evo applies
//    its t_offset to the estimate: added to the VO times when the VO log is the longer one,
//    subtracted from the MOCAP times otherwise, so the differences are evo's to the last bit.
//    Pairs are in the order of the walked log; the samples of the shorter log left without a
//    partner are counted as dropped_unmatched (when the MOCAP log is the shorter one, its
//    samples, and the VO samples no MOCAP sample chose are counted too).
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
  kEvo,          // "evo": evo's matching_time_indices, nearest partner within max_difference, no uniqueness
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
  // s, nearest and evo: largest |t_mocap − (t_vo + offset)| of a pair (TUM and rpg 0.02, strict;
  // evo 0.01, inclusive).
  double max_difference = 0.02;
  // Accept repeated (equal) times in either log, as a reader with duplicate_times: keep_all
  // gives them; times must still never decrease. Off, a repeated time is an error naming it.
  bool allow_repeated_times = false;

  // Throws std::invalid_argument naming the option and its rule.
  void Validate() const;
};

struct Association {
  std::vector<Eigen::Index> vo_index;  // the VO rows kept, increasing (evo with a shorter MOCAP log: non-decreasing)
  Eigen::VectorXd t;                   // their times on the MOCAP clock (VO time + offset), s
  Eigen::MatrixX3d mocap;              // the MOCAP position at each kept VO sample
  // Where each kept VO time falls in the MOCAP log: it lies at (1 − w) · row j + w · row j + 1
  // (w = 0 on a sample, and always for nearest), so that other MOCAP quantities (the orientation,
  // by slerp) can be interpolated exactly as the position was.
  std::vector<Eigen::Index> mocap_row;
  std::vector<double> mocap_weight;
  Eigen::Index dropped_outside = 0;    // interpolate: VO times before the first or after the last MOCAP time
  Eigen::Index dropped_in_gap = 0;     // interpolate: VO times inside a MOCAP interval longer than max_gap
  Eigen::Index dropped_unmatched = 0;  // nearest, evo: VO samples with no partner within max_difference
  double largest_mocap_interval = 0.0; // s, over the whole MOCAP log (a gap report)

  Eigen::Index Kept() const { return static_cast<Eigen::Index>(vo_index.size()); }
  Eigen::Index Dropped() const { return dropped_outside + dropped_in_gap + dropped_unmatched; }
};

// Associates every VO time with the MOCAP series (mocap_position: one row per mocap_t).
// Throws std::invalid_argument for bad options, empty series, sizes that differ, non-finite or
// decreasing times, or repeated times unless allowed (naming the index).
Association AssociateTimes(const Eigen::VectorXd& vo_t, const Eigen::VectorXd& mocap_t,
                           const Eigen::MatrixX3d& mocap_position, const AssociationOptions& options);

// "interpolate" / "nearest" / "evo" and back; the parser throws std::invalid_argument naming the word.
const char* AssociationMethodName(AssociationMethod method);
AssociationMethod ParseAssociationMethod(const std::string& name);

}  // namespace vodoe::estimation
