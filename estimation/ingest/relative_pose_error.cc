#include "estimation/ingest/relative_pose_error.h"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include <Eigen/Geometry>

#include "estimation/ingest/trajectory_error.h"

namespace vodoe::estimation {
namespace {

std::string Number(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

constexpr PoseRelation kRelations[] = {PoseRelation::kTranslationPart, PoseRelation::kRotationPart,
                                       PoseRelation::kFull,            PoseRelation::kAngleRad,
                                       PoseRelation::kAngleDeg,        PoseRelation::kPointDistance,
                                       PoseRelation::kPointDistanceErrorRatio};

// evo's se3 matrix and se3_inverse: (Rᵀ, −Rᵀ t).
Eigen::Matrix4d Se3(const Eigen::Matrix3d& r, const Eigen::Vector3d& t) {
  Eigen::Matrix4d p = Eigen::Matrix4d::Identity();
  p.topLeftCorner<3, 3>() = r;
  p.topRightCorner<3, 1>() = t;
  return p;
}

Eigen::Matrix4d Se3Inverse(const Eigen::Matrix4d& p) {
  const Eigen::Matrix3d r_inv = p.topLeftCorner<3, 3>().transpose();
  return Se3(r_inv, -(r_inv * p.topRightCorner<3, 1>()));
}

// lie.relative_se3(p1, p2) = se3_inverse(p1) · p2.
Eigen::Matrix4d Relative(const Eigen::Matrix4d& p1, const Eigen::Matrix4d& p2) { return Se3Inverse(p1) * p2; }

double Norm3(const Eigen::RowVector3d& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

}  // namespace

const char* PoseRelationName(PoseRelation relation) {
  switch (relation) {
    case PoseRelation::kTranslationPart: return "trans_part";
    case PoseRelation::kRotationPart: return "rot_part";
    case PoseRelation::kFull: return "full";
    case PoseRelation::kAngleRad: return "angle_rad";
    case PoseRelation::kAngleDeg: return "angle_deg";
    case PoseRelation::kPointDistance: return "point_distance";
    case PoseRelation::kPointDistanceErrorRatio: return "point_distance_error_ratio";
  }
  return "trans_part";
}

PoseRelation ParsePoseRelation(const std::string& name) {
  for (PoseRelation r : kRelations) {
    if (name == PoseRelationName(r)) return r;
  }
  throw std::invalid_argument("unknown pose relation '" + name +
                              "'; expected trans_part, rot_part, full, angle_rad, angle_deg, point_distance or "
                              "point_distance_error_ratio (evo's -r words)");
}

const char* PoseRelationUnit(PoseRelation relation) {
  switch (relation) {
    case PoseRelation::kTranslationPart:
    case PoseRelation::kPointDistance: return "m";
    case PoseRelation::kAngleRad: return "rad";
    case PoseRelation::kAngleDeg: return "deg";
    case PoseRelation::kPointDistanceErrorRatio: return "%";
    case PoseRelation::kRotationPart:
    case PoseRelation::kFull: return "";
  }
  return "";
}

const char* DeltaUnitName(DeltaUnit unit) { return unit == DeltaUnit::kFrames ? "f" : "m"; }

DeltaUnit ParseDeltaUnit(const std::string& name) {
  if (name == "f" || name == "frames") return DeltaUnit::kFrames;
  if (name == "m" || name == "metres" || name == "meters") return DeltaUnit::kMetres;
  throw std::invalid_argument("unknown delta unit '" + name +
                              "'; expected f (frames) or m (metres of path); evo's angle units d and r are not supported");
}

void RelativePoseErrorOptions::Validate() const {
  if (unit == DeltaUnit::kFrames) {
    if (!(delta >= 1.0) || delta != std::floor(delta) || delta > 1e9) {
      throw std::invalid_argument("The RPE delta in frames must be a whole number of frames, 1 or more, not " +
                                  Number(delta) + ".");
    }
  } else if (!(delta > 0.0) || !std::isfinite(delta)) {
    throw std::invalid_argument("The RPE delta in metres must be a positive length, not " + Number(delta) + ".");
  }
  if (!(relative_tolerance >= 0.0) || !std::isfinite(relative_tolerance)) {
    throw std::invalid_argument("The RPE delta tolerance must be a non-negative fraction of delta (evo's -t, default 0.1), not " +
                                Number(relative_tolerance) + ".");
  }
}

std::vector<PosePair> RelativePosePairs(const Eigen::MatrixX3d& positions, const RelativePoseErrorOptions& options) {
  options.Validate();
  const Eigen::Index n = positions.rows();
  std::vector<PosePair> pairs;
  if (options.unit == DeltaUnit::kFrames) {
    const auto delta = static_cast<Eigen::Index>(options.delta);
    if (options.all_pairs) {
      for (Eigen::Index i = 0; i + delta < n; ++i) pairs.emplace_back(i, i + delta);
    } else {
      for (Eigen::Index i = 0; i + delta < n; i += delta) pairs.emplace_back(i, i + delta);
    }
  } else if (options.all_pairs) {
    Eigen::VectorXd d = Eigen::VectorXd::Zero(n);  // np.cumsum of the step norms
    for (Eigen::Index i = 1; i < n; ++i) d[i] = d[i - 1] + Norm3(positions.row(i - 1) - positions.row(i));
    const double tolerance = options.delta * options.relative_tolerance;
    for (Eigen::Index i = 0; i + 1 < n; ++i) {
      Eigen::Index best = -1;
      double best_error = 0.0;
      for (Eigen::Index j = i + 1; j < n; ++j) {
        const double e = std::abs((d[j] - d[i]) - options.delta);
        if (best < 0 || e < best_error) {  // np.argmin: the first of equals
          best = j;
          best_error = e;
        }
      }
      if (best_error > tolerance) continue;
      pairs.emplace_back(i, best);
    }
  } else {
    std::vector<Eigen::Index> ids;
    double path = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (i > 0) path += Norm3(positions.row(i) - positions.row(i - 1));
      if (path >= options.delta) {
        ids.push_back(i);
        path = 0.0;
      }
    }
    for (std::size_t k = 0; k + 1 < ids.size(); ++k) pairs.emplace_back(ids[k], ids[k + 1]);
  }
  if (pairs.empty()) {
    throw std::invalid_argument("The RPE delta " + Number(options.delta) + " " +
                                (options.unit == DeltaUnit::kFrames ? "frames" : "m") + " gives no pair of poses among " +
                                std::to_string(n) + " (path or log too short); choose a smaller delta" +
                                (options.unit == DeltaUnit::kMetres && options.all_pairs ? " or a larger delta_tol" : "") + ".");
  }
  return pairs;
}

Eigen::VectorXd RelativePoseErrors(const PoseSeries& reference, const PoseSeries& estimate,
                                   const std::vector<PosePair>& pairs, PoseRelation relation) {
  const Eigen::Index n = reference.position.rows();
  if (estimate.position.rows() != n) {
    throw std::invalid_argument("The relative pose error needs as many estimate as reference poses; found " +
                                std::to_string(estimate.position.rows()) + " and " + std::to_string(n) + ".");
  }
  const bool positions_only =
      relation == PoseRelation::kPointDistance || relation == PoseRelation::kPointDistanceErrorRatio;
  if (!positions_only && (static_cast<Eigen::Index>(reference.rotation.size()) != n ||
                          static_cast<Eigen::Index>(estimate.rotation.size()) != n)) {
    throw std::invalid_argument(std::string("The relative pose error ") + PoseRelationName(relation) +
                                " needs an orientation for every pose; a log has none.");
  }
  std::vector<double> errors;
  errors.reserve(pairs.size());
  for (const auto& [i, j] : pairs) {
    if (i < 0 || j >= n || i >= j) throw std::invalid_argument("A pose pair of the relative pose error lies outside the poses.");
    if (positions_only) {
      const double ref = Norm3(reference.position.row(i) - reference.position.row(j));
      const double est = Norm3(estimate.position.row(i) - estimate.position.row(j));
      const double e = std::abs(ref - est);
      if (relation == PoseRelation::kPointDistance) {
        errors.push_back(e);
      } else if (ref != 0.0) {
        errors.push_back(e / ref * 100.0);  // np.divide(error, ref) * 100
      }
      continue;
    }
    const auto pose = [](const PoseSeries& s, Eigen::Index k) {
      return Se3(s.rotation[static_cast<std::size_t>(k)], s.position.row(k).transpose());
    };
    const Eigen::Matrix4d q_rel = Relative(pose(reference, i), pose(reference, j));
    const Eigen::Matrix4d p_rel = Relative(pose(estimate, i), pose(estimate, j));
    const Eigen::Matrix4d e = Relative(q_rel, p_rel);
    switch (relation) {
      case PoseRelation::kTranslationPart: errors.push_back(e.topRightCorner<3, 1>().norm()); break;
      case PoseRelation::kRotationPart:
        errors.push_back((e.topLeftCorner<3, 3>() - Eigen::Matrix3d::Identity()).norm());
        break;
      case PoseRelation::kFull: errors.push_back((e - Eigen::Matrix4d::Identity()).norm()); break;
      case PoseRelation::kAngleRad: errors.push_back(RotationAngle(e.topLeftCorner<3, 3>())); break;
      case PoseRelation::kAngleDeg:
        errors.push_back(RotationAngle(e.topLeftCorner<3, 3>()) * (180.0 / std::numbers::pi));
        break;
      default: break;
    }
  }
  return Eigen::Map<const Eigen::VectorXd>(errors.data(), static_cast<Eigen::Index>(errors.size()));
}

}  // namespace vodoe::estimation
