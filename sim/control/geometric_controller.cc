#include "sim/control/geometric_controller.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace vodoe::sim {

void GeometricControllerOptions::Validate() const {
  for (const auto& [name, v] : {std::pair{"position_bandwidth", position_bandwidth},
                                std::pair{"position_damping", position_damping},
                                std::pair{"attitude_bandwidth", attitude_bandwidth},
                                std::pair{"attitude_damping", attitude_damping},
                                std::pair{"max_tilt", max_tilt}}) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      std::ostringstream msg;
      msg << "The controller setting " << name << " = " << v << " must be a positive number.";
      throw std::invalid_argument(msg.str());
    }
  }
  if (max_tilt >= 1.5) throw std::invalid_argument("The controller setting max_tilt must be below 1.5 rad.");
}

GeometricController::GeometricController(const QuadrotorParams& params,
                                         const GeometricControllerOptions& options)
    : params_(params), options_(options) {
  options_.Validate();
  const double wx = options_.position_bandwidth, wr = options_.attitude_bandwidth;
  kx_ = params_.mass * wx * wx;
  kv_ = 2.0 * options_.position_damping * params_.mass * wx;
  kr_ = params_.inertia * wr * wr;
  kw_ = params_.inertia * 2.0 * options_.attitude_damping * wr;
  tan_max_tilt_ = std::tan(options_.max_tilt);
}

ControlOutput GeometricController::Compute(const ReferenceState& ref, const VehicleEstimate& est) const {
  const double m = params_.mass, g = params_.gravity;
  const Eigen::Matrix3d r = est.attitude.toRotationMatrix();
  const Eigen::Vector3d e3 = Eigen::Vector3d::UnitZ();
  // Position loop (eq. 15 of Lee et al. with z up): desired force in the world frame.
  const Eigen::Vector3d ex = est.position - ref.position;
  const Eigen::Vector3d ev = est.velocity - ref.velocity;
  Eigen::Vector3d force = -kx_ * ex - kv_ * ev + m * g * e3 + m * ref.acceleration;
  // Limit the tilt of the thrust vector, keeping its vertical component.
  force.z() = std::max(force.z(), 0.1 * m * g);
  const double horizontal = force.head<2>().norm();
  const double max_horizontal = force.z() * tan_max_tilt_;
  if (horizontal > max_horizontal) force.head<2>() *= max_horizontal / horizontal;
  const Eigen::Vector3d b3d = force.normalized();
  ControlOutput out;
  out.thrust = force.dot(r.col(2));
  // Desired attitude (eq. 16–17): b3 along the force, b1 as close as possible to the yaw.
  // The only trigonometry of a control step: one sincos of the reference yaw.
  const Eigen::Vector3d b1c(std::cos(ref.yaw), std::sin(ref.yaw), 0.0);
  const Eigen::Vector3d b2d = b3d.cross(b1c).normalized();
  Eigen::Matrix3d rd;
  rd.col(0) = b2d.cross(b3d);
  rd.col(1) = b2d;
  rd.col(2) = b3d;
  // Desired body rates by differential flatness: h = (m/f)(j − (b3·j) b3), Ω_d = (−h·b2, h·b1, ψ̇ e3·b3).
  const double f = std::max(force.norm(), 1e-6);
  const Eigen::Vector3d h = (m / f) * (ref.jerk - b3d.dot(ref.jerk) * b3d);
  const Eigen::Vector3d omega_d(-h.dot(rd.col(1)), h.dot(rd.col(0)), ref.yaw_rate * b3d.z());
  // Attitude loop (eq. 18–20). With M = R_dᵀR, R_dᵀR − RᵀR_d = M − Mᵀ, so e_R needs only the
  // off-diagonal entries of M; RᵀR_dΩ_d is two matrix-vector products.
  const Eigen::Vector3d er(0.5 * (rd.col(2).dot(r.col(1)) - rd.col(1).dot(r.col(2))),
                           0.5 * (rd.col(0).dot(r.col(2)) - rd.col(2).dot(r.col(0))),
                           0.5 * (rd.col(1).dot(r.col(0)) - rd.col(0).dot(r.col(1))));
  const Eigen::Vector3d ew = est.body_rates - r.transpose() * (rd * omega_d);
  const Eigen::Vector3d j_omega = params_.inertia.cwiseProduct(est.body_rates);
  out.torque = -kr_.cwiseProduct(er) - kw_.cwiseProduct(ew) + est.body_rates.cross(j_omega);
  return out;
}

}  // namespace vodoe::sim
