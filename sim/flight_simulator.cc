#include "sim/flight_simulator.h"

#include <cmath>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "sim/control/mixer.h"
#include "sim/vehicle/bullet_quadrotor.h"
#include "sim/vehicle/rotor_model.h"

#include <omp.h>

namespace vodoe::sim {

namespace {

// A touch-down on the floor while the reference is higher than this is a crash, m.
constexpr double kAirborneReferenceHeight = 0.15;
// A tilt beyond this, or a tracking error beyond kLostTrackingError, ends the flight, rad / m.
constexpr double kLostControlTilt = 1.4;
constexpr double kLostTrackingError = 1.5;

StreamKey With(StreamKey key, StreamId id, std::uint32_t substream = 0) {
  key.stream = id;
  key.substream = substream;
  return key;
}

double Yaw(const Eigen::Matrix3d& r) { return std::atan2(r(1, 0), r(0, 0)); }

double Wrap(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

std::string Where(double t, const Eigen::Vector3d& p) {
  std::ostringstream s;
  s.precision(3);
  s << std::fixed << "t = " << t << " s at (" << p.x() << ", " << p.y() << ", " << p.z() << ") m";
  return s.str();
}

}  // namespace

const char* FlightStatusName(FlightStatus s) {
  switch (s) {
    case FlightStatus::kCompleted: return "completed";
    case FlightStatus::kWallCollision: return "wall collision";
    case FlightStatus::kFloorCollision: return "floor collision";
    case FlightStatus::kLostControl: return "lost control";
    case FlightStatus::kNumericalFailure: return "numerical failure";
  }
  return "unknown";
}

void FlightOptions::Validate() const {
  vehicle.Validate();
  arena.Validate();
  trajectory.Validate();
  controller.Validate();
  mocap.Validate();
  vo.Validate();
  disturbance.Validate();
  if (!(physics_rate >= 250.0) || !std::isfinite(physics_rate)) {
    std::ostringstream msg;
    msg << "The physics rate " << physics_rate << " Hz must be at least 250 Hz.";
    throw std::invalid_argument(msg.str());
  }
  if (!(thrust_margin > 0.0 && thrust_margin <= 1.0)) {
    std::ostringstream msg;
    msg << "The thrust margin " << thrust_margin << " must lie in (0, 1].";
    throw std::invalid_argument(msg.str());
  }
  if (!(arena_margin >= 0.0)) throw std::invalid_argument("The arena margin must not be negative.");
}

Trajectory BuildFlightTrajectory(const FlightSpec& spec, const FlightOptions& o) {
  o.Validate();
  Trajectory traj = o.use_waypoints ? BuildWaypointTrajectory(o.waypoints)
                                    : BuildThesisTrajectory(spec.height, spec.tav, spec.yaw_following, o.trajectory);
  try {
    traj.CheckInside(o.arena, o.arena_margin);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("At " + spec.cell + ": " + e.what());
  }
  // Feasibility: the thrust vector of the largest horizontal acceleration must stay within the
  // controller's tilt limit and the thrust margin.
  const double a = traj.MaxHorizontalAcceleration();
  const double g = o.vehicle.gravity, m = o.vehicle.mass;
  const double tilt = std::atan2(a, g);
  const double thrust = m * std::hypot(a, g);
  const double available = o.thrust_margin * 4.0 * o.vehicle.MaxRotorThrust();
  if (tilt > 0.8 * o.controller.max_tilt || thrust > available) {
    std::ostringstream msg;
    msg.precision(3);
    msg << "At " << spec.cell << " the reference is unreachable: ";
    if (!o.use_waypoints) {
      msg << "a TAV of " << spec.tav << " rad/s on a circle of radius " << o.trajectory.circle_radius
          << " m needs a horizontal acceleration of " << a << " m/s²";
    } else {
      msg << "the waypoint trajectory needs a horizontal acceleration of " << a << " m/s²";
    }
    msg << " (tilt " << tilt * 180.0 / std::numbers::pi << "°, thrust " << thrust << " N), beyond 80 % of the "
        << "controller's tilt limit of " << o.controller.max_tilt * 180.0 / std::numbers::pi << "° or the "
        << available << " N the rotors give at the thrust margin; lower the TAV or the radius.";
    throw std::invalid_argument(msg.str());
  }
  return traj;
}

FlightRecord SimulateFlight(const FlightSpec& spec, const FlightOptions& o, const Trajectory* reference) {
  FlightRecord rec = SimulateFlightPath(spec, o, reference);
  DrawVoError(rec, spec, o);
  return rec;
}

void DrawVoError(FlightRecord& rec, const FlightSpec& spec, const FlightOptions& o) {
  rec.spec = spec;
  rec.spec.error.rate = o.vo.rate;
  rec.vo_error_parts = GenerateVoError(rec.spec.error, rec.vo_truth, rec.vo_yaw, spec.key);
  rec.vo_error = rec.vo_error_parts.total;
  rec.vo_position = rec.vo_truth + rec.vo_error;
}

FlightRecord SimulateFlightPath(const FlightSpec& spec, const FlightOptions& o, const Trajectory* reference) {
  std::optional<Trajectory> built;
  const Trajectory& traj = reference != nullptr ? *reference : built.emplace(BuildFlightTrajectory(spec, o));
  FlightRecord rec;
  rec.spec = spec;
  rec.planned_duration = traj.Duration();

  BulletQuadrotor body(o.vehicle, o.arena, o.collision);
  RotorModel rotors(o.vehicle);
  const Mixer mixer(o.vehicle);
  const GeometricController controller(o.vehicle, o.controller);
  MocapStateEstimator estimator(o.estimator);
  MocapSensor mocap(o.mocap, With(spec.key, StreamId::kMocapNoise));
  Disturbance disturbance(o.disturbance, With(spec.key, StreamId::kDisturbance),
                          With(spec.key, StreamId::kGyroNoise));
  VoClock clock(o.vo, With(spec.key, StreamId::kTimestampJitter));
  const std::vector<double> vo_times = clock.Times(rec.planned_duration);

  const double dt = 1.0 / o.physics_rate;
  const auto steps = static_cast<long long>(std::ceil(rec.planned_duration / dt - 1e-9));
  const auto n_vo = static_cast<Eigen::Index>(vo_times.size());
  rec.vo_t.resize(n_vo);
  rec.vo_reference.resize(n_vo, 3);
  rec.vo_truth.resize(n_vo, 3);
  rec.vo_yaw.resize(n_vo);
  const auto n_mocap = static_cast<Eigen::Index>(std::floor(rec.planned_duration * o.mocap.rate + 1e-9)) + 1;
  if (o.record_mocap) {
    rec.mocap_t.resize(n_mocap);
    rec.mocap_position.resize(n_mocap, 3);
    rec.mocap_attitude.resize(n_mocap, 4);
  }

  Eigen::Index vo_next = 0, mocap_count = 0;
  double sum_sq = 0.0, peak = 0.0;
  long long samples = 0;
  // The unwrapped yaw is only needed at the VO samples: it is read off the attitude at the two
  // ends of a step that holds a VO time and unwrapped against the last value read (the yaw
  // moves far less than π between VO samples).
  double yaw_raw = Yaw(body.State().rotation), yaw_unwrapped = yaw_raw;
  const auto unwrap = [&yaw_raw, &yaw_unwrapped](const Eigen::Matrix3d& r) {
    const double y = Yaw(r);
    yaw_unwrapped += Wrap(y - yaw_raw);
    yaw_raw = y;
    return yaw_unwrapped;
  };
  const double cos_lost_tilt = std::cos(kLostControlTilt);
  FlightStatus status = FlightStatus::kCompleted;
  std::string message;
  double t = 0.0, t_end = 0.0;  // t_end: the last instant the state was integrated to
  bool was_airborne = false;
  RigidBodyState previous = body.State();  // the state one physics step ago

  for (long long k = 0; k <= steps; ++k) {
    t = k * dt;
    const RigidBodyState s0 = body.State();
    // Motion capture: every sample due by now, of the truth at its own time tm ∈ (t − dt, t]
    // (linear in position, spherical-linear in attitude between the two physics steps).
    while (mocap_count < n_mocap && mocap_count / o.mocap.rate <= t + 1e-12) {
      const double tm = mocap_count / o.mocap.rate;
      const double alpha = k == 0 ? 1.0 : std::clamp((tm - (t - dt)) / dt, 0.0, 1.0);
      const Eigen::Vector3d pm = (1.0 - alpha) * previous.position + alpha * s0.position;
      const Eigen::Quaterniond qm = previous.attitude.slerp(alpha, s0.attitude);
      const MocapSample m = mocap.Measure(tm, pm, qm);
      estimator.Update(tm, m.position, m.attitude);
      if (o.record_mocap) {
        rec.mocap_t[mocap_count] = tm;
        rec.mocap_position.row(mocap_count) = m.position.transpose();
        rec.mocap_attitude.row(mocap_count) << m.attitude.w(), m.attitude.x(), m.attitude.y(), m.attitude.z();
      }
      ++mocap_count;
    }
    const ReferenceState ref = traj.Evaluate(t);
    // Tracking statistics of the true CG against the reference at this instant.
    const double err = (s0.position - ref.position).norm();
    sum_sq += err * err;
    peak = std::max(peak, err);
    ++samples;
    if (err > kLostTrackingError) {
      status = FlightStatus::kLostControl;
      message = "The vehicle lost the reference by " + std::to_string(err) + " m at " + Where(t, s0.position) + ".";
      break;
    }
    if (k == steps) break;

    // Control at the physics rate.
    const VehicleEstimate est = estimator.Estimate(t, s0.body_rates + disturbance.GyroNoise());
    const ControlOutput u = controller.Compute(ref, est);
    rotors.Command(mixer.Allocate(u.thrust, u.torque));
    rotors.Advance(dt);
    disturbance.Advance(dt);
    previous = s0;
    body.Step(rotors.Wrench(disturbance.ThrustScale()), disturbance.Wind(), dt);
    const RigidBodyState& s1 = body.State();
    t_end = t + dt;

    if (!s1.position.allFinite() || !s1.velocity.allFinite() || !s1.attitude.coeffs().allFinite()) {
      status = FlightStatus::kNumericalFailure;
      message = "The physics produced a non-finite state at t = " + std::to_string(t + dt) + " s.";
      break;
    }
    const Eigen::Matrix3d& r1 = s1.rotation;
    // VO samples in (t, t + dt]: truth interpolated linearly within the step.
    if (vo_next < n_vo && vo_times[vo_next] <= t + dt + 1e-12) {
      const double yaw0 = unwrap(s0.rotation), yaw1 = unwrap(r1);
      while (vo_next < n_vo && vo_times[vo_next] <= t + dt + 1e-12) {
        const double tv = vo_times[vo_next];
        const double alpha = std::clamp((tv - t) / dt, 0.0, 1.0);
        rec.vo_t[vo_next] = tv;
        rec.vo_truth.row(vo_next) = ((1.0 - alpha) * s0.position + alpha * s1.position).transpose();
        rec.vo_yaw[vo_next] = (1.0 - alpha) * yaw0 + alpha * yaw1;
        rec.vo_reference.row(vo_next) = traj.Evaluate(tv).position.transpose();
        ++vo_next;
      }
    }
    // Contacts and attitude.
    const ContactReport& c = body.LastContact();
    if (ref.position.z() > kAirborneReferenceHeight) was_airborne = true;
    if (c.touching && c.surface != Surface::kFloor) {
      status = FlightStatus::kWallCollision;
      message = std::string("The vehicle hit ") + (c.surface == Surface::kCeiling ? "the ceiling" : "a wall") +
                " at " + Where(t + dt, s1.position) + ".";
      break;
    }
    if (c.touching && c.surface == Surface::kFloor && was_airborne &&
        traj.Evaluate(t + dt).position.z() > kAirborneReferenceHeight) {
      status = FlightStatus::kFloorCollision;
      message = "The vehicle hit the floor at " + Where(t + dt, s1.position) + " while the reference was airborne.";
      break;
    }
    // tilt = acos(r₃₃) > kLostControlTilt ⇔ r₃₃ < cos(kLostControlTilt): no acos per step.
    if (r1(2, 2) < cos_lost_tilt) {
      const double tilt = std::acos(std::clamp(r1(2, 2), -1.0, 1.0));
      status = FlightStatus::kLostControl;
      message = "The vehicle tilted " + std::to_string(tilt * 180.0 / std::numbers::pi) + "° at " +
                Where(t + dt, s1.position) + ".";
      break;
    }
  }

  rec.status = status;
  rec.duration = status == FlightStatus::kCompleted ? rec.planned_duration : t_end;
  rec.final_position = body.State().position;
  if (status == FlightStatus::kCompleted) {
    std::ostringstream msg;
    msg.precision(3);
    msg << "The flight completed; it ended " << rec.final_position.norm() * 1000.0 << " mm from the take-off point.";
    message = msg.str();
  }
  rec.tracking_rms = std::sqrt(sum_sq / std::max<long long>(samples, 1));
  rec.tracking_peak = peak;
  rec.status_message = message;
  // Truncate to the samples actually taken.
  rec.vo_t.conservativeResize(vo_next);
  rec.vo_reference.conservativeResize(vo_next, 3);
  rec.vo_truth.conservativeResize(vo_next, 3);
  rec.vo_yaw.conservativeResize(vo_next);
  if (o.record_mocap) {
    rec.mocap_t.conservativeResize(mocap_count);
    rec.mocap_position.conservativeResize(mocap_count, 3);
    rec.mocap_attitude.conservativeResize(mocap_count, 4);
  }
  // Yaw following: the true yaw against the heading of the true velocity averaged over two VO
  // periods (central difference of the VO-rate truth), where that speed exceeds kYawCheckSpeed.
  if (spec.yaw_following) {
    for (Eigen::Index j = 1; j + 1 < rec.vo_t.size(); ++j) {
      const Eigen::Vector2d v = (rec.vo_truth.row(j + 1) - rec.vo_truth.row(j - 1)).head<2>().transpose() /
                                (rec.vo_t[j + 1] - rec.vo_t[j - 1]);
      if (v.norm() <= FlightRecord::kYawCheckSpeed) continue;
      const double e = std::abs(Wrap(rec.vo_yaw[j] - std::atan2(v.y(), v.x())));
      if (e > rec.yaw_following_peak_error) {
        rec.yaw_following_peak_error = e;
        rec.yaw_following_peak_time = rec.vo_t[j];
      }
    }
  }
  rec.spec.error.rate = o.vo.rate;
  return rec;
}

std::vector<FlightRecord> SimulateReplicates(const FlightSpec& spec, const FlightOptions& options, int replicates,
                                             int threads, int first_replicate,
                                             const std::function<void()>& on_flight_done) {
  if (replicates < 1) throw std::invalid_argument("The number of replicates must be at least 1.");
  std::vector<std::uint32_t> keys(static_cast<std::size_t>(replicates));
  for (int r = 0; r < replicates; ++r) keys[static_cast<std::size_t>(r)] = static_cast<std::uint32_t>(first_replicate + r);
  return SimulateReplicates(spec, options, keys, threads, on_flight_done);
}

std::vector<FlightRecord> SimulateReplicates(const FlightSpec& spec, const FlightOptions& options,
                                             const std::vector<std::uint32_t>& stream_replicates, int threads,
                                             const std::function<void()>& on_flight_done) {
  if (stream_replicates.empty()) throw std::invalid_argument("The number of replicates must be at least 1.");
  BuildFlightTrajectory(spec, options);  // throws on bad input before any thread starts
  const int replicates = static_cast<int>(stream_replicates.size());
  std::vector<FlightRecord> records(stream_replicates.size());
  std::vector<std::string> errors(stream_replicates.size());
  if (threads <= 0) threads = 0;
#pragma omp parallel for schedule(dynamic) num_threads(threads > 0 ? threads : omp_get_max_threads())
  for (int r = 0; r < replicates; ++r) {
    try {
      FlightSpec s = spec;
      s.key.replicate = stream_replicates[static_cast<std::size_t>(r)];
      records[r] = SimulateFlight(s, options);
      if (on_flight_done) on_flight_done();
    } catch (const std::exception& e) {
      errors[r] = e.what();
    }
  }
  for (const auto& e : errors) {
    if (!e.empty()) throw std::runtime_error(e);
  }
  return records;
}

}  // namespace vodoe::sim
