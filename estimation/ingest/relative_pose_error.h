// evo's relative pose error (evo_rpe, evo v1.36.5: evo/core/metrics.py RPE, evo/core/filters.py),
// beside rpg's sub-trajectory RPE of trajectory_error.h: the error of the estimate's motion
// between two poses i and j of a pair against the ground truth's motion between the same two
// poses, for pairs chosen by a delta in frames or in metres of path.
//
//   RelativePoseErrorOptions o{.delta = 1.0, .unit = DeltaUnit::kMetres};        // evo_rpe -d 1 -u m
//   std::vector<PosePair> pairs = RelativePosePairs(aligned_vo, mocap, o);
//   Eigen::VectorXd e = RelativePoseErrors(vo_poses, mocap_poses, pairs, PoseRelation::kAngleDeg);
//
// Pairs (evo's id_pairs_from_delta), found on the estimate's positions (or the reference's with
// pairs_from_reference), after the alignment — a Sim(3) alignment's scale changes the path:
//  - frames, consecutive: i = 0, δ, 2δ, …; the pairs (i_k, i_k+1) (filter_pairs_by_index);
//  - frames, all_pairs: (i, i + δ) for every i with i + δ < n;
//  - metres, consecutive: walking the poses, the path is summed from 0 and every pose at which it
//    reaches δ (≥) is a pose of the list, the sum restarting from 0 there; the pairs are the
//    consecutive poses of that list (filter_pairs_by_path) — the first pose is not on the list
//    unless δ ≤ 0, as in evo;
//  - metres, all_pairs: for each i < n − 1 the j > i whose path distance d_j − d_i is closest to δ
//    (the first of equals), kept if |d_j − d_i − δ| ≤ δ · relative_tolerance (evo's --delta_tol,
//    default 0.1), with d the cumulative path (geometry.accumulated_distances).
// No pair is evo's error "delta … produced an empty index list": std::invalid_argument here.
//
// Error of a pair (rpe_base, the notation of Sturm et al., IROS 2012, eq. 1): with the reference
// poses Q and the estimate poses P as 4 × 4 SE(3) (the estimate after the alignment, its
// translations scaled by a Sim(3) scale as evo scales them),
//   E = (Q_i⁻¹ Q_j)⁻¹ (P_i⁻¹ P_j),
// and per PoseRelation (evo's -r words):
//   trans_part                 ‖t_E‖ (m)
//   rot_part                   ‖R_E − I‖_F (dimensionless)
//   full                       ‖E − I₄‖_F
//   angle_rad, angle_deg       the angle of R_E (scipy's from_matrix, trajectory_error.h's RotationAngle)
//   point_distance             | ‖q_j − q_i‖ − ‖p_j − p_i‖ | on the positions alone (m)
//   point_distance_error_ratio that divided by ‖q_j − q_i‖, in %; pairs whose reference distance
//                              is 0 are left out, as evo leaves them out (with a warning)
// The inverse is formed as evo's se3_inverse, (Rᵀ, −Rᵀ t), and the products in evo's order, so
// that the numbers are evo's to rounding (tests/fixtures/ingest/peer_evo_rpe.csv).
//
// Not implemented: evo's angle deltas (-u d / -u r), its scale-only correction (-s without -a) and
// its plane projection.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "estimation/ingest/trajectory_error.h"

namespace vodoe::estimation {

enum class PoseRelation {
  kTranslationPart,          // "trans_part" (evo_rpe's default)
  kRotationPart,             // "rot_part"
  kFull,                     // "full"
  kAngleRad,                 // "angle_rad"
  kAngleDeg,                 // "angle_deg"
  kPointDistance,            // "point_distance"
  kPointDistanceErrorRatio,  // "point_distance_error_ratio"
};

// evo's -r words and back; the parser throws std::invalid_argument naming the word and the choices.
const char* PoseRelationName(PoseRelation relation);
PoseRelation ParsePoseRelation(const std::string& name);
// "m", "", "rad", "deg" or "%": the unit of the relation's errors.
const char* PoseRelationUnit(PoseRelation relation);

enum class DeltaUnit {
  kFrames,  // "f": poses of the associated list
  kMetres,  // "m": path length
};
const char* DeltaUnitName(DeltaUnit unit);
DeltaUnit ParseDeltaUnit(const std::string& name);

struct RelativePoseErrorOptions {
  // The pair distance (evo -d, default 1): a whole number of frames, or metres of path.
  double delta = 1.0;
  DeltaUnit unit = DeltaUnit::kFrames;
  // metres with all_pairs only: the accepted |path − δ| as a fraction of δ (evo -t, default 0.1).
  double relative_tolerance = 0.1;
  // Every start pose instead of consecutive pairs (evo --all_pairs): many more, overlapping pairs,
  // so smoother statistics, at O(n²) cost for metres.
  bool all_pairs = false;
  // Choose the pairs on the reference's path instead of the estimate's (evo --pairs_from_reference):
  // metres of true path, not of the VO's own.
  bool pairs_from_reference = false;

  // Throws std::invalid_argument naming the option and its rule (δ a whole number of frames ≥ 1,
  // metres > 0, tolerance ≥ 0).
  void Validate() const;
};

// A rigid pose: rotation and position (the estimate's after the alignment).
struct PoseSeries {
  std::vector<Eigen::Matrix3d> rotation;
  Eigen::MatrixX3d position;
};

using PosePair = std::pair<Eigen::Index, Eigen::Index>;

// The pairs (i, j), i < j, on `positions` (the estimate's or the reference's, per options).
// Throws std::invalid_argument for bad options or when no pair is found (evo's empty index list).
std::vector<PosePair> RelativePosePairs(const Eigen::MatrixX3d& positions, const RelativePoseErrorOptions& options);

// The error of every pair for `relation` (point_distance_error_ratio: pairs with a zero reference
// distance left out). Throws std::invalid_argument when the series differ in length or lack
// rotations, or a pair lies outside them.
Eigen::VectorXd RelativePoseErrors(const PoseSeries& reference, const PoseSeries& estimate,
                                   const std::vector<PosePair>& pairs, PoseRelation relation);

// The statistics of one relation's errors for one delta setting (a flight's evo RPE figure): evo's
// get_all_statistics, as ErrorStatistics (count 0 and NaN when the delta gave no pair).
struct RelativePoseErrorResult {
  RelativePoseErrorOptions options;
  PoseRelation relation = PoseRelation::kTranslationPart;
  ErrorStatistics statistics;
};

}  // namespace vodoe::estimation
