// One simulated flight, end to end: the reference trajectory (thesis or waypoints) → the
// geometric controller flying on motion-capture estimates → rotors with lag, saturation and
// noise → the Bullet rigid body in the arena → motion-capture samples and VO samples whose
// position is the truth plus the generated VO error. The result, a FlightRecord, holds the
// VO-rate table, the motion-capture series at its own rate, tracking statistics, the status and
// the true generator parameters.
//
//   FlightOptions options;                        // all defaults: ROG-1, thesis trajectory
//   FlightSpec spec;                              // one run: factors, stream key, error model
//   spec.height = 1; spec.tav = 0.6; spec.yaw_following = true;
//   spec.key = {.seed = 1, .design_point = 6, .replicate = 0};
//   FlightRecord r = SimulateFlight(spec, options);
//   r.status == FlightStatus::kCompleted; r.tracking_rms; r.vo_error.row(j);
//
// Bad input (trajectory leaving the arena, unreachable TAV, invalid parameters) throws
// std::invalid_argument before flying; a crash during the flight is a status, never a NaN.
// The same key gives bit-identical records whatever thread runs the flight.
#pragma once

#include <cstdint>
#include <functional>

#include <string>
#include <vector>

#include <Eigen/Core>

#include "sim/control/geometric_controller.h"
#include "sim/control/state_estimator.h"
#include "sim/random_stream.h"
#include "sim/sensors/mocap.h"
#include "sim/sensors/vo_clock.h"
#include "sim/trajectory/thesis_trajectory.h"
#include "sim/trajectory/waypoint_trajectory.h"
#include "sim/vehicle/arena.h"
#include "sim/vehicle/bullet_quadrotor.h"
#include "sim/vehicle/disturbance.h"
#include "sim/vehicle/quadrotor_params.h"
#include "sim/vo_error/vo_error_model.h"

namespace vodoe::sim {

struct FlightOptions {
  QuadrotorParams vehicle;
  ArenaOptions arena;
  // Smallest distance of the reference from the walls and the ceiling, m (half the vehicle's
  // diagonal plus a safety distance).
  double arena_margin = 0.5;
  ThesisTrajectoryOptions trajectory;
  // Fly `waypoints` instead of the thesis trajectory.
  bool use_waypoints = false;
  WaypointTrajectoryOptions waypoints;
  GeometricControllerOptions controller;
  MocapStateEstimatorOptions estimator;
  MocapOptions mocap;
  VoSensorOptions vo;
  DisturbanceOptions disturbance;
  // Physics and controller rate, Hz (≥ 250).
  double physics_rate = 500.0;
  // Share of the maximum total thrust a reference may demand (the rest is left for control).
  double thrust_margin = 0.8;
  // Keep the motion-capture series in the record (it is 16× the VO table at the defaults).
  bool record_mocap = true;
  // When the physics runs Bullet's collision pipeline (sim/vehicle/bullet_quadrotor.h): only
  // near a surface (default), or every step (the reference the default is tested against; it
  // gives bit-identical flights at about twice the cost).
  CollisionMode collision = CollisionMode::kNearSurfaces;

  void Validate() const;
};

struct FlightSpec {
  double height = 1.0;         // m (thesis factor Height)
  double tav = 0.2;            // rad/s (thesis factor TAV)
  bool yaw_following = false;  // thesis factor YF
  std::string cell = "flight"; // label of the design cell, for messages
  StreamKey key;               // seed, design point, replicate (stream ids are set inside)
  VoErrorParameters error;     // the generator's true parameters for this flight
};

enum class FlightStatus { kCompleted, kWallCollision, kFloorCollision, kLostControl, kNumericalFailure };
const char* FlightStatusName(FlightStatus s);  // "completed", "wall collision", …

struct FlightRecord {
  FlightSpec spec;
  FlightStatus status = FlightStatus::kCompleted;
  std::string status_message;   // a sentence: what ended the flight, or where it ended
  double duration = 0.0;        // simulated seconds flown
  double planned_duration = 0.0;

