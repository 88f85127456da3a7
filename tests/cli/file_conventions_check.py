#!/usr/bin/python3
"""Checks what vodoe's files say they hold, read as a user reads them (h5py, json, pandas):
tests/cli/file_conventions_cli_test.cc runs it on the files of one small state-space campaign.

usage: file_conventions_check.py RESULTS.h5 RUNS.csv BIAS.csv FLIGHTS.h5 FLIGHTS.csv RUN

1. Every dataset of the simulate file FLIGHTS.h5 and of the results file has an attribute
   `units`; positions and per-axis datasets a `frame` (README, "Files and indices").
2. The simulate file's VO and MOCAP groups have their `rate`; every seen_from_* truth group has
   Σe (innovation_covariance) equal to the generator's; FLIGHTS.truth.json names scenario, seed,
   run and replicate and, per flight, campaign, run, design point, replicate.
3. One indexing convention: each flight of `vodoe simulate --run RUN` is labelled (campaign, run,
   design_point, replicate) identically in the simulate file, its truth sidecar, the CSV, the
   results file and the runs export — and it is the same flight: its VO sample count, noise truth
   and state-space truth equal the results file's row with those labels.
4. The identification rows of the bias export: the error quantiles against numpy.percentile and
   the models dropped as unstable (numpy's eigenvalues of A and A - K C) or failed, per cell.
Prints one line per failed check and exits 1, or "ok: …" and exits 0.
"""
import json
import math
import sys

import h5py
import numpy as np
import pandas as pd

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)


def same(a, b):
    a = math.nan if a is None else float(a)
    b = math.nan if b is None else float(b)
    return (math.isnan(a) and math.isnan(b)) or a == b


results_path, runs_path, bias_path, flights_path, flights_csv, run = sys.argv[1:7]
run = int(run)
res = h5py.File(results_path, "r")
fl = h5py.File(flights_path, "r")

# 1. units on every dataset, frame on the positions and per-axis ones.
walked = {}
for label, f in (("results", res), ("simulate", fl)):
    names = []

    def visit(name, obj):
        if isinstance(obj, h5py.Dataset):
            names.append(name)
            check("units" in obj.attrs, f"{label}: /{name} has no units attribute")

    f.visititems(visit)
    walked[label] = len(names)
    check(len(names) > 20, f"{label}: only {len(names)} datasets walked")
for path in ("vo/position", "vo/truth", "vo/reference", "vo/error", "mocap/position"):
    d = fl["campaign_0000"][path]
    check(d.attrs.get("units") == "m" and d.attrs.get("frame") == "world", f"simulate: {path} units/frame {dict(d.attrs)}")
check(fl["campaign_0000/vo/t"].attrs.get("units") == "s", "simulate: vo/t is not in s")
check(fl["campaign_0000/mocap/attitude"].attrs.get("frame") == "body->world", "simulate: attitude frame")
check(res["flights/noise/fit"].attrs.get("units").split(",")[0] == "m s^0.5", "results: noise/fit units")
check(res["flights/noise/fit"].attrs.get("frame") == "world", "results: noise/fit frame")
check(res["flights/duration"].attrs.get("units") == "s", "results: duration units")
check(res["design/factors/height/values"].attrs.get("units") == "m", "results: the height factor's units")
check(res["design/level_value"].attrs.get("units") == "m,rad/s", "results: level_value units")

# 2. rates, Σe in every seen_from group, the truth sidecar's provenance.
with open(flights_csv[:-4] + ".truth.json") as fh:
    truth = json.load(fh)
check(truth["format"] == "vodoe-flight-truth" and truth["version"] == 2, "truth.json: format/version")
for key in ("scenario", "seed", "run", "design_point", "replicate", "flights"):
    check(key in truth, f"truth.json: no {key}")
check(truth["scenario"] == fl.attrs["scenario"], "truth.json: scenario differs from the HDF5 file's")
check(truth["seed"] == int(fl.attrs["seed"]), "truth.json: seed differs from the HDF5 file's")
check(truth["run"] == run == int(fl.attrs["run"]), "truth.json / HDF5: run")
groups = sorted(k for k in fl.keys())
check(len(groups) == int(fl.attrs["flights"]) == len(truth["flights"]), f"flights: groups {groups}, truth {len(truth['flights'])}")
for g, t in zip(groups, truth["flights"]):
    grp = fl[g]
    check(grp["vo"].attrs["rate"] > 0 and grp["mocap"].attrs["rate"] > 0, f"{g}: vo/mocap rate")
    n_mocap = len(grp["mocap/t"])
    if n_mocap > 2:
        measured = (n_mocap - 1) / (grp["mocap/t"][-1] - grp["mocap/t"][0])
        check(abs(measured / grp["mocap"].attrs["rate"] - 1) < 0.01, f"{g}: mocap rate {grp['mocap'].attrs['rate']} vs {measured}")
    ss = grp["generator/state_space"]
    for name in ("seen_from_vo_position", "seen_from_true_position"):
        check("innovation_covariance" in ss[name], f"{g}: {name} has no innovation_covariance")
        if "innovation_covariance" in ss[name]:
            check(np.array_equal(ss[name]["innovation_covariance"][:], ss["innovation_covariance"][:]), f"{g}: {name} Σe")
        check(name[len("seen_from_"):] in t["state_space"]["seen_from"], f"truth.json: {name}")
        sf = t["state_space"]["seen_from"][name[len("seen_from_"):]]
        check(np.array_equal(np.array(sf["innovation_covariance"]), ss["innovation_covariance"][:]), f"truth.json: {name} Σe")

