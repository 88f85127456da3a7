#include "estimation/ingest/trajectory_alignment.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>

namespace vodoe::estimation {
namespace {

std::string Number(double v) {
  std::ostringstream s;
  s.precision(3);
  s << v;
  return s.str();
}

void CheckFinite(const Eigen::MatrixX3d& points, const char* which) {
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    if (!points.row(i).allFinite()) {
      throw std::invalid_argument(std::string("The ") + which + " point " + std::to_string(i) +
                                  " of the alignment is not finite; remove non-finite samples before aligning.");
    }
  }
}

}  // namespace

Eigen::Vector3d Alignment::Apply(const Eigen::Vector3d& x) const { return scale * (rotation * x) + translation; }

Eigen::MatrixX3d Alignment::Apply(const Eigen::MatrixX3d& x) const {
  Eigen::MatrixX3d y = (x * rotation.transpose()) * scale;
  y.rowwise() += translation.transpose();
  return y;
}

Alignment AlignPointSets(const Eigen::MatrixX3d& source, const Eigen::MatrixX3d& target, AlignmentKind kind,
                         const AlignmentOptions& options) {
  if (source.rows() != target.rows()) {
    throw std::invalid_argument("The alignment needs as many source points as target points; found " +
                                std::to_string(source.rows()) + " and " + std::to_string(target.rows()) + ".");
  }
  if (source.rows() == 0) throw std::invalid_argument("The alignment needs at least one pair of points; found none.");
  if (!(options.min_singular_ratio >= 0.0 && options.min_singular_ratio < 1.0)) {
    throw std::invalid_argument("AlignmentOptions::min_singular_ratio must lie in [0, 1), not " +
                                Number(options.min_singular_ratio) + ".");
  }
  CheckFinite(source, "source");
  CheckFinite(target, "target");
  const auto n = static_cast<double>(source.rows());

  Alignment a;
  a.kind = kind;
  a.points = static_cast<int>(source.rows());
  // Means, eq. 34–35.
  const Eigen::Vector3d mu_x = source.colwise().mean().transpose();
  const Eigen::Vector3d mu_y = target.colwise().mean().transpose();

  switch (kind) {
    case AlignmentKind::kNone:
      break;
    case AlignmentKind::kTranslation:
      a.translation = mu_y - mu_x;
      break;
    case AlignmentKind::kRigid:
    case AlignmentKind::kSimilarity: {
      if (source.rows() < 3) {
        throw std::invalid_argument("A " + std::string(AlignmentKindName(kind)) +
                                    " alignment needs at least 3 pairs of points that are not collinear; found " +
                                    std::to_string(source.rows()) + ".");
      }
      const Eigen::MatrixX3d x = source.rowwise() - mu_x.transpose();
      const Eigen::MatrixX3d y = target.rowwise() - mu_y.transpose();
      const double sigma2_x = x.squaredNorm() / n;             // eq. 36
      const Eigen::Matrix3d sigma_xy = (y.transpose() * x) / n;  // eq. 38
      const Eigen::JacobiSVD<Eigen::Matrix3d> svd(sigma_xy, Eigen::ComputeFullU | Eigen::ComputeFullV);
      const Eigen::Vector3d d = svd.singularValues();
      if (!(d[0] > 0.0)) {
        throw std::invalid_argument("The points of the " + std::string(AlignmentKindName(kind)) +
                                    " alignment do not spread (every source or every target point is the same); "
                                    "a rotation cannot be estimated — use alignment 'translation' or 'none'.");
      }
      if (d[1] <= options.min_singular_ratio * d[0]) {
        throw std::invalid_argument(
            "The points of the " + std::string(AlignmentKindName(kind)) +
            " alignment are collinear (second singular value of their cross-covariance " + Number(d[1]) +
            " against " + Number(d[0]) + " m²), so the rotation about their line is not determined; align a "
            "trajectory that turns, or use alignment 'translation' or 'none'.");
      }
      // eq. 39 / 43: the last sign makes R a proper rotation.
      Eigen::Vector3d s = Eigen::Vector3d::Ones();
      if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) s[2] = -1.0;
      a.rotation = svd.matrixU() * s.asDiagonal() * svd.matrixV().transpose();  // eq. 40
      if (kind == AlignmentKind::kSimilarity) a.scale = d.dot(s) / sigma2_x;   // eq. 42
      a.translation = mu_y - a.scale * a.rotation * mu_x;                       // eq. 41
      break;
    }
    case AlignmentKind::kOrigin:
      throw std::invalid_argument(
          "The origin alignment aligns the first poses, not point sets: it needs both logs' orientations "
          "(estimation::AlignOrigins).");
    case AlignmentKind::kPosYaw: {
      const int v = options.vertical_axis;
      if (v < 0 || v > 2) {
        throw std::invalid_argument("AlignmentOptions::vertical_axis must be 0, 1 or 2 (x, y, z), not " +
                                    std::to_string(v) + ".");
      }
      // Columns in the cyclic order (v + 1, v + 2, v): a proper rotation of the axes, so that the
      // yaw about the last column is the rotation about axis v of the original frame.
      const Eigen::Index order[3] = {(v + 1) % 3, (v + 2) % 3, v};
      Eigen::MatrixX3d x(source.rows(), 3), y(target.rows(), 3);
      for (int c = 0; c < 3; ++c) {
        x.col(c) = source.col(order[c]).array() - mu_x[order[c]];
        y.col(c) = target.col(order[c]).array() - mu_y[order[c]];
      }
      const Eigen::Matrix3d h = x.transpose() * y;  // Σ x_i y_iᵀ (rpg's rot_C)
      const double sin_part = h(0, 1) - h(1, 0);
      const double cos_part = h(0, 0) + h(1, 1);
      const double spread = std::sqrt(x.leftCols(2).squaredNorm() * y.leftCols(2).squaredNorm());
      if (!(std::hypot(sin_part, cos_part) > 1e-12 * spread) || !(spread > 0.0)) {
        throw std::invalid_argument(
            "The points of the posyaw alignment have no horizontal spread (no motion across the vertical axis), so the yaw is not "
            "determined; align a trajectory that moves horizontally, or use alignment 'translation' or 'none'.");
      }
      const double theta = std::atan2(sin_part, cos_part);
      a.rotation = Eigen::AngleAxisd(theta, Eigen::Vector3d::Unit(v)).toRotationMatrix();
      a.translation = mu_y - a.rotation * mu_x;
      break;
    }
  }
  a.rms = std::sqrt((target - a.Apply(source)).squaredNorm() / n);
  return a;
}

