#include "estimation/ingest/trajectory_error.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace vodoe::estimation {
namespace {

// rpg's Trajectory.truncate(x, 2): math.trunc(x · 100) / 100.
double Truncate2(double x) { return std::trunc(x * 100.0) / 100.0; }

Eigen::Matrix3d RotationOf(const Eigen::Quaterniond& q, const char* which, std::size_t i) {
  const double nq = q.squaredNorm();
  if (!std::isfinite(nq) || !(nq > 0.0)) {
    throw std::invalid_argument(std::string("The ") + which + " orientation " + std::to_string(i) +
                                " is not a finite non-zero quaternion; the relative error needs every orientation.");
  }
  return q.normalized().toRotationMatrix();
}

}  // namespace

ErrorStatistics ComputeErrorStatistics(const Eigen::VectorXd& errors) {
  ErrorStatistics s;
  s.count = errors.size();
  if (errors.size() == 0) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    s.rmse = s.mean = s.median = s.std = s.min = s.max = nan;
    return s;
  }
  const auto n = static_cast<double>(errors.size());
  s.rmse = std::sqrt(errors.squaredNorm() / n);
  s.mean = errors.mean();
  s.std = std::sqrt((errors.array() - s.mean).square().sum() / n);  // np.std, ddof = 0
  s.min = errors.minCoeff();
  s.max = errors.maxCoeff();
  std::vector<double> sorted(errors.data(), errors.data() + errors.size());
  std::sort(sorted.begin(), sorted.end());
  const std::size_t m = sorted.size() / 2;
  s.median = sorted.size() % 2 == 1 ? sorted[m] : 0.5 * (sorted[m - 1] + sorted[m]);
  return s;
}

Eigen::VectorXd PositionErrorNorms(const Eigen::MatrixX3d& source, const Eigen::MatrixX3d& target) {
  if (source.rows() != target.rows()) {
    throw std::invalid_argument("The position errors need as many estimate as ground-truth positions; found " +
                                std::to_string(source.rows()) + " and " + std::to_string(target.rows()) + ".");
  }
  return (target - source).rowwise().norm();
}

Eigen::VectorXd DistanceFromStart(const Eigen::MatrixX3d& positions) {
  Eigen::VectorXd d = Eigen::VectorXd::Zero(positions.rows());
  for (Eigen::Index i = 1; i < positions.rows(); ++i) {
    const Eigen::RowVector3d step = positions.row(i) - positions.row(i - 1);
    d[i] = d[i - 1] + std::sqrt(step[0] * step[0] + step[1] * step[1] + step[2] * step[2]);
  }
  return d;
}

std::vector<double> DefaultSubtrajectoryLengths(const Eigen::MatrixX3d& ground_truth) {
  const Eigen::VectorXd d = DistanceFromStart(ground_truth);
  const double length = d.size() == 0 ? 0.0 : d[d.size() - 1];
  std::vector<double> lengths;
  for (double pct : {0.1, 0.2, 0.3, 0.4, 0.5}) lengths.push_back(Truncate2(pct * length));
  return lengths;
}

std::vector<Eigen::Index> SubtrajectoryEnds(const Eigen::VectorXd& distances, double length, double max_difference) {
  // rpg scans every j ≥ i and keeps the first j with the strictly smallest |d_j − (d_i + L)| below
  // max_difference. d is non-decreasing, so that j is the first index of the largest value below
  // the target or the first index at or above it (|·| is monotone on each side), whichever is
  // closer, the lower one on a tie.
  std::vector<Eigen::Index> ends;
  const double* d = distances.data();
  const Eigen::Index n = distances.size();
  for (Eigen::Index i = 0; i < n; ++i) {
    const double target = d[i] + length;
    const Eigen::Index above = std::lower_bound(d + i, d + n, target) - d;
    Eigen::Index best = -1;
    double error = max_difference;
    if (above > i) {
      const Eigen::Index below = std::lower_bound(d + i, d + above, d[above - 1]) - d;
      const double e = std::abs(d[below] - target);
      if (e < error) {
        best = below;
        error = e;
      }
    }
    if (above < n) {
      const double e = std::abs(d[above] - target);
      if (e < error) best = above;
    }
    if (best >= 0) ends.push_back(best);
  }
  return ends;
}

double RotationAngle(const Eigen::Matrix3d& r) {
  // scipy.spatial.transform.Rotation.from_matrix (Shepperd): the largest of the diagonal and the
  // trace decides which quaternion component is computed from it; the others from the
  // off-diagonal sums and differences. Then as_rotvec's angle of the normalised quaternion.
  const double trace = r(0, 0) + r(1, 1) + r(2, 2);
  const double decision[4] = {r(0, 0), r(1, 1), r(2, 2), trace};
  int choice = 0;
  for (int c = 1; c < 4; ++c) {
    if (decision[c] > decision[choice]) choice = c;  // numpy argmax: the first of equals
  }
  double q[4];  // x, y, z, w
  if (choice != 3) {
    const int i = choice, j = (i + 1) % 3, k = (j + 1) % 3;
    q[i] = 1.0 - decision[3] + 2.0 * r(i, i);
    q[j] = r(j, i) + r(i, j);
    q[k] = r(k, i) + r(i, k);
    q[3] = r(k, j) - r(j, k);
  } else {
    q[0] = r(2, 1) - r(1, 2);
    q[1] = r(0, 2) - r(2, 0);
    q[2] = r(1, 0) - r(0, 1);
    q[3] = 1.0 + decision[3];
  }
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (double& c : q) c /= norm;
  const double xyz = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
  return 2.0 * std::atan2(xyz, std::abs(q[3]));
}

