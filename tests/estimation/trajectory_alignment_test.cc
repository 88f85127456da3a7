// Umeyama alignment (estimation/ingest/trajectory_alignment.h): a known random SE(3) and Sim(3)
// is recovered to rounding from noise-free points; a reflected point set gives a proper
// rotation (the reflection fix of eq. 39/43), exactly for coplanar points; the rigid solution is
// a least-squares minimum; collinear and coincident points are refused with a message.
#include <cmath>
#include <random>
#include <string>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <gtest/gtest.h>

#include "estimation/ingest/trajectory_alignment.h"

namespace vodoe::estimation {
namespace {

constexpr double kExact = 1e-12;  // relative: noise-free data are recovered to rounding

Eigen::MatrixX3d RandomPoints(int n, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::MatrixX3d p(n, 3);
  for (int i = 0; i < n; ++i) p.row(i) << 2.0 * g(rng), 1.5 * g(rng), 0.7 * g(rng);
  return p;
}

Eigen::Matrix3d RandomRotation(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  return q.normalized().toRotationMatrix();
}

Eigen::MatrixX3d Transform(const Eigen::MatrixX3d& x, double c, const Eigen::Matrix3d& r, const Eigen::Vector3d& t) {
  Eigen::MatrixX3d y = c * x * r.transpose();
  y.rowwise() += t.transpose();
  return y;
}

std::string ErrorOf(const Eigen::MatrixX3d& x, const Eigen::MatrixX3d& y, AlignmentKind kind) {
  try {
    AlignPointSets(x, y, kind);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(TrajectoryAlignment, RecoversKnownRigidTransformExactly) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::MatrixX3d x = RandomPoints(50, rng);
    const Eigen::Matrix3d r = RandomRotation(rng);
    const Eigen::Vector3d t(3.0 * trial, -1.0, 0.25);
    const Alignment a = AlignPointSets(x, Transform(x, 1.0, r, t), AlignmentKind::kRigid);
    EXPECT_LT((a.rotation - r).norm(), kExact * 10) << "trial " << trial;
    EXPECT_LT((a.translation - t).norm(), kExact * 100 * (1.0 + t.norm())) << "trial " << trial;
    EXPECT_EQ(a.scale, 1.0);
    EXPECT_LT(a.rms, 1e-12 * (1.0 + t.norm()));
    EXPECT_NEAR(a.rotation.determinant(), 1.0, 1e-12);
  }
}

TEST(TrajectoryAlignment, RecoversKnownSimilarityTransformExactly) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::MatrixX3d x = RandomPoints(40, rng);
    const Eigen::Matrix3d r = RandomRotation(rng);
    const Eigen::Vector3d t(-2.0, 0.5 * trial, 4.0);
    const double c = 0.3 + 0.2 * trial;
    const Alignment a = AlignPointSets(x, Transform(x, c, r, t), AlignmentKind::kSimilarity);
    EXPECT_NEAR(a.scale, c, kExact * 10 * c) << "trial " << trial;
    EXPECT_LT((a.rotation - r).norm(), kExact * 10) << "trial " << trial;
    EXPECT_LT((a.translation - t).norm(), kExact * 100 * (1.0 + t.norm())) << "trial " << trial;
    EXPECT_LT(a.rms, 1e-11 * (1.0 + t.norm()));
    // Rigid alignment of the same data cannot absorb the scale.
    if (std::abs(c - 1.0) > 0.1) {
      EXPECT_GT(AlignPointSets(x, Transform(x, c, r, t), AlignmentKind::kRigid).rms, 1e-3);
    }
  }
}

TEST(TrajectoryAlignment, TranslationOnlyIsTheDifferenceOfMeans) {
  std::mt19937_64 rng(3);
  const Eigen::MatrixX3d x = RandomPoints(30, rng);
  const Eigen::Vector3d t(0.1, -0.2, 0.3);
  const Alignment a = AlignPointSets(x, Transform(x, 1.0, Eigen::Matrix3d::Identity(), t), AlignmentKind::kTranslation);
  EXPECT_LT((a.translation - t).norm(), 1e-14);
  EXPECT_TRUE(a.rotation.isIdentity(0.0));
  EXPECT_LT(a.rms, 1e-14);
  const Alignment none = AlignPointSets(x, x, AlignmentKind::kNone);
  EXPECT_EQ(none.rms, 0.0);
  EXPECT_TRUE(none.translation.isZero(0.0));
}