Alignment AlignOrigins(const Eigen::Vector3d& source_position, const Eigen::Matrix3d& source_rotation,
                       const Eigen::Vector3d& target_position, const Eigen::Matrix3d& target_rotation) {
  if (!source_position.allFinite() || !source_rotation.allFinite() || !target_position.allFinite() ||
      !target_rotation.allFinite()) {
    throw std::invalid_argument("The first poses of the origin alignment are not finite.");
  }
  Alignment a;
  a.kind = AlignmentKind::kOrigin;
  a.points = 1;
  // evo: T_ref,0 · se3_inverse(T_est,0), the inverse as (Rᵀ, −Rᵀ p).
  a.rotation = target_rotation * source_rotation.transpose();
  a.translation = target_rotation * (-(source_rotation.transpose() * source_position)) + target_position;
  return a;
}

const char* AlignmentKindName(AlignmentKind kind) {
  switch (kind) {
    case AlignmentKind::kNone: return "none";
    case AlignmentKind::kTranslation: return "translation";
    case AlignmentKind::kRigid: return "rigid";
    case AlignmentKind::kSimilarity: return "similarity";
    case AlignmentKind::kPosYaw: return "posyaw";
    case AlignmentKind::kOrigin: return "origin";
  }
  return "none";
}

AlignmentKind ParseAlignmentKind(const std::string& name) {
  for (AlignmentKind k : {AlignmentKind::kNone, AlignmentKind::kTranslation, AlignmentKind::kRigid,
                          AlignmentKind::kSimilarity, AlignmentKind::kPosYaw, AlignmentKind::kOrigin}) {
    if (name == AlignmentKindName(k)) return k;
  }
  if (name == "se3") return AlignmentKind::kRigid;
  if (name == "sim3") return AlignmentKind::kSimilarity;
  throw std::invalid_argument("Unknown alignment '" + name +
                              "'; expected none, translation, rigid (se3), similarity (sim3), posyaw or origin.");
}

}  // namespace vodoe::estimation
