#!/usr/bin/python3
"""The noise model of vodoe's identification against two peers and the truth over many flights of
the state-space-only thesis scenario (issue 20, "Checked by"): every flight is flown with
`vodoe simulate --run K --replicate R`, identified by `vodoe ident` (PO-MOESP, order 3, 10 block
rows, no feedthrough, default noise route), by the numpy peer tests/peers/pomoesp_pe_peer.py
(PO-MOESP + prediction-error K, imported) and by SLICOT (tests/peers/slicot_noise_model.cc:
IB01AD/IB01BD METH='M', JOBCK='K'), and compared with the generator's truth of the flight's
sidecar (F.truth.json) and its minimum-phase innovation form.

Per flight (written to OUT/flights.csv) and summarised as median and 5/25/75/95 % quantiles:
  - trace Σe: vodoe, the numpy peer, SLICOT IB01BD (C P Cᵀ + Ry), SLICOT's predictor's residual
    covariance, the generator's Σe and the minimum-phase Σe;
  - the noise channel's relative H2 error against the minimum-phase truth, vodoe and the peer
    (both computed by the peer's rel_h2 on the returned matrices);
  - the steady-state predictor's mean |y − ŷ| (mean over the three axes of the per-axis mean, mm):
    vodoe (its A, B, C, K from its predictor_x0), the peer (from its x̂0), and the true
    (minimum-phase) predictor from x̂(0) = 0.

  /usr/bin/python3 bench/peers/ident_noise_study.py --vodoe build/release/cli/vodoe \\
      --scenario tests/fixtures/ident_noise/thesis_state_space.yaml --replicates 13 --jobs 2 --out /tmp/ident_noise_study

16 runs × 13 replicates = 208 flights (the issue's count). Needs libslicot-dev, liblapack-dev,
libblas-dev and g++ (the SLICOT peer is compiled into OUT/ first).
"""
import argparse
import csv
import json
import multiprocessing
import os
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "tests", "peers"))
import pomoesp_pe_peer as peer  # noqa: E402

INPUTS = ["vo_x", "vo_y", "vo_z"]
OUTPUTS = ["err_x", "err_y", "err_z"]
ORDER, BLOCK_ROWS = 3, 10


def read_slicot(path):
    mats = {}
    for line in open(path):
        p = line.split()
        if len(p) == 4 and not p[0].startswith("#"):
            mats.setdefault(p[0], {})[(int(p[1]), int(p[2]))] = float(p[3])
    out = {}
    for name, entries in mats.items():
        r = max(i for i, _ in entries) + 1
        c = max(j for _, j in entries) + 1
        m = np.zeros((r, c))
        for (i, j), v in entries.items():
            m[i, j] = v
        out[name] = m
    return out


def mean_abs_mm(eps):
    return float(np.mean(np.abs(eps).mean(axis=0)) * 1e3)