TEST(TrajectoryAlignment, ReflectedCoplanarPointsGiveAnExactProperRotation) {
  // A planar path (a flight at one height): reflecting it in a vertical plane is, on the plane,
  // a rotation by π about the mirror line, so a proper rotation maps it exactly. Here det Σ_xy = 0
  // and only the det(U) det(V) test (eq. 43) finds it; U Vᵀ alone is a reflection.
  std::mt19937_64 rng(5);
  Eigen::MatrixX3d x = RandomPoints(25, rng);
  x.col(2).setConstant(1.5);
  Eigen::MatrixX3d y = x;
  y.col(0) = -y.col(0);  // mirror x → −x
  const Alignment a = AlignPointSets(x, y, AlignmentKind::kRigid);
  EXPECT_NEAR(a.rotation.determinant(), 1.0, 1e-12);
  EXPECT_LT(a.rms, 1e-12);
}

TEST(TrajectoryAlignment, ReflectedSpatialPointsGiveTheBestProperRotation) {
  std::mt19937_64 rng(9);
  const Eigen::MatrixX3d x = RandomPoints(60, rng);
  Eigen::MatrixX3d y = x;
  y.col(2) = -y.col(2);  // a mirror image: no rotation maps it exactly
  const Alignment a = AlignPointSets(x, y, AlignmentKind::kRigid);
  EXPECT_NEAR(a.rotation.determinant(), 1.0, 1e-12);
  EXPECT_GT(a.rms, 0.1);
  // A least-squares minimum over SO(3) × R³: small rotations about each axis (with the translation
  // re-fitted, t = μ_y − R μ_x) only increase the residual.
  const Eigen::Vector3d mu_x = x.colwise().mean().transpose(), mu_y = y.colwise().mean().transpose();
  for (int axis = 0; axis < 3; ++axis) {
    for (double angle : {-1e-3, 1e-3}) {
      const Eigen::Matrix3d r = a.rotation * Eigen::AngleAxisd(angle, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
      const Eigen::MatrixX3d fitted = Transform(x, 1.0, r, mu_y - r * mu_x);
      const double rms = std::sqrt((y - fitted).squaredNorm() / static_cast<double>(x.rows()));
      EXPECT_GT(rms, a.rms) << "axis " << axis << " angle " << angle;
    }
  }
}

TEST(TrajectoryAlignment, CollinearPointsAreAClearError) {
  Eigen::MatrixX3d x(20, 3);
  for (int i = 0; i < 20; ++i) x.row(i) << 0.1 * i, 0.2 * i, 1.0;
  const std::string rigid = ErrorOf(x, x, AlignmentKind::kRigid);
  EXPECT_NE(rigid.find("collinear"), std::string::npos) << rigid;
  EXPECT_NE(rigid.find("use alignment 'translation' or 'none'"), std::string::npos) << rigid;
  EXPECT_NE(ErrorOf(x, x, AlignmentKind::kSimilarity).find("collinear"), std::string::npos);
  // Translation-only alignment needs no spread.
  EXPECT_LT(AlignPointSets(x, x, AlignmentKind::kTranslation).rms, 1e-15);
}

TEST(TrajectoryAlignment, CoincidentPointsSizeMismatchAndNonFiniteAreErrors) {
  const Eigen::MatrixX3d same = Eigen::MatrixX3d::Ones(10, 3);
  EXPECT_NE(ErrorOf(same, same, AlignmentKind::kRigid).find("do not spread"), std::string::npos);
  EXPECT_NE(ErrorOf(same, Eigen::MatrixX3d::Ones(9, 3), AlignmentKind::kNone).find("as many source points"),
            std::string::npos);
  EXPECT_NE(ErrorOf(same.topRows(2), same.topRows(2), AlignmentKind::kRigid).find("at least 3 pairs"),
            std::string::npos);
  Eigen::MatrixX3d bad = same;
  bad(4, 1) = std::nan("");
  EXPECT_NE(ErrorOf(bad, same, AlignmentKind::kTranslation).find("source point 4"), std::string::npos);
  EXPECT_EQ(ParseAlignmentKind("similarity"), AlignmentKind::kSimilarity);
  EXPECT_EQ(ParseAlignmentKind("se3"), AlignmentKind::kRigid);
  EXPECT_EQ(ParseAlignmentKind("sim3"), AlignmentKind::kSimilarity);
  EXPECT_EQ(ParseAlignmentKind("posyaw"), AlignmentKind::kPosYaw);
  EXPECT_THROW(ParseAlignmentKind("affine"), std::invalid_argument);
}

TEST(TrajectoryAlignment, PosYawRecoversAKnownYawAndTranslationExactly) {
  std::mt19937_64 rng(7);
  const Eigen::MatrixX3d x = RandomPoints(50, rng);
  for (double yaw : {0.3, 2.9, -2.2}) {
    const Eigen::Matrix3d r = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Vector3d t(0.4, -1.2, 2.5);
    const Alignment a = AlignPointSets(x, Transform(x, 1.0, r, t), AlignmentKind::kPosYaw);
    EXPECT_LT((a.rotation - r).norm(), kExact) << yaw;
    EXPECT_LT((a.translation - t).norm(), kExact * 10) << yaw;
    EXPECT_EQ(a.scale, 1.0);
    EXPECT_LT(a.rms, 1e-12);
  }
}

TEST(TrajectoryAlignment, PosYawIsTheLeastSquaresYawAndKeepsGravity) {
  // Noisy target under a rotation with roll and pitch: posyaw keeps z (R e_z = e_z) and its yaw
  // is the minimum of the residual over a fine scan of yaws (the closed form is the optimum).
  std::mt19937_64 rng(11);
  const Eigen::MatrixX3d x = RandomPoints(80, rng);
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(0.8, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitX())).toRotationMatrix();
  Eigen::MatrixX3d y = Transform(x, 1.0, r, Eigen::Vector3d(1, 2, 3));
  std::normal_distribution<double> g(0.0, 0.02);
  for (Eigen::Index i = 0; i < y.rows(); ++i) y.row(i) += Eigen::RowVector3d(g(rng), g(rng), g(rng));
  const Alignment a = AlignPointSets(x, y, AlignmentKind::kPosYaw);
  EXPECT_LT((a.rotation * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ()).norm(), kExact);
  const double yaw = std::atan2(a.rotation(1, 0), a.rotation(0, 0));
  for (double d : {-1e-3, 1e-3}) {
    Alignment b = a;
    b.rotation = Eigen::AngleAxisd(yaw + d, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    b.translation = y.colwise().mean().transpose() - b.rotation * x.colwise().mean().transpose();
    EXPECT_GT((y - b.Apply(x)).norm(), (y - a.Apply(x)).norm()) << d;
  }
  // A path that only moves vertically has no yaw.
  Eigen::MatrixX3d vertical = Eigen::MatrixX3d::Zero(10, 3);
  for (int i = 0; i < 10; ++i) vertical(i, 2) = i;
  EXPECT_NE(ErrorOf(vertical, vertical, AlignmentKind::kPosYaw).find("no horizontal spread"), std::string::npos);
}

}  // namespace
}  // namespace vodoe::estimation

