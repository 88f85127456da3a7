#!/usr/bin/python3
"""Reads the tables `vodoe export` wrote with pandas and checks every number against the HDF5
datasets of the results file, read with h5py (tests/cli/export_cli_test.cc runs it).

usage: export_readback.py RESULTS.h5 DIR   (DIR holds runs.csv, runs.json, anova.csv, …)
The models, cv and interpolation tables are computed from the file, not stored: they are checked
CSV against JSON, the models table's cell truths against the flights' generator truth, and the
interpolation table's count of stable predictors against the thesis' interpolation redone here
with numpy on the identified matrices of the file.
Prints one line per check that failed and exits 1, or prints "ok: …" and exits 0.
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
    """Equal doubles, NaN equal to NaN (CSV empty field, JSON null)."""
    if a is None:
        a = math.nan
    if b is None:
        b = math.nan
    a, b = float(a), float(b)
    return (math.isnan(a) and math.isnan(b)) or a == b


results, folder = sys.argv[1], sys.argv[2]
f = h5py.File(results, "r")
n = int(f.attrs["flights"])
tables = {}
for name in ("runs", "anova", "bias", "models", "cv", "interpolation"):
    # round_trip: pandas' default fast float parser may be off by an ulp.
    csv = pd.read_csv(f"{folder}/{name}.csv", float_precision="round_trip")
    with open(f"{folder}/{name}.json") as fh:
        rows = json.load(fh)
    js = pd.DataFrame(rows)
    check(list(csv.columns) == list(js.columns), f"{name}: CSV and JSON columns differ")
    check(len(csv) == len(js), f"{name}: CSV has {len(csv)} rows, JSON {len(js)}")
    tables[name] = (csv, js)

# runs: one row per flight; every numeric dataset of /flights with first dimension n is there,
# element by element, and equal.
csv, js = tables["runs"]
check(len(csv) == n, f"runs: {len(csv)} rows for {n} flights")
compared = 0


def visit(name, obj):
    global compared
    if not isinstance(obj, h5py.Dataset) or obj.ndim < 1 or obj.shape[0] != n:
        return
    parent = obj.parent
    if "start" in parent and "count" in parent:
        return  # ragged: not in the table
    if "/models/" in obj.name:
        return
    rel = obj.name[len("/flights/"):]
    strings = obj.dtype.kind in "SOU"
    data = obj.asstr()[:] if strings else obj[:]
    labels = []
    axes = parent.attrs.get("axes", "")
    terms = parent.attrs.get("terms", "")
    lists = [x.split(",") for x in (axes, terms) if x]
    used = [False] * len(lists)
    for d in data.shape[1:]:
        chosen = None
        for k, l in enumerate(lists):
            if not used[k] and len(l) == d:
                chosen, used[k] = l, True
                break
        labels.append(chosen or [str(i) for i in range(d)])
    for index in np.ndindex(*data.shape[1:]):
        column = rel + "".join(f"[{labels[k][i]}]" for k, i in enumerate(index))
        check(column in csv.columns, f"runs: no column {column}")
        if column not in csv.columns:
            continue
        want = data[(slice(None),) + index]
        if strings:  # e.g. noise/model[x]: the model fitted to each axis
            got = csv[column].fillna("").astype(str).tolist()
            check(got == list(want), f"runs: {column} differs from the HDF5 strings")
            continue
        for i in range(n):
            ok_csv = same(csv[column].iloc[i], want[i])
            ok_js = same(js[column].iloc[i], want[i])
            check(ok_csv and ok_js, f"runs: {column} row {i}: csv {csv[column].iloc[i]} json {js[column].iloc[i]} hdf5 {want[i]}")
        compared += 1


f["flights"].visititems(visit)
check(compared > 30, f"runs: only {compared} numeric columns compared")
check((csv["campaign"].values == f["flights/campaign"][:]).all(), "runs: campaign column")
level_labels = f["design/level_label"].asstr()[:]
runs = f["design/run"][:]
factor_names = f["design/factor_names"].asstr()[:]
kinds = f["design/factor_kinds"].asstr()[:]
values = f["design/level_value"][:]
row_of = {int(r): k for k, r in enumerate(runs)}
for j, name in enumerate(factor_names):
    check(name in csv.columns, f"runs: no factor column {name}")
    for i in range(n):
        k = row_of[int(f["flights/run"][i])]
        if kinds[j] == "quantitative":
            check(same(csv[name].iloc[i], values[k, j]), f"runs: {name} row {i}")
        else:
            check(str(csv[name].iloc[i]) == level_labels[k, j], f"runs: {name} row {i}")

# anova: for every transform group (/anova_transforms/T, or /anova alone in older files), every
# source row of every ok response of every campaign, then Error and Total, equal to ss, df, ms,
# f, p and residual_*, total_*, lambda of that group.
csv_all, js_all = tables["anova"]
groups = {}
if "anova_transforms" in f:
    for name in f["anova_transforms"].attrs["transforms"].split(","):
        groups[name] = f["anova_transforms"][name]
else:
    groups[f["anova"].attrs["transform"]] = f["anova"]
check(set(csv_all["transform"]) == set(groups), f"anova: transforms {set(csv_all['transform'])} vs {set(groups)}")
expected_rows = 0
for transform, g in groups.items():
    csv = csv_all[csv_all["transform"] == transform]
    js = js_all[js_all["transform"] == transform]
    responses = g["response_names"].asstr()[:]
    sources = g["source_names"].asstr()[:]
    ok = g["ok"][:]
    count = g["source_count"][:]
    for c in range(len(g["campaign"])):
        campaign = int(g["campaign"][c])
        for j, response in enumerate(responses):
            if not ok[c, j]:
                continue
            sub = csv[(csv["campaign"] == campaign) & (csv["response"] == response)]
            sub_js = js[(js["campaign"] == campaign) & (js["response"] == response)]
            check(len(sub) == count[c, j] + 2, f"anova {transform}: campaign {campaign} {response}: {len(sub)} rows")
            expected_rows += count[c, j] + 2
            for k in range(count[c, j]):
                row = sub[sub["source"] == sources[k]]
                row_js = sub_js[sub_js["source"] == sources[k]]
                for col, ds in (("ss", "ss"), ("df", "df"), ("ms", "ms"), ("F", "f"), ("p", "p")):
                    want = g[ds][c, j, k]
                    check(len(row) == 1 and same(row[col].iloc[0], want) and same(row_js[col].iloc[0], want),
                          f"anova {transform}: campaign {campaign} {response} {sources[k]} {col}")
                check(len(row) == 1 and same(row["lambda"].iloc[0], g["lambda"][c, j]), f"anova {transform}: lambda")
            err = sub[sub["source"] == "Error"]
            tot = sub[sub["source"] == "Total"]
            check(len(err) == 1 and same(err["ss"].iloc[0], g["residual_ss"][c, j]) and same(err["df"].iloc[0], g["residual_df"][c, j])
                  and same(err["ms"].iloc[0], g["residual_ms"][c, j]), f"anova {transform}: {campaign} {response} Error")
            check(len(tot) == 1 and same(tot["ss"].iloc[0], g["total_ss"][c, j]) and same(tot["df"].iloc[0], g["total_df"][c, j]),
                  f"anova {transform}: {campaign} {response} Total")
check(len(csv_all) == expected_rows and expected_rows > 0, f"anova: {len(csv_all)} rows, expected {expected_rows}")

# bias: the pooled row of N_x recomputed from /flights/noise (fit − truth over completed flights
# whose truth is known).
csv, js = tables["bias"]
fit = f["flights/noise/fit"][:]
truth = f["flights/noise/truth"][:]
known = f["flights/noise/truth_known"][:]
status = f["flights/status"].asstr()[:]
counts = f["flights/allan/count"][:]
terms = f["flights/noise"].attrs["terms"].split(",")
for q in ("N_x", "K_y", "N_z"):
    term, axis = q.rsplit("_", 1)
    a, t = "xyz".index(axis), terms.index(term)
    use = [i for i in range(n) if status[i] == "completed" and known[i, a] and counts[i, a] > 0]
    e = np.array([fit[i, a, t] - truth[i, a, t] for i in use])
    row = csv[(csv["quantity"] == q) & csv["cell"].isna()]
    check(len(row) == 1, f"bias: pooled row of {q}")
    if len(row) == 1 and len(e):
        check(int(row["n"].iloc[0]) == len(use), f"bias: n of {q}")
        check(abs(row["bias"].iloc[0] - e.mean()) <= 1e-12 * max(1.0, abs(e).max()), f"bias: bias of {q}")
        check(abs(row["rmse"].iloc[0] - math.sqrt((e * e).mean())) <= 1e-12 * max(1.0, abs(e).max()), f"bias: rmse of {q}")
        check(row["input"].isna().all() and (row["method"] == "allan-fit").all(), f"bias: method/input of {q}")
    # the JSON pooled row has cell null
    rows_js = js[(js["quantity"] == q) & js["cell"].isna()]
    check(len(rows_js) == 1, f"bias: JSON pooled row of {q}")

# bias quantiles and dropped counts: every allan-fit row (each cell and pooled) against
# numpy.percentile (its default, linear = Hyndman-Fan type 7) of fit - truth over the same
# flights, to the last bit; the flights left out counted from the file, so that
# n + dropped_unstable + dropped_failed = the flights of the cell whose truth is known.
design_point = f["flights/design_point"][:]
quantile_rows = 0
percent = {"error_q05": 5, "error_q25": 25, "error_median": 50, "error_q75": 75, "error_q95": 95}
for _, row in csv[csv["method"] == "allan-fit"].iterrows():
    term, axis = row["quantity"].rsplit("_", 1)
    a, t = "xyz".index(axis), terms.index(term)
    cell = None if pd.isna(row["cell"]) else int(row["cell"])
    mine = [i for i in range(n) if known[i, a] and (cell is None or design_point[i] == cell)]
    use = [i for i in mine if status[i] == "completed" and counts[i, a] > 0 and np.isfinite(fit[i, a, t])]
    e = np.array([fit[i, a, t] - truth[i, a, t] for i in use])
    label = f"bias: {row['quantity']} cell {cell}"
    check(int(row["n"]) == len(use), f"{label}: n {row['n']}, h5py {len(use)}")
    check(int(row["dropped_unstable"]) == 0, f"{label}: dropped_unstable of a noise term")
    check(int(row["dropped_failed"]) == len(mine) - len(use), f"{label}: dropped_failed {row['dropped_failed']}, h5py {len(mine) - len(use)}")
    for column, p in percent.items():
        want = np.percentile(e, p) if len(e) else math.nan
        check(same(row[column], want), f"{label}: {column} {row[column]!r}, numpy {want!r}")
    quantile_rows += 1
check(quantile_rows > 0, "bias: no allan-fit rows to compare quantiles on")

# models and cv: the CSV and the JSON hold the same cells; every (prediction) row's truth is a
# true value the flights of the file were generated with, and every such value has its row.
for name in ("models", "cv", "interpolation"):
    csv, js = tables[name]
    for column in csv.columns:
        for i in range(min(len(csv), len(js))):
            a, b = csv[column].iloc[i], js[column].iloc[i]
            numeric = isinstance(a, (int, float, np.integer, np.floating)) and not isinstance(a, bool)
            ok = same(a, b) if numeric and (b is None or isinstance(b, (int, float))) else (
                (pd.isna(a) and b is None) or str(a) == str(b))
            check(ok, f"{name}: {column} row {i}: csv {a!r} json {b!r}")
models = tables["models"][0]
pred = models[models["term"] == "(prediction)"]
check(len(pred) > 0, "models: no (prediction) rows")
for q in sorted(set(pred["response"])):
    term, axis = q.rsplit("_", 1)
    a, t = "xyz".index(axis), terms.index(term)
    want = sorted({float(truth[i, a, t]) for i in range(n) if status[i] == "completed" and known[i, a]})
    got = sorted(set(float(v) for v in pred[pred["response"] == q]["truth"]))
    check(got == want, f"models: cell truths of {q} {got} are not the flights' {want}")
cv = tables["cv"][0]
parametric, predictor = cv[cv["family"] == "parametric"], cv[cv["family"] == "predictor"]
check(set(cv["family"]) == {"parametric", "predictor"}, f"cv: families {set(cv['family'])}")
check(set(parametric["scheme"]) == {"loo", "kfold"}, "cv: parametric schemes")
check(set(predictor["scheme"]) == {"flight"}, f"cv: predictor schemes {set(predictor['scheme'])} (two TAV levels: flight only)")
check(set(predictor["response"]) == {"E_abs", "E_abs_x", "E_abs_y", "E_abs_z"}, "cv: predictor responses")
check(parametric["pairs"].isna().all() and (predictor["pairs"] > 0).all(), "cv: pairs")
check(((predictor["cv_rmse"] > 0) & (predictor["in_sample_rmse"] > 0)).all(), "cv: predictor E_abs not positive")

# interpolation: the identified-basis rows' stable counts against the interpolation of eq.
# 4.71-4.74 redone with numpy on /flights/ident (entries whose TAV level means differ by more than
# the threshold get the least-squares line, the others the mean), A - K C at every level.
interp = tables["interpolation"][0]
runs_table = tables["runs"][0]
ident_ok = f["flights/ident/ok"][:].astype(bool)
mats = {m: f[f"flights/ident/{m}"][:] for m in ("A", "C", "K")}
threshold = float(interp["threshold"].iloc[0])
levels = sorted(set(float(v) for v in runs_table["tav"]))
stable = {v: 0 for v in levels}
built = 0
for c in sorted(set(runs_table["campaign"])):
    idx = [i for i in range(n) if runs_table["campaign"].iloc[i] == c]
    if not all(ident_ok[i] and status[i] == "completed" for i in idx):
        continue
    built += 1
    x = np.array([float(runs_table["tav"].iloc[i]) for i in idx])

    def fitted(m, at):
        v = mats[m][idx]  # runs x rows x cols
        means = np.array([v[x == lv].mean(axis=0) for lv in levels])
        linear = means.max(axis=0) - means.min(axis=0) > threshold
        xc = x - x.mean()
        slope = np.tensordot(xc, v - v.mean(axis=0), axes=(0, 0)) / (xc @ xc)
        line = v.mean(axis=0) + slope * (at - x.mean())
        return np.where(linear, line, v.mean(axis=0))

    for lv in levels:
        a, k, cm = fitted("A", lv), fitted("K", lv), fitted("C", lv)
        if max(abs(np.linalg.eigvals(a - k @ cm))) < 1.0:
            stable[lv] += 1
rows = interp[(interp["basis"] == "identified") & (interp["held_out"] == 0)]
check(len(rows) == len(levels), f"interpolation: {len(rows)} identified-basis rows for {len(levels)} TAV levels")
for _, row in rows.iterrows():
    check(int(row["campaigns"]) == built, f"interpolation: {row['campaigns']} campaigns, numpy built {built}")
    check(int(row["predictor_stable"]) == stable[float(row["tav"])],
          f"interpolation: tav {row['tav']}: {row['predictor_stable']} stable, numpy {stable[float(row['tav'])]}")
    check(0.0 <= float(row["predictor_stable_rate"]) <= 1.0, "interpolation: rate outside [0, 1]")

if failures:
    for line in failures[:40]:
        print(line)
    print(f"{len(failures)} checks failed")
    sys.exit(1)
print(f"ok: {n} flights, {compared} per-flight numeric columns, {expected_rows} ANOVA rows, {len(tables['bias'][0])} bias rows ({quantile_rows} quantile rows against numpy), "
      f"{len(models)} model rows, {len(cv)} cv rows, {len(interp)} interpolation rows")