def one_flight(job):
    args, run, rep = job
    base = os.path.join(args.out, "flights", f"run{run}_rep{rep}")
    csv_path = base + ".csv"
    subprocess.run([args.vodoe, "simulate", args.scenario, "--run", str(run), "--replicate", str(rep), "--out",
                    csv_path, "--threads", "1"], check=True, capture_output=True)
    data = peer.read_columns(csv_path, INPUTS + OUTPUTS)
    u, y = data[:, :3], data[:, 3:]
    with open(base + ".truth.json") as f:
        ss = json.load(f)["replicates"][0]["state_space"]
    seen = ss["seen_from"]["vo_position"]
    ta, tb, tc, tk = (np.array(seen[k], dtype=float) for k in ("A", "B", "C", "K"))
    tsig = np.array(ss["innovation_covariance"], dtype=float)
    kmp, smp, _ = peer.minimum_phase_form(ta, tc, tk, tsig)
    mp = (ta, tb, tc, kmp, smp)
    row = {"run": run, "replicate": rep, "tav": ss["tav"], "samples": u.shape[0],
           "trace_sigma_truth": float(np.trace(tsig)), "trace_sigma_truth_mp": float(np.trace(smp))}
    eps_true, _ = peer.predictor_residuals(ta, tb, tc, kmp, np.zeros(3), u, y, False)
    row["e_abs_mm_true"] = mean_abs_mm(eps_true)

    # vodoe
    out = subprocess.run([args.vodoe, "ident", "--csv", csv_path, "--inputs", ",".join(INPUTS), "--outputs",
                          ",".join(OUTPUTS), "--order", str(ORDER), "--block-rows", str(BLOCK_ROWS),
                          "--no-feedthrough", "--format", "json"], capture_output=True, text=True)
    row["vodoe_ok"] = out.returncode == 0
    if out.returncode == 0:
        v = json.loads(out.stdout)
        if v["noise_model"]["available"]:
            va, vb, vc, vk, vs = (np.array(v[k], dtype=float) for k in ("A", "B", "C", "K", "innovation_cov"))
            row["trace_sigma_vodoe"] = float(np.trace(vs))
            row["rel_h2_noise_mp_vodoe"] = peer.rel_h2((va, vb, vc, vk, vs), mp, "noise")
            row["rel_h2_input_vodoe"] = peer.rel_h2((va, vb, vc, vk, vs), mp, "input")
            eps_v, _ = peer.predictor_residuals(va, vb, vc, vk, np.array(v["predictor_x0"], dtype=float), u, y, False)
            row["e_abs_mm_vodoe"] = mean_abs_mm(eps_v)
            row["vodoe_consistent"] = v["noise_model"]["consistent"]

    # numpy peer
    try:
        a, c, _ = peer.po_moesp(u, y, ORDER, BLOCK_ROWS)
        b, x0 = peer.b_and_x0(a, c, u, y)
        k, xh0, sigma, eps, _ = peer.fit_noise_model_multistart(a, b, c, u, y, x0)
        row["trace_sigma_peer"] = float(np.trace(sigma))
        row["rel_h2_noise_mp_peer"] = peer.rel_h2((a, b, c, k, sigma), mp, "noise")
        row["e_abs_mm_peer"] = mean_abs_mm(eps)
    except Exception as e:  # recorded, not fatal: the summary counts the flights each method lacks
        row["peer_error"] = str(e)

    # SLICOT
    sl_path = base + ".slicot.txt"
    with open(sl_path, "w") as f:
        r = subprocess.run([args.slicot, csv_path, ",".join(INPUTS), ",".join(OUTPUTS), str(BLOCK_ROWS), str(ORDER)],
                           stdout=f, stderr=subprocess.PIPE, text=True)
    if r.returncode == 0:
        s = read_slicot(sl_path)
        row["trace_sigma_slicot_ib01bd"] = float(np.trace(s["innovation_cov"]))
        row["trace_sigma_slicot_predictor"] = float(np.trace(s["residual_cov"]))
    if not args.keep:
        for ext in (".csv", ".truth.json", ".slicot.txt"):
            os.remove(base + ext)
    return row


