// Least-squares alignment of two associated point sets: the rotation R, translation t and
// (optionally) scale c that carry the source points x_i (the VO positions, in the VO frame)
// closest to the target points y_i (the MOCAP positions, in the MOCAP frame),
//
//   e²(R, t, c) = 1/n Σ_i ‖y_i − (c R x_i + t)‖²,
//
// by the closed form in the Theorem of S. Umeyama, "Least-squares estimation of transformation
// parameters between two point patterns", IEEE TPAMI 13(4):376–380, 1991 (the paper's equation
// numbers; Eigen's Umeyama.h cites the same):
//
//   μ_x, μ_y        the means                                          (eq. 34, 35)
//   σ_x²            the variance of the source about its mean          (eq. 36)
//   Σ_xy = 1/n Σ (y_i − μ_y)(x_i − μ_x)ᵀ = U D Vᵀ (SVD)                  (eq. 38)
//   S = diag(1, 1, det(U) det(V))                                      (eq. 39, and eq. 43
//                                                     for rank Σ_xy = 2, where det Σ_xy = 0)
//   R = U S Vᵀ                                                         (eq. 40)
//   c = tr(D S) / σ_x²         (similarity only; c = 1 otherwise)      (eq. 42)
//   t = μ_y − c R μ_x                                                  (eq. 41)
//
// S is the reflection fix: without it U Vᵀ can be a reflection (det −1) when the data are noisy
// or reflected; with it R is the best proper rotation. The choice of S by det(U) det(V) rather
// than by the sign of det Σ_xy is what makes coplanar point sets (rank 2, det Σ_xy = 0 — a flight
// at one height) work; R is unique when rank Σ_xy ≥ 2 (the Theorem's condition rank ≥ m − 1), so
// collinear or coincident points are refused with an error rather than given an arbitrary
// rotation about their line.
//
//   Alignment a = AlignPointSets(vo, mocap, AlignmentKind::kRigid);   // n × 3 each, row i ↔ row i
//   Eigen::MatrixX3d vo_in_mocap_frame = a.Apply(vo);
//   a.rms;                                     // sqrt(e²) at the solution, m
//
// Position + yaw (posyaw, 4 DoF: R = R_z(θ), t; c = 1), the alignment VIO evaluations use since
// gravity makes roll and pitch observable (Zhang & Scaramuzza, "A Tutorial on Quantitative
// Trajectory Evaluation for Visual(-Inertial) Odometry", IROS 2018, section IV-A): both frames
// must have z along gravity (or the AlignmentOptions::vertical_axis, the axes then taken in the
// cyclic order that puts it last, so the same formula yaws about it). With the centred sums H = Σ (x_i − μ_x)(y_i − μ_y)ᵀ,
//   maximise Σ (y_i − μ_y)ᵀ R_z(θ) (x_i − μ_x) = tr(R_z(θ) H) = cos θ (H₀₀ + H₁₁) + sin θ (H₀₁ − H₁₀) + H₂₂
//   θ = atan2(H₀₁ − H₁₀, H₀₀ + H₁₁),   t = μ_y − R_z(θ) μ_x,
// the closed form of rpg_trajectory_evaluation's align_trajectory.get_best_yaw (which writes θ
// as π/2 − atan2(B, A), the same angle) used by its align_umeyama(..., yaw_only=True).
//
// Relation to the TUM RGB-D benchmark tools: evaluate_ate.py's align() is this computation
// without scale (model = estimate, data = ground truth; it tests det(U) det(V) for the sign as
// eq. 43 does), and its "absolute trajectory error" RMSE is `rms` here. The tools have no
// similarity or translation-only mode; evaluate_rpe.py aligns nothing.
#pragma once

#include <string>

#include <Eigen/Core>

namespace vodoe::estimation {

enum class AlignmentKind {
  kNone,         // R = I, t = 0, c = 1: both logs are in the same frame (the thesis, section 1.3.5)
  kTranslation,  // R = I, c = 1, t = μ_y − μ_x: the frames differ by an offset of the origin
  kRigid,        // R, t (SE(3)): VO and MOCAP frames differ by a rigid transform
  kSimilarity,   // c, R, t (Sim(3)): also an unknown scale (monocular VO)
  kPosYaw,       // R_z(θ), t (4 DoF): VIO, whose roll and pitch are observable through gravity
  kOrigin,       // the first pose onto the first pose (evo's --align_origin): AlignOrigins, needs orientations
};

struct AlignmentOptions {
  // Rigid and similarity alignment need Σ_xy of rank ≥ 2; its second singular value below
  // this fraction of the first is treated as rank 1 (collinear points). The singular values are
  // products of spreads (m²), so 1e-6 refuses a path whose second spread is under about a
  // thousandth of the first (1 mm across a 1 m line), where the rotation about the line would
  // be fitted to the noise.
  double min_singular_ratio = 1e-6;
  // posyaw: the axis (0, 1, 2 = x, y, z) of both frames that gravity is along, about which the
  // yaw is fitted. z is the VIO convention (and rpg's); a KITTI camera frame has gravity along y.
  int vertical_axis = 2;
};

// The transform y ≈ c R x + t and its residual.
struct Alignment {
  AlignmentKind kind = AlignmentKind::kNone;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double scale = 1.0;
  double rms = 0.0;  // sqrt(1/n Σ ‖y_i − (c R x_i + t)‖²), in the target's unit
  int points = 0;    // n

  // c R x + t for one point, or for each row of an n × 3 matrix.
  Eigen::Vector3d Apply(const Eigen::Vector3d& x) const;
  Eigen::MatrixX3d Apply(const Eigen::MatrixX3d& x) const;
};

// The least-squares alignment of `source` onto `target` (rows associated one to one).
// Throws std::invalid_argument when the sets differ in size, are empty, hold a non-finite value,
// or — for rigid and similarity — are degenerate (fewer than 3 points, or collinear /
// coincident, see AlignmentOptions), or — for posyaw — have no horizontal spread (θ undetermined),
// naming the problem and the fix.
Alignment AlignPointSets(const Eigen::MatrixX3d& source, const Eigen::MatrixX3d& target, AlignmentKind kind,
                         const AlignmentOptions& options = {});

// The origin alignment of evo's align_origin: the transform T = T_y,0 T_x,0⁻¹ that carries the
// first source pose onto the first target pose (R = R_y,0 R_x,0ᵀ, t = p_y,0 − R p_x,0, c = 1), so
// that the error grows from zero at the start as the VO drifts — the view of odometry without
// any fitted alignment. `rms` is left 0 (no points were fitted); the caller computes the error.
Alignment AlignOrigins(const Eigen::Vector3d& source_position, const Eigen::Matrix3d& source_rotation,
                       const Eigen::Vector3d& target_position, const Eigen::Matrix3d& target_rotation);

// "none" / "translation" / "rigid" / "similarity" / "posyaw" / "origin" and back; the parser also takes
// the names of evo and rpg_trajectory_evaluation ("se3" = rigid, "sim3" = similarity) and throws
// std::invalid_argument naming the word and the choices.
const char* AlignmentKindName(AlignmentKind kind);
AlignmentKind ParseAlignmentKind(const std::string& name);

}  // namespace vodoe::estimation