namespace vodoe::estimation {
namespace {

TEST(TrajectoryAlignment, PosYawAboutAnotherVerticalAxisRecoversARotationAboutIt) {
  // KITTI's camera frames have gravity along y: with vertical_axis = 1 posyaw fits a rotation
  // about y (and leaves y alone), exactly as it fits a yaw about z by default.
  std::mt19937_64 rng(11);
  const Eigen::MatrixX3d x = RandomPoints(40, rng);
  for (int axis : {0, 1}) {
    const Eigen::Matrix3d r = Eigen::AngleAxisd(1.1, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
    const Eigen::Vector3d t(0.4, -1.2, 2.5);
    const Alignment a = AlignPointSets(x, Transform(x, 1.0, r, t), AlignmentKind::kPosYaw, {.vertical_axis = axis});
    EXPECT_LT((a.rotation - r).norm(), kExact) << axis;
    EXPECT_LT(a.rms, 1e-12) << axis;
    // About z it cannot follow a rotation about another axis.
    EXPECT_GT(AlignPointSets(x, Transform(x, 1.0, r, t), AlignmentKind::kPosYaw).rms, 0.1) << axis;
  }
  EXPECT_THROW(AlignPointSets(x, x, AlignmentKind::kPosYaw, {.vertical_axis = 3}), std::invalid_argument);
}

}  // namespace
}  // namespace vodoe::estimation

namespace vodoe::estimation {
namespace {

TEST(TrajectoryAlignment, OriginAlignmentCarriesTheFirstPoseOntoTheFirstPose) {
  std::mt19937_64 rng(5);
  const Eigen::Matrix3d r_source = RandomRotation(rng), r_target = RandomRotation(rng);
  const Eigen::Vector3d p_source(1.0, -2.0, 0.5), p_target(-0.3, 4.0, 1.2);
  const Alignment a = AlignOrigins(p_source, r_source, p_target, r_target);
  EXPECT_EQ(a.kind, AlignmentKind::kOrigin);
  EXPECT_LT((a.Apply(p_source) - p_target).norm(), kExact);
  EXPECT_LT((a.rotation * r_source - r_target).norm(), kExact);
  EXPECT_EQ(a.scale, 1.0);
  EXPECT_EQ(ParseAlignmentKind("origin"), AlignmentKind::kOrigin);
  EXPECT_NE(ErrorOf(p_source.transpose(), p_target.transpose(), AlignmentKind::kOrigin).find("needs both logs' orientations"),
            std::string::npos);
}

}  // namespace
}  // namespace vodoe::estimation