COLUMNS = ["trace_sigma_vodoe", "trace_sigma_peer", "trace_sigma_slicot_ib01bd", "trace_sigma_slicot_predictor",
           "trace_sigma_truth", "trace_sigma_truth_mp", "rel_h2_noise_mp_vodoe", "rel_h2_noise_mp_peer",
           "rel_h2_input_vodoe", "e_abs_mm_vodoe", "e_abs_mm_peer", "e_abs_mm_true"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--vodoe", default=os.path.join(ROOT, "build", "release", "cli", "vodoe"))
    ap.add_argument("--scenario", default=os.path.join(ROOT, "tests", "fixtures", "ident_noise", "thesis_state_space.yaml"))
    ap.add_argument("--runs", type=int, default=16)
    ap.add_argument("--replicates", type=int, default=13)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default="/tmp/ident_noise_study")
    ap.add_argument("--keep", action="store_true", help="keep every flight's files")
    ap.add_argument("--summarize", metavar="FLIGHTS_CSV", help="only print the summary of an earlier run's flights.csv")
    args = ap.parse_args()
    if args.summarize:
        with open(args.summarize, newline="") as f:
            rows = list(csv.DictReader(f))
        print(f"{len(rows)} flights from {args.summarize}")
        summarize(rows)
        return
    os.makedirs(os.path.join(args.out, "flights"), exist_ok=True)
    args.slicot = os.path.join(args.out, "slicot_noise_model")
    subprocess.run(["g++", "-O2", "-std=c++17", os.path.join(ROOT, "tests", "peers", "slicot_noise_model.cc"), "-o",
                    args.slicot, "-lslicot", "-llapack", "-lblas"], check=True)
    jobs = [(args, run, rep) for rep in range(1, args.replicates + 1) for run in range(1, args.runs + 1)]
    with multiprocessing.Pool(args.jobs) as pool:
        rows = []
        for i, row in enumerate(pool.imap_unordered(one_flight, jobs), 1):
            rows.append(row)
            if i % 20 == 0:
                print(f"{i}/{len(jobs)} flights", file=sys.stderr, flush=True)
    rows.sort(key=lambda r: (r["replicate"], r["run"]))
    keys = sorted({k for r in rows for k in r})
    with open(os.path.join(args.out, "flights.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
    print(f"{len(rows)} flights of {args.scenario} ({args.runs} runs x {args.replicates} replicates); "
          f"per-flight figures in {os.path.join(args.out, 'flights.csv')}")
    summarize(rows)


def number(x):
    if isinstance(x, (int, float)):
        return float(x)
    try:
        return float(x)
    except (TypeError, ValueError):
        return None


def summarize(rows):
    print(f"{'quantity':32s} {'n':>4s} {'q05':>11s} {'q25':>11s} {'median':>11s} {'q75':>11s} {'q95':>11s}")
    for col in COLUMNS:
        present = [number(r.get(col)) for r in rows if number(r.get(col)) is not None]
        vals = np.array([v for v in present if np.isfinite(v)], dtype=float)
        nan_count = len(present) - vals.size
        if vals.size == 0:
            print(f"{col:32s} {0:4d}")
            continue
        q = np.quantile(vals, [0.05, 0.25, 0.5, 0.75, 0.95])
        extra = f"  (+{nan_count} NaN: identified A unstable, no H2 norm)" if nan_count else ""
        print(f"{col:32s} {vals.size:4d} " + " ".join(f"{x:11.4g}" for x in q) + extra)
    print(f"flights the peer failed on: {sum(1 for r in rows if r.get('peer_error'))}; "
          f"vodoe noise models marked inconsistent: {sum(1 for r in rows if str(r.get('vodoe_consistent')) == 'False')}")

    def ratio(a, b):
        out = []
        for r in rows:
            x, y = number(r.get(a)), number(r.get(b))
            if x is not None and y is not None and np.isfinite(x) and np.isfinite(y) and y != 0:
                out.append(x / y)
        return np.array(out)

    for a, b, tol in (("trace_sigma_vodoe", "trace_sigma_peer", 0.05),
                      ("trace_sigma_vodoe", "trace_sigma_slicot_ib01bd", 0.05),
                      ("trace_sigma_vodoe", "trace_sigma_slicot_predictor", 0.05),
                      ("rel_h2_noise_mp_vodoe", "rel_h2_noise_mp_peer", 0.10),
                      ("e_abs_mm_vodoe", "e_abs_mm_peer", 0.10)):
        x = ratio(a, b)
        within = np.mean(np.abs(x - 1.0) <= tol)
        print(f"{a} / {b}: median {np.median(x):.6f}, range [{x.min():.6f}, {x.max():.6f}], "
              f"within {100 * tol:.0f} % on {100 * within:.1f} % of {x.size} flights")


if __name__ == "__main__":
    main()