  // One row per VO sample (times may jitter): reference and true CG positions at the VO time,
  // the true yaw (rad, unwrapped), the VO position and its error (vo = truth + error).
  Eigen::VectorXd vo_t;
  Eigen::MatrixX3d vo_reference, vo_truth, vo_position, vo_error;
  Eigen::VectorXd vo_yaw;
  VoErrorSeries vo_error_parts;

  // Motion capture at its own rate: measured position and attitude quaternion (w, x, y, z).
  Eigen::VectorXd mocap_t;
  Eigen::MatrixX3d mocap_position;
  Eigen::Matrix<double, Eigen::Dynamic, 4> mocap_attitude;

  // Tracking of the reference by the true CG, over every physics step.
  double tracking_rms = 0.0;    // m, 3-D
  double tracking_peak = 0.0;   // m, 3-D
  // Largest |yaw − heading of the horizontal velocity| while its speed exceeds kYawCheckSpeed,
  // rad (yaw following only; 0 otherwise). The velocity is that of the VO-rate truth over two
  // VO periods (central difference, 133 ms at 15 Hz), the motion a camera-rate log shows; the
  // instantaneous velocity also carries the millimetre-per-second jitter of actuator noise and
  // motion-capture feedback, which has no heading at walking speeds.
  double yaw_following_peak_error = 0.0;
  double yaw_following_peak_time = 0.0;  // s, when it occurred
  static constexpr double kYawCheckSpeed = 0.1;  // m/s
  Eigen::Vector3d final_position = Eigen::Vector3d::Zero();  // m, at the end of the flight
};

// `reference`, when given, is the trajectory BuildFlightTrajectory(spec, options) returned, flown
// as it is: a campaign flies every design point hundreds of times and builds and checks its
// reference once (the arena and feasibility checks sample the whole trajectory every 10 ms).
FlightRecord SimulateFlight(const FlightSpec& spec, const FlightOptions& options, const Trajectory* reference = nullptr);

// The two halves of SimulateFlight, for flights whose path is shared by several replicates
// (doe's flight.reuse: cell): SimulateFlightPath flies the spec and fills everything but the VO
// error (vo_error, vo_position and vo_error_parts stay empty); DrawVoError draws the VO error of
// `spec` — its stream key and generator parameters, error.rate set to options.vo.rate — on the
// VO-rate truth and yaw of a path record and sets record.spec = that spec. SimulateFlight(spec)
// is DrawVoError(SimulateFlightPath(spec), spec) exactly.
FlightRecord SimulateFlightPath(const FlightSpec& spec, const FlightOptions& options,
                                const Trajectory* reference = nullptr);
void DrawVoError(FlightRecord& record, const FlightSpec& spec, const FlightOptions& options);

// The reference trajectory a spec flies with these options, after the arena and feasibility
// checks (throws std::invalid_argument naming the problem).
Trajectory BuildFlightTrajectory(const FlightSpec& spec, const FlightOptions& options);

// `replicates` flights of one spec, replicate r keyed spec.key.replicate = first + r, over
// `threads` OpenMP threads (0: the OpenMP default); identical results for any thread count.
// `on_flight_done`, when given, is called once per finished flight from the worker thread that
// flew it (for a progress display; it must be thread-safe).
std::vector<FlightRecord> SimulateReplicates(const FlightSpec& spec, const FlightOptions& options,
                                             int replicates, int threads, int first_replicate = 0,
                                             const std::function<void()>& on_flight_done = {});
// The same for any stream replicates: flight i keyed spec.key.replicate = stream_replicates[i]
// (`vodoe simulate` flies the campaigns of one run, whose stream replicates are
// campaign × stride + the run's replicate, as doe::CampaignFlightSpec keys them).
std::vector<FlightRecord> SimulateReplicates(const FlightSpec& spec, const FlightOptions& options,
                                             const std::vector<std::uint32_t>& stream_replicates, int threads,
                                             const std::function<void()>& on_flight_done = {});

}  // namespace vodoe::sim
