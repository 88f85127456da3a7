#include "sim/vehicle/quadrotor_params.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace vodoe::sim {

namespace {
void RequirePositive(const char* name, double v) {
  if (!(v > 0.0) || !std::isfinite(v)) {
    std::ostringstream msg;
    msg << "The vehicle parameter " << name << " = " << v << " must be a positive number.";
    throw std::invalid_argument(msg.str());
  }
}
}  // namespace

void QuadrotorParams::Validate() const {
  RequirePositive("mass", mass);
  for (int i = 0; i < 3; ++i) {
    RequirePositive("size", size[i]);
    RequirePositive("inertia", inertia[i]);
    if (!(linear_drag[i] >= 0.0)) {
      throw std::invalid_argument("The vehicle parameter linear_drag must not be negative.");
    }
  }
  RequirePositive("arm_length", arm_length);
  RequirePositive("thrust_coefficient", thrust_coefficient);
  RequirePositive("drag_torque_coefficient", drag_torque_coefficient);
  RequirePositive("motor_time_constant", motor_time_constant);
  RequirePositive("omega_max", omega_max);
  RequirePositive("gravity", gravity);
  if (!(omega_min >= 0.0 && omega_min < omega_max)) {
    std::ostringstream msg;
    msg << "The vehicle parameter omega_min = " << omega_min << " rad/s must lie in [0, omega_max = "
        << omega_max << ").";
    throw std::invalid_argument(msg.str());
  }
  if (4.0 * MaxRotorThrust() <= 1.2 * mass * gravity) {
    std::ostringstream msg;
    msg << "The four rotors give at most " << 4.0 * MaxRotorThrust() << " N, not the 20 % above the weight ("
        << mass * gravity << " N) needed to fly; raise omega_max or thrust_coefficient.";
    throw std::invalid_argument(msg.str());
  }
}

}  // namespace vodoe::sim
