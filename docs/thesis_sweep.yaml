# The thesis campaign: 16 flights in a 2^4 full factorial design, one replicate per cell
# (Table 1.1 of "Model identification and statistical analysis in visual odometry on an UAV").
# This file is embedded in the vodoe binary as the default scenario.
name: thesis-sweep
description: >-
  2^4 full factorial on the VO position error of a quadrotor: height, trajectory angular
  velocity (TAV), yaw following (YF) and light, one replicate per cell, as flown in the thesis.
seed: 1                        # master seed of every random stream
factors:                       # in this order: letters A, B, C, D in generators
  - {name: height, unit: m, levels: [1, 2]}
  - {name: tav, unit: rad/s, levels: [0.2, 0.6]}
  - {name: yf, levels: ["no", "yes"]}
  - {name: light, unit: lx, levels: [100, 250]}
design:
  type: full                   # full | fractional
  fraction: 0                  # p of a 2^(k-p) design
  generators: []
  replicates: 1
  center_points: 0
  blocks: 1
  randomize: true
# The simulated flight (issue 6). Every key is optional; the values here are the defaults.
flight:
  factors: {height: height, tav: tav, yaw_following: yf, yaw_following_on: "yes"}
  physics_rate: 500            # Hz, physics and controller (>= 250)
  thrust_margin: 0.8           # share of the maximum thrust a reference may demand
  record_mocap: true
  reuse: none                  # none | cell: replicates of a design point share one flown path per
                               # block and draw their own VO error on it (studies; issue 12)
  reuse_block: 100             # stream replicates per shared path (cell only); 0 = one per design point
  arena: {min: [-6, -3, 0], max: [6, 3, 4], margin: 0.5}   # 12 x 6 x 4 m (section 1.3.2), take-off at the centre
  trajectory:                  # section 1.3.6; radius, centre and laps are not in the text: choices
    kind: thesis               # thesis | waypoints (then waypoints: [[x, y, z], ...], speed: m/s)
    line_length: 1.0           # m, (0,0,h) -> (0,1,h)
    line_bearing: 1.5707963267948966   # rad from East: North
    circle_radius: 1.0         # m
    circle_center_bearing: 0.0 # rad: the centre lies East of (0,1,h), the circle passes through it
    laps: 2
    direction: 1               # 1 counter-clockwise, -1 clockwise
    climb_speed: 0.5           # m/s, peak
    cruise_speed: 0.5          # m/s, peak on the lines
    ramp_time: 4.0             # s, angular speed 0 -> TAV and back
    hover_time: 3.0            # s, pause between segments (longer when a yaw turn needs it)
    ground_time: 1.0           # s, on the floor before take-off and after landing
    yaw_rate: 0.5              # rad/s, peak of the yaw turns
    fixed_yaw: 0.0             # rad, without yaw following
  vehicle:                     # ROG-1 (section 1.3.1): 3.75 kg, 0.50 x 0.50 x 0.35 m; the rest estimated
    mass: 3.75
    size: [0.50, 0.50, 0.35]
    inertia: [0.1164, 0.1164, 0.1563]
    arm_length: 0.25
    thrust_coefficient: 2.55e-5
    drag_torque_coefficient: 4.1e-7
    motor_time_constant: 0.03
    omega_min: 0.0
    omega_max: 1000.0
    linear_drag: [0.3, 0.3, 0.5]
  controller: {position_bandwidth: 3.0, position_damping: 1.0, attitude_bandwidth: 18.0, attitude_damping: 0.9, max_tilt: 0.6}
  mocap: {rate: 240, position_noise: 2.0e-4, attitude_noise: 8.7e-4}
  vo: {rate: 15, jitter: 0.0}
  disturbance: {mean_wind: [0, 0, 0], gust_std: 0.2, gust_time_constant: 2.0, actuator_noise: 0.01,
                actuator_time_constant: 0.05, gyro_noise: 0.002}
# The synthetic VO error: the sum of the listed components.
error_model:
  components: [noise]          # any of: noise (eq. 2.19), state_space (eq. 4.71-4.74), physical
  noise:
    source: thesis             # the chapter-4 models split by YF (eq. 4.1-4.70) | models | cells
    # The thesis models give 16 non-positive values at their own design points: take |N|, |K|,
    # |R| and drop the Gauss-Markov term where T_B or Q_B <= 0; every affected cell is logged.
    non_positive_policy: thesis
  state_space:
    source: thesis             # eq. 4.71-4.74, matrices affine in TAV | matrices
    variable: tav
    input: vo_position         # u = the VO position, as identified | true_position
    innovation_std: [0.002, 0.002, 0.002]   # m; the thesis gives no innovation covariance
  physical: {distance_drift: 0.01, yaw_drift: 0.005, depth_coefficient: 0.002}
# The analysis of every flight and of every campaign (`vodoe run`). Every key is optional; the
# values here are the defaults, the thesis' choices.
analysis:
  noise_model: nkgm            # nk | nkgm | nkgmr: the thesis' model without the rate ramp R (section 2.1.2, 2.3)
  taus: octave                 # octave | decade | all: averaging times m = 1, 2, 4, ... samples
  estimator: overlapping       # overlapping | non_overlapping (the thesis' eq. 2.2)
  ident:                       # section 3.1-3.2: u = VO position, y = VO error (eq. 3.31)
    method: po-moesp           # po-moesp (MOESP-PO, Verhaegen 1994, eq. 3.25-3.30) | moesp
    order: 3                   # 3 x 3 models (section 3.2); 0 or auto: largest singular-value gap
    block_rows: 10             # the thesis gives no block-row count (only i > n, eq. 3.2): vodoe's choice
    feedthrough: false         # D = 0, as the thesis assumed (section 3.2)
  anova:                       # sections 2.3, 3.3
    model: auto                # auto (2way when it leaves error d.f., else main) | main | 2way | full
    sstype: 3                  # Type III sums of squares, as the thesis' tables
    alpha: 0.05                # significance level of the summaries
sweep:                         # issue 11's check: power of the noise-term sources against laps and replicates
  axes:
    - {key: flight.trajectory.laps, values: [2, 8]}
    - {key: design.replicates, values: [1, 2]}
