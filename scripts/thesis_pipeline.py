#!/usr/bin/env python3
"""The thesis campaign, end to end, with the vodoe commands that exist today.

Until `vodoe run` (the campaign runner) lands, this is the most complete job: it takes the
embedded thesis scenario through the thesis' own procedure, on simulated flights whose truth
is known:

  1. `vodoe design`                       the run sheet of the 2^4 campaign (Table 1.1)
  2. `vodoe simulate --run K`             the 16 flights: truth, MOCAP, VO and VO error
  3. `vodoe allan --fit nkgm`             per run and axis: Allan deviation, N, K, T_B, Q_B (section 2.1)
  4. `vodoe ident --method po-moesp`      per run: 3x3 innovation model of the error (section 3.1)
                                          and its characteristics dsigma_B, sigma_G max, e max (section 3.3)
  5. `vodoe anova --model 2way`           2-way Type III ANOVA of every noise term and characteristic
                                          over the 16 runs (sections 2.3, 3.3)

Usage: thesis_pipeline.py VODOE_BINARY OUT_DIR
Writes OUT_DIR/design.*, flights/run_KK.csv, noise_terms.csv, characteristics.csv,
anova/<response>.txt, allan_run01.png and summary.txt.
"""
import csv
import json
import os
import shutil
import subprocess
import sys

AXES = ["x", "y", "z"]
TERMS = ["N", "K", "T_B", "Q_B"]


def vodoe(binary, *args):
    result = subprocess.run([binary, *args], capture_output=True, text=True)
    if result.returncode != 0:
        sys.exit(f"thesis_pipeline: 'vodoe {' '.join(args)}' failed: {result.stderr.strip()}")
    return result.stdout


