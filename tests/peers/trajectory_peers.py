#!/usr/bin/python3
"""Peer outputs for tests/fixtures/ingest: the ATE statistics of evo and of
rpg_trajectory_evaluation, and rpg's relative errors, on the public logs copied there.

Runs the peers' own code from checkouts given on the command line (nothing of theirs is kept
in this repository); see tests/fixtures/ingest/README.md for the commits and the command:

  /usr/bin/python3 tests/peers/trajectory_peers.py --evo EVO_CHECKOUT \
      --rpg RPG_CHECKOUT/src/rpg_trajectory_evaluation --fixtures tests/fixtures/ingest

Writes FIXTURES/peer_ate.csv and FIXTURES/peer_rpe.csv (17 significant digits).
evo's tools/file_interface imports rosbags at module level for its bag readers; Debian has no
rosbags package, so empty stand-in modules are registered before the import (no bag is read).
"""
import argparse
import csv
import os
import shutil
import sys
import tempfile
import types

import numpy as np


def stub_rosbags():
    for name in ["rosbags", "rosbags.rosbag1", "rosbags.rosbag1.reader", "rosbags.rosbag2", "rosbags.rosbag2.reader",
                 "rosbags.typesys"]:
        m = types.ModuleType(name)
        m.Reader = m.Writer = object
        m.StoragePlugin = types.SimpleNamespace(MCAP=None, SQLITE3=None)
        m.get_typestore = lambda *a, **k: None
        m.Stores = types.SimpleNamespace(ROS1_NOETIC=None, ROS2_FOXY=None, LATEST=None)
        sys.modules[name] = m


def stats_row(d):
    return [d["rmse"], d["mean"], d["median"], d["std"], d["min"], d["max"]]


def evo_cases(fixtures):
    from evo.core import metrics, sync
    from evo.core.trajectory import PoseTrajectory3D
    from evo.tools import file_interface as fi

    def ape(ref, est, correct_scale, max_diff):
        if isinstance(ref, PoseTrajectory3D):
            ref, est = sync.associate_trajectories(ref, est, max_diff=max_diff)
        est.align(ref, correct_scale=correct_scale)
        m = metrics.APE(metrics.PoseRelation.translation_part)
        m.process_data((ref, est))
        s = m.get_all_statistics()
        return len(m.error), [s["rmse"], s["mean"], s["median"], s["std"], s["min"], s["max"]]

    f = lambda n: os.path.join(fixtures, n)
    rows = []
    cases = [
        ("fr1_xyz", lambda: fi.read_tum_trajectory_file(f("fr1_xyz_groundtruth.txt")),
         lambda: fi.read_tum_trajectory_file(f("fr1_xyz_rgbdslam.txt"))),
        ("V102", lambda: fi.read_euroc_csv_trajectory(f("V102_groundtruth.csv")),
         lambda: fi.read_tum_trajectory_file(f("V102_estimate.txt"))),
        ("KITTI_00", lambda: fi.read_kitti_poses_file(f("KITTI_00_gt.txt")),
         lambda: fi.read_kitti_poses_file(f("KITTI_00_ORB.txt"))),
        ("rpg_V1_02", lambda: fi.read_tum_trajectory_file(f("rpg_V1_02_groundtruth.txt")),
         lambda: fi.read_tum_trajectory_file(f("rpg_V1_02_estimate.txt"))),
    ]
    for name, ref, est in cases:
        for alignment, scale in [("rigid", False), ("similarity", True)]:
            n, s = ape(ref(), est(), scale, 0.01)
            rows.append([name, "evo", alignment, 0.01, n] + s)
    return rows


def rpg_cases(fixtures, tmp):
    import trajectory as rpg_trajectory

    ate, rpe = [], []
    for name, gt, est in [("fr1_xyz", "fr1_xyz_groundtruth.txt", "fr1_xyz_rgbdslam.txt"),
                          ("rpg_V1_02", "rpg_V1_02_groundtruth.txt", "rpg_V1_02_estimate.txt")]:
        for align in ["se3", "posyaw"]:
            d = os.path.join(tmp, name + "_" + align)
            os.makedirs(d)
            shutil.copy(os.path.join(fixtures, gt), os.path.join(d, "stamped_groundtruth.txt"))
            shutil.copy(os.path.join(fixtures, est), os.path.join(d, "stamped_traj_estimate.txt"))
            with open(os.path.join(d, "eval_cfg.yaml"), "w") as cfg:
                cfg.write("align_type: %s\nalign_num_frames: -1\n" % align)
            t = rpg_trajectory.Trajectory(d)
            t.compute_absolute_error()
            s = t.abs_errors["abs_e_trans_stats"]
            ate.append([name, "rpg", "rigid" if align == "se3" else "posyaw", 0.02, s["num_samples"]] + stats_row(s))
            if align == "se3":  # the relative error does not depend on the rigid part of the alignment
                t.compute_relative_errors()
                for length in t.preset_boxplot_distances:
                    e = t.rel_errors[length]
                    rpe.append([name, "%.2f" % length, e["rel_trans_stats"]["num_samples"]] +
                               stats_row(e["rel_trans_stats"]) + stats_row(e["rel_trans_perc_stats"]) +
                               stats_row(e["rel_rot_stats"]))
    return ate, rpe


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--evo", required=True)
    p.add_argument("--rpg", required=True)
    p.add_argument("--fixtures", required=True)
    a = p.parse_args()
    fixtures = os.path.abspath(a.fixtures)
    stub_rosbags()
    sys.path.insert(0, os.path.abspath(a.evo))
    sys.path.insert(0, os.path.abspath(a.rpg))
    ate = evo_cases(fixtures)
    with tempfile.TemporaryDirectory() as tmp:
        rpg_ate, rpe = rpg_cases(fixtures, tmp)
    ate += rpg_ate
    stat = ["rmse", "mean", "median", "std", "min", "max"]
    with open(os.path.join(fixtures, "peer_ate.csv"), "w", newline="") as out:
        w = csv.writer(out, lineterminator="\n")
        w.writerow(["case", "peer", "alignment", "max_difference", "pairs"] + stat)
        for r in ate:
            w.writerow(r[:5] + [repr(float(v)) for v in r[5:]])
    with open(os.path.join(fixtures, "peer_rpe.csv"), "w", newline="") as out:
        w = csv.writer(out, lineterminator="\n")
        w.writerow(["case", "length", "pairs"] + ["trans_" + s for s in stat] + ["trans_perc_" + s for s in stat] +
                   ["rot_deg_" + s for s in stat])
        for r in rpe:
            w.writerow(r[:3] + [repr(float(v)) for v in r[3:]])


if __name__ == "__main__":
    main()
