#include "estimation/ingest/first_pose_alignment.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

namespace vodoe::estimation {

Alignment AlignFirstPose(AlignmentKind kind, const Eigen::Vector3d& source_position, const Eigen::Matrix3d& source_rotation,
                         const Eigen::Vector3d& target_position, const Eigen::Matrix3d& target_rotation,
                         const AlignmentOptions& options) {
  if (!source_position.allFinite() || !source_rotation.allFinite() || !target_position.allFinite() ||
      !target_rotation.allFinite()) {
    throw std::invalid_argument("The first poses of the single-pose alignment are not finite.");
  }
  Alignment a;
  a.kind = kind;
  a.points = 1;
  switch (kind) {
    case AlignmentKind::kRigid:
      a.rotation = target_rotation * source_rotation.transpose();
      break;
    case AlignmentKind::kPosYaw: {
      const int v = options.vertical_axis;
      if (v < 0 || v > 2) {
        throw std::invalid_argument("AlignmentOptions::vertical_axis must be 0, 1 or 2 (x, y, z), not " + std::to_string(v) + ".");
      }
      const Eigen::Matrix3d c = source_rotation * target_rotation.transpose();
      const int x = (v + 1) % 3, y = (v + 2) % 3;  // the horizontal axes, cyclic so that (x, y, v) is right-handed
      const double theta = std::atan2(c(x, y) - c(y, x), c(x, x) + c(y, y));
      a.rotation = Eigen::AngleAxisd(theta, Eigen::Vector3d::Unit(v)).toRotationMatrix();
      break;
    }
    case AlignmentKind::kTranslation:
      break;
    case AlignmentKind::kSimilarity:
      throw std::invalid_argument(
          "A similarity alignment needs 2 or more pairs: one pose has no scale (align_frames 1 is rpg's single-frame "
          "alignment, for rigid, posyaw or translation).");
    case AlignmentKind::kNone:
    case AlignmentKind::kOrigin:
      throw std::invalid_argument(std::string("The single-pose alignment applies to rigid, posyaw and translation, not ") +
                                  AlignmentKindName(kind) + ".");
  }
  a.translation = target_position - a.rotation * source_position;
  return a;
}

}  // namespace vodoe::estimation