Eigen::VectorXd RotationErrorDegrees(const std::vector<Eigen::Matrix3d>& estimate, const Eigen::Matrix3d& alignment,
                                     const std::vector<Eigen::Matrix3d>& ground_truth) {
  if (estimate.size() != ground_truth.size()) {
    throw std::invalid_argument("The rotation error needs as many estimate as ground-truth orientations; found " +
                                std::to_string(estimate.size()) + " and " + std::to_string(ground_truth.size()) + ".");
  }
  Eigen::VectorXd deg(static_cast<Eigen::Index>(estimate.size()));
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    const Eigen::Matrix3d aligned = alignment * estimate[i];
    deg[static_cast<Eigen::Index>(i)] = RotationAngle(aligned.transpose() * ground_truth[i]) * (180.0 / std::numbers::pi);
  }
  return deg;
}

RelativeError RelativeTrajectoryError(const Eigen::MatrixX3d& estimate, const std::vector<Eigen::Quaterniond>& estimate_q,
                                      const Eigen::MatrixX3d& ground_truth,
                                      const std::vector<Eigen::Quaterniond>& ground_truth_q, double length,
                                      const RelativeErrorOptions& options) {
  const auto n = static_cast<std::size_t>(estimate.rows());
  if (static_cast<std::size_t>(ground_truth.rows()) != n || estimate_q.size() != n || ground_truth_q.size() != n) {
    throw std::invalid_argument("The relative error needs one estimate and one ground-truth pose per pair; found " +
                                std::to_string(estimate.rows()) + " and " + std::to_string(ground_truth.rows()) +
                                " positions, " + std::to_string(estimate_q.size()) + " and " +
                                std::to_string(ground_truth_q.size()) + " orientations.");
  }
  if (!(length > 0.0) || !std::isfinite(length)) {
    throw std::invalid_argument("The sub-trajectory length of the relative error must be a positive number of metres, not " +
                                std::to_string(length) + ".");
  }
  RelativeError r;
  r.length = length;
  const std::vector<Eigen::Index> ends =
      SubtrajectoryEnds(DistanceFromStart(ground_truth), length, options.max_length_difference * length);
  if (ends.size() < 2) {  // rpg: "Too few samples! Will not compute."
    r.translation = r.translation_percent = r.rotation_deg = ComputeErrorStatistics(Eigen::VectorXd());
    return r;
  }
  Eigen::VectorXd trans(static_cast<Eigen::Index>(ends.size())), rot(static_cast<Eigen::Index>(ends.size()));
  for (std::size_t k = 0; k < ends.size(); ++k) {
    const auto c = static_cast<std::size_t>(ends[k]);
    const Eigen::Matrix3d r_e1 = RotationOf(estimate_q[k], "estimate", k);
    const Eigen::Matrix3d r_e2 = RotationOf(estimate_q[c], "estimate", c);
    const Eigen::Matrix3d r_g1 = RotationOf(ground_truth_q[k], "ground-truth", k);
    const Eigen::Matrix3d r_g2 = RotationOf(ground_truth_q[c], "ground-truth", c);
    const auto ki = static_cast<Eigen::Index>(k), ci = static_cast<Eigen::Index>(c);
    // T_1⁻¹ T_2 = (R_1ᵀ R_2, R_1ᵀ (p_2 − p_1)).
    const Eigen::Matrix3d r_es = r_e1.transpose() * r_e2;
    const Eigen::Vector3d t_es =
        options.scale * (r_e1.transpose() * (estimate.row(ci) - estimate.row(ki)).transpose());
    const Eigen::Matrix3d r_gt = r_g1.transpose() * r_g2;
    const Eigen::Vector3d t_gt = r_g1.transpose() * (ground_truth.row(ci) - ground_truth.row(ki)).transpose();
    // E = T_gt⁻¹ T_es = (R_gtᵀ R_es, R_gtᵀ (t_es − t_gt)); rpg rotates E into the world frame by
    // R_es,2, which changes neither ‖t_E‖ nor the angle of R_E.
    const Eigen::Matrix3d r_err = r_gt.transpose() * r_es;
    trans[ki] = (r_gt.transpose() * (t_es - t_gt)).norm();
    rot[ki] = std::acos(std::clamp((r_err.trace() - 1.0) / 2.0, -1.0, 1.0)) * 180.0 / std::numbers::pi;
  }
  r.translation = ComputeErrorStatistics(trans);
  r.translation_percent = ComputeErrorStatistics(trans * (100.0 / length));
  r.rotation_deg = ComputeErrorStatistics(rot);
  r.translation_errors = trans;
  r.rotation_errors_deg = rot;
  return r;
}

}  // namespace vodoe::estimation
