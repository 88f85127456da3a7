// The alignment on one pose — rpg_trajectory_evaluation's align_num_frames: 1 — which, unlike a
// fit to point sets (trajectory_alignment.h), uses the first poses' orientations: the view of an
// odometry that starts where the ground truth starts and drifts from there.
//
//   Alignment a = AlignFirstPose(AlignmentKind::kPosYaw, p_vo0, R_vo0, p_mocap0, R_mocap0);
//
// rpg_trajectory_evaluation (commit 8c8ceec, src/rpg_trajectory_evaluation/align_utils.py):
//  - rigid (alignSE3Single):            R = R_gt,0 R_es,0ᵀ, t = p_gt,0 − R p_es,0 — the first estimate
//                                       pose onto the first ground-truth pose, evo's align_origin;
//  - posyaw (alignPositionYawSingle):   C = R_es,0 R_gt,0ᵀ, θ maximising tr(R_z(θ) C) (get_best_yaw:
//                                       θ = atan2(C₀₁ − C₁₀, C₀₀ + C₁₁)), R = R_z(θ), t = p_gt,0 − R p_es,0
//                                       — only the yaw between the first orientations, so gravity's
//                                       roll and pitch of the estimate stay in the error;
//  - translation:                       t = p_gt,0 − p_es,0 (R = I);
//  - similarity:                        refused, as rpg refuses it ("sim3 uses at least 2 frames"):
//                                       one pose has no scale.
// posyaw takes the vertical axis of AlignmentOptions (z by default) in the cyclic order that puts it last,
// as AlignPointSets does. `rms` is left 0 (nothing was fitted); the caller computes the error.
#pragma once

#include <Eigen/Core>

#include "estimation/ingest/trajectory_alignment.h"

namespace vodoe::estimation {

// Throws std::invalid_argument for similarity, none or origin kinds (naming the rule), a vertical
// axis outside 0…2, or poses that are not finite.
Alignment AlignFirstPose(AlignmentKind kind, const Eigen::Vector3d& source_position, const Eigen::Matrix3d& source_rotation,
                         const Eigen::Vector3d& target_position, const Eigen::Matrix3d& target_rotation,
                         const AlignmentOptions& options = {});

}  // namespace vodoe::estimation