def write(path, text):
    with open(path, "w") as f:
        f.write(text)


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: thesis_pipeline.py VODOE_BINARY OUT_DIR")
    binary, out = sys.argv[1], sys.argv[2]
    os.makedirs(os.path.join(out, "flights"), exist_ok=True)
    os.makedirs(os.path.join(out, "anova"), exist_ok=True)

    design = json.loads(vodoe(binary, "design", "--format", "json"))
    write(os.path.join(out, "design.json"), json.dumps(design, indent=2))
    write(os.path.join(out, "design.txt"), vodoe(binary, "design"))
    factors = [f["name"] for f in design["factors"]]
    runs = design["runs"]

    noise_rows, char_rows, flights = [], [], []
    for run in runs:
        k = run["run"]
        flight_csv = os.path.join(out, "flights", f"run_{k:02d}.csv")
        sim = json.loads(vodoe(binary, "simulate", "--run", str(k), "--out", flight_csv, "--format", "json"))
        flight = sim["flights"][0]
        flights.append(flight)
        print(f"run {k:2d}: {flight['cell']}: {flight['vo_samples']} VO samples, tracking RMS "
              f"{flight['tracking_rms'] * 100:.2f} cm, {flight['status']}", flush=True)
        levels = [run["levels"][f] for f in factors]
        row = {"run": k, **dict(zip(factors, levels))}
        for axis in AXES:
            allan = json.loads(vodoe(binary, "allan", "--csv", flight_csv, "--column", f"err_{axis}",
                                     "--rate", "15", "--fit", "nkgm", "--format", "json"))
            if k == 1:
                write(os.path.join(out, f"allan_run01_{axis}.json"), json.dumps(allan, indent=2))
            for term in TERMS:
                row[f"{term}_{axis}"] = allan["fit"][term]
        noise_rows.append(row)
        ident = json.loads(vodoe(binary, "ident", "--csv", flight_csv, "--inputs", "vo_x,vo_y,vo_z",
                                 "--outputs", "err_x,err_y,err_z", "--order", "3", "--block-rows", "10",
                                 "--method", "po-moesp", "--no-feedthrough", "--format", "json"))
        c = ident["characteristics"]
        char_rows.append({"run": k, **dict(zip(factors, levels)), "dsigma_B": c["dsigma_B"],
                          "sigma_G1_max": c["sigma_G_max"][0], "sigma_G2_max": c["sigma_G_max"][1],
                          "sigma_G3_max": c["sigma_G_max"][2], "e_max": c["e_max"]})

    def write_csv(name, rows):
        path = os.path.join(out, name)
        with open(path, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
            w.writeheader()
            w.writerows(rows)
        return path

    noise_csv = write_csv("noise_terms.csv", noise_rows)
    char_csv = write_csv("characteristics.csv", char_rows)

    summary = ["vodoe thesis campaign (simulated): 16 flights, 2-way Type III ANOVA per response", ""]
    for path, responses in [(noise_csv, [f"{t}_{a}" for t in TERMS for a in AXES]),
                            (char_csv, ["dsigma_B", "sigma_G1_max", "sigma_G2_max", "sigma_G3_max", "e_max"])]:
        for response in responses:
            table = vodoe(binary, "anova", "--csv", path, "--response", response, "--factors", ",".join(factors),
                          "--model", "2way", "--sstype", "3")
            write(os.path.join(out, "anova", f"{response}.txt"), table)
            sources = json.loads(vodoe(binary, "anova", "--csv", path, "--response", response, "--factors",
                                       ",".join(factors), "--model", "2way", "--sstype", "3", "--format", "json"))
            significant = [s["name"] for s in sources["sources"] if s["p"] is not None and s["p"] < 0.05]
            summary.append(f"{response:14s} significant at 5 %: {', '.join(significant) if significant else '-'}")
    write(os.path.join(out, "summary.txt"), "\n".join(summary) + "\n")
    print("\n".join(summary))

    if shutil.which("gnuplot"):
        plot_allan(out)
    print(f"wrote {out}/: design.*, flights/, noise_terms.csv, characteristics.csv, anova/, summary.txt")


def plot_allan(out):
    """Allan deviation of run 1 per axis with its confidence intervals and the fitted model:
    N²/τ + K²τ/3 + the Gauss-Markov term of eq. 2.17, (Q_B T_B²/τ)[1 − (T_B/2τ)(3 − 4e^(−τ/T_B) + e^(−2τ/T_B))]."""
    data_files, plots = [], []
    colours = {"x": "#1f77b4", "y": "#2ca02c", "z": "#d62728"}
    for axis in AXES:
        with open(os.path.join(out, f"allan_run01_{axis}.json")) as f:
            a = json.load(f)
        dat = os.path.join(out, f"allan_run01_{axis}.dat")
        with open(dat, "w") as f:
            for tau, adev, lo, hi in zip(a["tau"], a["adev"], a["ci_low"], a["ci_high"]):
                f.write(f"{tau} {adev} {lo} {hi}\n")
        data_files.append(dat)
        fit = a["fit"]
        n, k, tb, qb = fit["N"], fit["K"], fit["T_B"], fit["Q_B"]
        gm = f"({qb}*{tb}**2/x)*(1-({tb}/(2*x))*(3-4*exp(-x/{tb})+exp(-2*x/{tb})))" if tb > 0 and qb > 0 else "0"
        c = colours[axis]
        plots.append(f"'{dat}' using 1:2:3:4 with yerrorbars pt 7 ps 0.6 lc rgb '{c}' title 'ADEV {axis} (68 % CI)'")
        plots.append(f"sqrt({n}**2/x + {k}**2*x/3 + {gm}) with lines lw 2 lc rgb '{c}' "
                     f"title 'fit {axis}: N={n:.2e}, K={k:.2e}, T_B={tb:.3g} s'")
        if n > 0:
            plots.append(f"{n}/sqrt(x) with lines dt 2 lc rgb '{c}' notitle")
    script = "\n".join([
        "set terminal pngcairo size 900,600",
        f"set output '{os.path.join(out, 'allan_run01.png')}'",
        "set logscale xy", "set grid", "set key left top",
        "set xlabel 'tau [s]'", "set ylabel 'Allan deviation of the VO error [m]'",
        "set title 'Run 1: overlapping Allan deviation and the fitted noise model (dashed: white-noise term)'",
        "set samples 400",
        "plot " + ", ".join(plots),
    ])
    subprocess.run(["gnuplot"], input=script, text=True, check=True)
    for dat in data_files:
        os.remove(dat)


if __name__ == "__main__":
    main()