# 3. the same flight, labelled identically everywhere.
runs = pd.read_csv(runs_path)
csv = pd.read_csv(flights_csv)
fcampaign, frun = res["flights/campaign"][:], res["flights/run"][:]
labelled = 0
for g, t in zip(groups, truth["flights"]):
    a = fl[g].attrs
    labels = {k: int(a[k]) for k in ("campaign", "run", "design_point", "replicate")}
    check(g == "campaign_%04d" % labels["campaign"], f"{g}: group name vs campaign {labels['campaign']}")
    check(labels["run"] == run, f"{g}: run {labels['run']}")
    check(all(t[k] == v for k, v in labels.items()), f"{g}: truth.json labels {t} vs HDF5 {labels}")
    check(int(fl.attrs["design_point"]) == labels["design_point"] and int(fl.attrs["replicate"]) == labels["replicate"],
          f"{g}: root design_point/replicate")
    check((csv["campaign"] == labels["campaign"]).sum() == len(fl[g]["vo/t"]), f"{g}: CSV rows of campaign {labels['campaign']}")
    rows = np.nonzero((fcampaign == labels["campaign"]) & (frun == labels["run"]))[0]
    check(len(rows) == 1, f"{g}: {len(rows)} rows of the results file with its campaign and run")
    if len(rows) != 1:
        continue
    i = rows[0]
    check(int(res["flights/design_point"][i]) == labels["design_point"], f"{g}: results design_point")
    check(int(res["flights/replicate"][i]) == labels["replicate"], f"{g}: results replicate")
    er = runs[(runs["campaign"] == labels["campaign"]) & (runs["run"] == labels["run"])]
    check(len(er) == 1 and int(er["design_point"].iloc[0]) == labels["design_point"]
          and int(er["replicate"].iloc[0]) == labels["replicate"], f"{g}: runs export row")
    # … and it is the flight the results describe.
    check(int(res["flights/vo_samples"][i]) == len(fl[g]["vo/t"]), f"{g}: VO samples {len(fl[g]['vo/t'])} vs results {res['flights/vo_samples'][i]}")
    check(np.array_equal(res["flights/state_space_truth/A"][i], fl[g]["generator/state_space/A"][:]), f"{g}: true A")
    design_runs = res["design/run"][:]
    k = int(np.nonzero(design_runs == run)[0][0])
    check(int(res["design/design_point"][k]) == labels["design_point"] and int(res["design/replicate"][k]) == labels["replicate"],
          f"{g}: the run sheet's design point / replicate of run {run}")
    labelled += 1
check(labelled == len(groups) and labelled >= 2, f"only {labelled} flights labelled")
check(any(int(fl[g].attrs["replicate"]) > 0 for g in groups), "the run checked is the cell's first replicate: pick one > 0")

# 4. identification rows of the bias table: quantiles against numpy, dropped counts.
bias = pd.read_csv(bias_path, float_precision="round_trip")
ident = bias[bias["method"] != "allan-fit"]
check(len(ident) > 0, "bias: no identification rows")
n = len(fcampaign)
status = res["flights/status"].asstr()[:]
alone = res["flights/state_space_truth/alone"][:]
point = res["flights/design_point"][:]
percent = {"error_q05": 5, "error_q25": 25, "error_median": 50, "error_q75": 75, "error_q95": 95}
compared = 0
for variant in res["flights/ident_variants"].attrs["variants"].split(","):
    v = res["flights/ident_variants"][variant]
    method, input_ = variant.split(".")
    ok, has, known = v["ok"][:], v["has_model"][:], v["truth_known"][:]
    A, K, C = v["A"][:], v["K"][:], v["C"][:]

    def unstable(i):
        if not has[i]:
            return False
        return max(abs(np.linalg.eigvals(A[i]))) >= 1 or max(abs(np.linalg.eigvals(A[i] - K[i] @ C[i]))) >= 1

    for quantity in ("rel_h2_error", "rel_h2_noise_error", "rel_freq_error"):
        values = v[quantity][:]
        for cell in sorted(set(int(p) for p in point)) + [None]:
            mine = [i for i in range(n) if alone[i] and (cell is None or point[i] == cell)]
            dropped_unstable = [i for i in mine if status[i] == "completed" and unstable(i)]
            use = [i for i in mine if status[i] == "completed" and not unstable(i) and ok[i] and known[i]
                   and np.isfinite(values[i])]
            sel = ident[(ident["method"] == method) & (ident["input"] == input_) & (ident["quantity"] == quantity)
                        & (ident["cell"].isna() if cell is None else ident["cell"] == cell)]
            label = f"bias {variant} {quantity} cell {cell}"
            check(len(sel) == 1, f"{label}: {len(sel)} rows")
            if len(sel) != 1:
                continue
            row = sel.iloc[0]
            check(int(row["n"]) == len(use), f"{label}: n {row['n']}, numpy {len(use)}")
            check(int(row["dropped_unstable"]) == len(dropped_unstable), f"{label}: dropped_unstable {row['dropped_unstable']}, numpy {len(dropped_unstable)}")
            check(int(row["dropped_failed"]) == len(mine) - len(use) - len(dropped_unstable), f"{label}: dropped_failed")
            e = values[use]
            for column, p in percent.items():
                want = np.percentile(e, p) if len(e) else math.nan
                check(same(row[column], want), f"{label}: {column} {row[column]!r}, numpy {want!r}")
            compared += 1
check(compared >= 9, f"bias: only {compared} identification rows compared")

if failures:
    for line in failures[:40]:
        print(line)
    print(f"{len(failures)} checks failed")
    sys.exit(1)
print(f"ok: {walked['simulate']} simulate and {walked['results']} results datasets with units, {labelled} flights labelled "
      f"alike in five files, {compared} identification bias rows against numpy")
