#!/usr/bin/python3
"""evo_ape's numbers for tests/fixtures/ingest/peer_evo_ape.csv: on every public pair there, the
translation APE statistics and pair count, the rotation APE (angle in degrees) statistics and
the scale of a Sim(3) alignment, computed by evo's own code from a checkout given on the command
line (nothing of evo is kept in this repository):

  /usr/bin/python3 tests/peers/evo_ape_peers.py --evo EVO_CHECKOUT --fixtures tests/fixtures/ingest

The path through evo is evo_ape's (evo/cli/ape.py run()): the file_interface reader of the
subcommand (tum: read_tum_trajectory_file for both; euroc: read_euroc_csv_trajectory for the
ground truth; kitti: read_kitti_poses_file, which has no times and is not associated), then
sync.associate_trajectories(ref, est, t_max_diff = 0.01, t_offset = 0.0) — evo_ape's defaults —
and main_ape.ape(ref, est, pose_relation, align, correct_scale) with
  alignment none:        align = False, correct_scale = False   (evo_ape … )
  alignment rigid:       align = True,  correct_scale = False   (evo_ape … -a)
  alignment similarity:  align = True,  correct_scale = True    (evo_ape … -as)
  alignment origin:      align_origin = True                    (evo_ape … --align_origin)
once with PoseRelation.translation_part and once with rotation_angle_deg, each on fresh copies
of the associated trajectories; the statistics are Result.stats (get_all_statistics). sim3_scale
is the s of PoseTrajectory3D.align(ref, correct_scale=True) on the associated pairs (evo's
"Scale correction" of -as), the same on every row of a case.

evo's tools/file_interface imports rosbags at module level for its bag readers; Debian has no
rosbags package, so empty stand-in modules are registered before the import (no bag is read,
no number passes through them). Writes 17 significant digits.
"""
import argparse
import copy
import csv
import os
import sys
import types


def stub_rosbags():
    for name in ["rosbags", "rosbags.rosbag1", "rosbags.rosbag1.reader", "rosbags.rosbag2", "rosbags.rosbag2.reader",
                 "rosbags.typesys"]:
        m = types.ModuleType(name)
        m.Reader = m.Writer = object
        m.StoragePlugin = types.SimpleNamespace(MCAP=None, SQLITE3=None)
        m.get_typestore = lambda *a, **k: None
        m.Stores = types.SimpleNamespace(ROS1_NOETIC=None, ROS2_FOXY=None, LATEST=None)
        sys.modules[name] = m


CASES = [  # name, subcommand, reference (ground truth), estimate
    ("fr1_xyz", "tum", "fr1_xyz_groundtruth.txt", "fr1_xyz_rgbdslam.txt"),
    ("V102", "euroc", "V102_groundtruth.csv", "V102_estimate.txt"),
    ("V102_full", "euroc", "V102_full_groundtruth.csv", "V102_full_estimate.txt"),
    ("KITTI_00", "kitti", "KITTI_00_gt.txt", "KITTI_00_ORB.txt"),
    ("rpg_V1_02", "tum", "rpg_V1_02_groundtruth.txt", "rpg_V1_02_estimate.txt"),
]
STATS = ["rmse", "mean", "median", "std", "min", "max"]


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--evo", required=True)
    p.add_argument("--fixtures", required=True)
    a = p.parse_args()
    stub_rosbags()
    sys.path.insert(0, os.path.abspath(a.evo))
    import evo
    from evo.core import metrics, sync
    from evo.core.trajectory import PoseTrajectory3D
    from evo.main_ape import ape
    from evo.tools import file_interface as fi

    fixtures = os.path.abspath(a.fixtures)
    readers = {"tum": (fi.read_tum_trajectory_file, fi.read_tum_trajectory_file),
               "euroc": (fi.read_euroc_csv_trajectory, fi.read_tum_trajectory_file),
               "kitti": (fi.read_kitti_poses_file, fi.read_kitti_poses_file)}
    rows = []
    for name, sub, ref_file, est_file in CASES:
        read_ref, read_est = readers[sub]
        ref = read_ref(os.path.join(fixtures, ref_file))
        est = read_est(os.path.join(fixtures, est_file))
        if isinstance(ref, PoseTrajectory3D) and isinstance(est, PoseTrajectory3D):
            ref, est = sync.associate_trajectories(ref, est, 0.01, 0.0)
        scaled = copy.deepcopy(est)
        sim3_scale = scaled.align(copy.deepcopy(ref), correct_scale=True)[2]
        for alignment, align, correct_scale, origin in [("none", False, False, False), ("rigid", True, False, False),
                                                        ("similarity", True, True, False), ("origin", False, False, True)]:
            out = []
            for relation in [metrics.PoseRelation.translation_part, metrics.PoseRelation.rotation_angle_deg]:
                r = ape(copy.deepcopy(ref), copy.deepcopy(est), relation, align=align, correct_scale=correct_scale,
                        align_origin=origin)
                out.append((len(r.np_arrays["error_array"]), [r.stats[s] for s in STATS]))
            rows.append([name, alignment, out[0][0]] + out[0][1] + out[1][1] + [sim3_scale])
    with open(os.path.join(fixtures, "peer_evo_ape.csv"), "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["case", "alignment", "pairs"] + ["trans_" + s for s in STATS] + ["rot_deg_" + s for s in STATS] +
                   ["sim3_scale"])
        for r in rows:
            w.writerow(r[:3] + [repr(float(v)) for v in r[3:]])
    print("evo", evo.__version__, "->", os.path.join(fixtures, "peer_evo_ape.csv"), len(rows), "rows")


if __name__ == "__main__":
    main()
