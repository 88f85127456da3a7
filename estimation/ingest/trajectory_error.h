// The trajectory errors the VO/VIO community reports: the absolute trajectory error (ATE) of an
// aligned estimate against its ground truth, and the relative error over sub-trajectories of
// given lengths (the KITTI / rpg_trajectory_evaluation RPE), computed as evo and
// rpg_trajectory_evaluation compute them, so that their numbers can be compared with vodoe's.
//
//   Eigen::VectorXd e = PositionErrorNorms(aligned_vo, mocap);        // ‖p_gt,i − p̂_es,i‖
//   ErrorStatistics ate = ComputeErrorStatistics(e);                   // ate.rmse, ate.median, …
//   std::vector<double> lengths = DefaultSubtrajectoryLengths(mocap);   // 10 … 50 % of the path
//   RelativeError rpe = RelativeTrajectoryError(vo, vo_q, mocap, mocap_q, lengths[0]);
//
// ATE (Sturm et al., "A Benchmark for the Evaluation of RGB-D SLAM Systems", IROS 2012, eq. 8;
// evo's APE with pose_relation=translation_part): e_i = ‖p_gt,i − (c R p_es,i + t)‖ after the
// alignment (estimation/ingest/trajectory_alignment.h), and its statistics as evo's
// get_all_statistics and rpg's compute_statistics give them: rmse = sqrt(Σ e²/n), mean, median
// (numpy's: the mean of the two middle values for even n), std = sqrt(Σ (e − mean)²/n) (numpy's
// np.std, ddof = 0, not the sample standard deviation), min, max.
//
// RPE (rpg_trajectory_evaluation, compute_trajectory_errors.compute_relative_error and
// trajectory_utils.compute_comparison_indices_length; Zhang & Scaramuzza, IROS 2018, section
// V-B): d_i = the distance travelled along the ground truth up to pair i; for each sub-trajectory
// length L and each start i the end j ≥ i whose d_j is closest to d_i + L, if that is closer
// than max_length_difference·L (rpg: 0.2 L); the relative motions T_gt = T_gt,i⁻¹ T_gt,j and
// T_es = T_es,i⁻¹ T_es,j (its translation multiplied by the alignment's scale c) give the error
// E = T_gt⁻¹ T_es, whose translation norm (m), that norm as a percentage of L, and rotation angle
// arccos((tr R_E − 1)/2) (deg) are the per-pair errors. Rotation and translation of the alignment
// cancel in the relative motions, so the RPE uses the unaligned estimate (only c enters), as rpg
// does. A quirk of rpg reproduced on purpose: it keeps only the starts that found an end, in a
// compacted list, and pairs the k-th found end with the k-th pose (not with the start that found
// it); the two coincide while every start up to the last found one has an end, which holds
// unless the ground truth jumps by more than 2·max_length_difference·L between two samples. A
// length with fewer than 2 pairs has no statistics (count 0, NaN), as rpg computes none.
//
// Rotation APE (evo's APE with pose_relation=rotation_angle_deg): per pair the angle of the error
// pose's rotation R_E = (R_a R_es,i)ᵀ R_gt,i (evo: E = se3_inverse(x_est) · x_ref, the inverse
// as the transpose), in degrees, its angle taken as evo takes it through scipy:
// Rotation.from_matrix (Shepperd's method on the largest of tr R, R₀₀, R₁₁, R₂₂, then the
// quaternion normalised — so a matrix that is orthonormal only to the digits a file prints, as
// KITTI's are, gives evo's number) and as_rotvec's 2·atan2(‖q_xyz‖, |q_w|). Statistics as the ATE's.
//
// Orientations are unit quaternions (Hamilton, as TUM and EuRoC files store them), normalised
// before use as rpg's transformations.quaternion_matrix does.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace vodoe::estimation {

// Statistics of a set of non-negative errors; NaN and count 0 for an empty set.
struct ErrorStatistics {
  double rmse = 0.0, mean = 0.0, median = 0.0, std = 0.0, min = 0.0, max = 0.0;
  Eigen::Index count = 0;
};

ErrorStatistics ComputeErrorStatistics(const Eigen::VectorXd& errors);

// ‖target_i − source_i‖ per row (n × 3 each). Throws std::invalid_argument when the sizes differ.
Eigen::VectorXd PositionErrorNorms(const Eigen::MatrixX3d& source, const Eigen::MatrixX3d& target);

// d_i: the cumulative distance along the rows, d_0 = 0 (rpg's get_distance_from_start).
Eigen::VectorXd DistanceFromStart(const Eigen::MatrixX3d& positions);

// rpg's default sub-trajectory lengths: 10, 20, 30, 40, 50 % of the path length d_{n−1}, each
// truncated (not rounded) to 2 decimals, in metres (Trajectory.compute_boxplot_distances). rpg
// takes the path of the raw ground-truth file, not of the associated pairs.
std::vector<double> DefaultSubtrajectoryLengths(const Eigen::MatrixX3d& ground_truth);

struct RelativeErrorOptions {
  // The largest |d_j − (d_i + L)| of a pair, as a fraction of L (rpg's max_dist_diff = 0.2 L).
  // Smaller keeps pairs closer to the nominal length but drops more of them on sparse logs.
  double max_length_difference = 0.2;
  // c of a similarity alignment: multiplies the estimate's relative translations (rpg's `scale`).
  double scale = 1.0;
};

struct RelativeError {
  double length = 0.0;                  // L, m
  ErrorStatistics translation;          // ‖t_E‖, m
  ErrorStatistics translation_percent;  // 100 ‖t_E‖ / L
  ErrorStatistics rotation_deg;         // angle of R_E, degrees
  // The per-pair errors behind the statistics (for box plots); empty below 2 pairs, and in
  // results read back from a file, which stores the statistics only.
  Eigen::VectorXd translation_errors, rotation_errors_deg;
};

// The RPE of the estimate (positions and orientations, unaligned) against the ground truth at
// the same times (row i ↔ row i) for one length L > 0. Throws std::invalid_argument when sizes
// differ, L is not positive or an orientation is not finite or zero.
RelativeError RelativeTrajectoryError(const Eigen::MatrixX3d& estimate, const std::vector<Eigen::Quaterniond>& estimate_q,
                                      const Eigen::MatrixX3d& ground_truth,
                                      const std::vector<Eigen::Quaterniond>& ground_truth_q, double length,
                                      const RelativeErrorOptions& options = {});

// The rotation angle (rad, in [0, π]) of a 3 × 3 matrix as scipy's Rotation.from_matrix(r).magnitude()
// gives it (see above); r need only be close to a rotation.
double RotationAngle(const Eigen::Matrix3d& r);

// evo's rotation APE angles in degrees, one per pair: the angle of ((R_a R_es,i)ᵀ R_gt,i).
// Throws std::invalid_argument when the lists differ in length.
Eigen::VectorXd RotationErrorDegrees(const std::vector<Eigen::Matrix3d>& estimate, const Eigen::Matrix3d& alignment,
                                     const std::vector<Eigen::Matrix3d>& ground_truth);

// The end index rpg pairs with each start (see above): ends[k] for the k-th pair; exposed for tests.
std::vector<Eigen::Index> SubtrajectoryEnds(const Eigen::VectorXd& distances, double length, double max_difference);

}  // namespace vodoe::estimation
