#!/usr/bin/python3
"""evo_rpe's numbers (and evo_ape's with --n_to_align) for tests/fixtures/ingest/peer_evo_rpe.csv:
on every public pair there, the relative pose error statistics of evo's own code, from a checkout
given on the command line (nothing of evo is kept in this repository):

  /usr/bin/python3 tests/peers/evo_rpe_peers.py --evo EVO_CHECKOUT --fixtures tests/fixtures/ingest

The path through evo is evo_rpe's (evo/cli/rpe.py run()): the file_interface readers of the
subcommand (as tests/peers/evo_ape_peers.py: tum; euroc ground truth; kitti without times or
association), sync.associate_trajectories(ref, est, 0.01, 0.0) — evo_rpe's defaults —, then
main_rpe.rpe(ref, est, pose_relation, delta, delta_unit, rel_delta_tol = 0.1, all_pairs,
pairs_from_reference, align, correct_scale, n_to_align, align_origin), on fresh copies of the
associated trajectories for every row. Rows:
  metric rpe: every alignment of ALIGNMENTS × every delta setting of DELTAS × the pose relations
              (all seven for rigid and similarity, translation part and angle in degrees otherwise);
  metric ape: main_ape.ape with --n_to_align (rigid and similarity on the first 50 pairs),
              translation part and angle in degrees (the other alignments are peer_evo_ape.csv's).
The statistics are Result.stats (get_all_statistics); pairs = len(error_array).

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
# name, align (-a), correct_scale (-s), align_origin, n_to_align
ALIGNMENTS = [("none", False, False, False, -1), ("rigid", True, False, False, -1),
              ("similarity", True, True, False, -1), ("origin", False, False, True, -1),
              ("rigid", True, False, False, 50), ("similarity", True, True, False, 50)]
# delta, delta_unit (-u), all_pairs, pairs_from_reference
DELTAS = [(1, "f", False, False), (10, "f", True, False), (1.0, "m", False, False), (0.5, "m", True, False),
          (1.0, "m", False, True)]
RELATIONS = ["trans_part", "angle_deg", "full", "rot_part", "angle_rad", "point_distance",
             "point_distance_error_ratio"]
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
    from evo.main_rpe import rpe
    from evo.tools import file_interface as fi

    relation_of = {"trans_part": metrics.PoseRelation.translation_part,
                   "angle_deg": metrics.PoseRelation.rotation_angle_deg,
                   "full": metrics.PoseRelation.full_transformation,
                   "rot_part": metrics.PoseRelation.rotation_part,
                   "angle_rad": metrics.PoseRelation.rotation_angle_rad,
                   "point_distance": metrics.PoseRelation.point_distance,
                   "point_distance_error_ratio": metrics.PoseRelation.point_distance_error_ratio}
    unit_of = {"f": metrics.Unit.frames, "m": metrics.Unit.meters}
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
        for alignment, align, scale, origin, n in ALIGNMENTS:
            relations = RELATIONS if alignment in ("rigid", "similarity") and n == -1 else RELATIONS[:2]
            for delta, unit, all_pairs, from_ref in DELTAS:
                for relation in relations:
                    r = rpe(copy.deepcopy(ref), copy.deepcopy(est), relation_of[relation], delta, unit_of[unit],
                            rel_delta_tol=0.1, all_pairs=all_pairs, pairs_from_reference=from_ref, align=align,
                            correct_scale=scale, n_to_align=n, align_origin=origin)
                    rows.append([name, "rpe", alignment, n, delta, unit, int(all_pairs), int(from_ref), relation,
                                 len(r.np_arrays["error_array"])] + [r.stats[s] for s in STATS])
        for alignment, align, scale, origin, n in ALIGNMENTS:
            if n == -1:
                continue
            for relation in RELATIONS[:2]:
                r = ape(copy.deepcopy(ref), copy.deepcopy(est), relation_of[relation], align=align,
                        correct_scale=scale, n_to_align=n, align_origin=origin)
                rows.append([name, "ape", alignment, n, "", "", "", "", relation,
                             len(r.np_arrays["error_array"])] + [r.stats[s] for s in STATS])
    with open(os.path.join(fixtures, "peer_evo_rpe.csv"), "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["case", "metric", "alignment", "n_to_align", "delta", "delta_unit", "all_pairs",
                    "pairs_from_reference", "relation", "pairs"] + STATS)
        for r in rows:
            w.writerow(r[:10] + [repr(float(v)) for v in r[10:]])
    print("evo", evo.__version__, "->", os.path.join(fixtures, "peer_evo_rpe.csv"), len(rows), "rows")


if __name__ == "__main__":
    main()
