# An example manifest for `vodoe analyze` (doe/manifest.h): four real flights of a 2^2 campaign
# in height and trajectory angular velocity, each with a VO log and a motion-capture log in the
# TUM trajectory format ("timestamp tx ty tz qx qy qz qw", '#' comments) — except the last
# flight's MOCAP, a EuRoC-style data.csv (ns timestamps), to show a log with its own format.
# Paths are relative to this file's directory. tests/cli/analyze_cli_test.cc runs `vodoe analyze` on this file with
# synthetic logs written at these paths, so the example stays valid.
#
#   vodoe analyze docs/example_manifest.yaml --out out/example --write-errors
name: example-campaign
description: >-
  2^2 factorial on the VO error of a quadrotor: height and TAV, one flight per cell; the ZED
  VO logged on the onboard clock in its own odometry frame, OptiTrack at 240 Hz.
factors:                         # the syntax of a scenario's factors; optional: without factors (or
                                 # with one level each) the flights are trials of one condition —
                                 # per-flight analyses and pooled statistics, no ANOVA
  - {name: height, unit: m, levels: [1, 2]}
  - {name: tav, unit: rad/s, levels: [0.2, 0.6]}
ingest:                          # every key is optional; the defaults are in doe/manifest.h
  preset: thesis                 # thesis | evo | rpg: defaults of association, max_difference,
                                 # duplicate_times and alignment that reproduce the thesis' setup,
                                 # evo_ape -a or rpg_trajectory_evaluation; the keys below override
  format: tum                    # tum | euroc | kitti | csv: of every log without its own format
  columns: {t: t, x: x, y: y, z: z}   # csv: the header names (add qx, qy, qz, qw for orientations)
  duplicate_times: keep_first    # repeated timestamps: keep_first | keep_last (TUM tools) | keep_all
                                 # (evo, rpg) | average | error (counted in the notes)
  time_offset: 0.05              # s added to every VO time to put it on the MOCAP clock
  alignment: rigid               # none (same frame, as the thesis) | translation | rigid (se3)
                                 # | similarity (sim3) | posyaw (4 DoF: translation + yaw, for VIO)
                                 # | origin (first pose onto first pose, evo's --align_origin)
  align_seconds: 0               # s: fit the alignment on the first N s only; 0 = the whole flight
  align_frames: 0                # or on the first N pairs (evo --n_to_align); 1 = rpg's single-frame
                                 # alignment with the first poses' orientations (rigid, posyaw)
  association: interpolate       # interpolate MOCAP at each VO time | nearest (TUM associate.py, rpg)
                                 # | evo (evo's sync: shorter log walked, no uniqueness, |dt| <= max)
  max_difference: 0.02           # s, nearest and evo only
  max_gap: 0.1                   # s, VO times in a longer MOCAP gap are dropped
  resample: auto                 # auto (only when frames are missing) | always | never
  resample_tolerance: 0.5
  max_interpolated_fraction: 0.25  # warn when more of the analysed series is interpolated
  refuse_interpolated_fraction: 0.5  # refuse a flight's noise analysis above this (1 = never)
  gravity: auto                  # auto | x | y | z | -x | -y | -z: posyaw yaws about it; auto warns
                                 # when the logs' gravity is not along z (KITTI, planar motion)
  rpe_lengths: auto              # m, e.g. [1, 2, 5]; auto = 10 … 50 % of the MOCAP path (rpg's default)
  rpe_max_length_difference: 0.2 # a sub-trajectory's length may differ from L by 0.2 L
  evo_rpe:                       # evo_rpe's relative pose error (absent: none); a list for several
    - {delta: 1, delta_unit: f, relations: [trans_part, angle_deg]}   # evo_rpe -d 1 -u f
    - {delta: 0.5, delta_unit: m, all_pairs: true, delta_tol: 0.1}    # -d 0.5 -u m --all_pairs -t 0.1
analysis:                        # as a scenario's analysis section; these are the defaults
  noise_model: nkgm
  taus: octave
  ident: {method: po-moesp, order: 3, block_rows: 10, feedthrough: false}
  anova: {model: auto, sstype: 3, alpha: 0.05}
flights:
  - {name: run01, vo: logs/run01_vo.txt, mocap: logs/run01_mocap.txt, levels: {height: 1, tav: 0.2}}
  - {name: run02, vo: logs/run02_vo.txt, mocap: logs/run02_mocap.txt, levels: {height: 2, tav: 0.2}}
  - {name: run03, vo: logs/run03_vo.txt, mocap: logs/run03_mocap.txt, levels: {height: 1, tav: 0.6}}
  - name: run04
    vo: logs/run04_vo.txt        # or {path: logs/00.txt, format: kitti, times: logs/times.txt}
    mocap: {path: logs/run04_mocap.csv, format: euroc}
    levels: {height: 2, tav: 0.6}
    time_offset: 0.08            # this flight's clocks differed by more
