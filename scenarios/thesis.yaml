# The thesis campaign: 16 flights in a 2^4 full factorial design, one replicate per cell
# (Table 1.1 of "Model identification and statistical analysis in visual odometry on an UAV").
# This file is embedded in the vodoe binary as the default scenario.
name: thesis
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
