#!/usr/bin/env python3
"""The scenarios of bench/RESULTS.md "Session 10 — what makes the fitted N depend on TAV".

Each is the thesis campaign (flight reuse: cell) with its generator's true noise coefficients given
per design point (error_model.noise.source: cells) — the thesis truths, read from one `vodoe run`
of the thesis exported with `vodoe export --table runs` — and some of them held at the mean of the
two TAV levels of their cell (the cells differing only in TAV share the value), so that only those
stop varying with TAV; optionally with equal flight durations across TAV (circle_time 62.83 s).
N is not touched: its truth has no TAV effect in the thesis models.

    vodoe run THESIS_REUSE.yaml --out truth --no-report      # one campaign: the truths per cell
    vodoe export truth/results.h5 --table runs --format csv > runs.csv
    python3 bench/tav_artefact_scenarios.py THESIS_REUSE.yaml runs.csv OUTDIR
    vodoe power OUTDIR/NAME.yaml --replicates 1,3 --campaigns 100 --responses N_x,N_y --threads 2

A coefficient 0 in the truth is a Gauss–Markov term the thesis' non-positive policy dropped; the
TAV mean is then the other level's value (the term present at both levels).
"""
import csv
import re
import sys

TERMS = ["N", "K", "T_B", "Q_B"]
TAV_BIT = 2  # tav is the second factor: bit 1 of the standard-order design point


def main(base_path, runs_path, out_dir):
    rows = sorted(csv.DictReader(open(runs_path)), key=lambda r: int(r["design_point"]))
    truth = [{t: [float(r[f"noise/truth[{a}][{t}]"]) for a in "xyz"] for t in TERMS} for r in rows]
    base = open(base_path).read()
    if "\nstudies:" in base:
        base = base[: base.index("\nstudies:")] + "\n"

    def tav_mean(dp, term, axis):
        values = [v for v in (truth[dp][term][axis], truth[dp ^ TAV_BIT][term][axis]) if v > 0]
        return sum(values) / len(values) if values else 0.0

    def write(name, tav_free, equal_durations):
        lines = []
        for dp in range(len(truth)):
            parts = []
            for t in TERMS:
                values = [tav_mean(dp, t, a) if t in tav_free else truth[dp][t][a] for a in range(3)]
                parts.append(f"{t}: [{', '.join('%.17g' % v for v in values)}]")
            lines.append(f"      - {{design_point: {dp}, {', '.join(parts)}}}")
        text = re.sub(r"^name: .*$", "name: " + name, base, count=1, flags=re.M)
        text, n = re.subn(r"  noise:\n    source: thesis.*?non_positive_policy: thesis\n",
                          "  noise:\n    source: cells\n    non_positive_policy: thesis\n    cells:\n" + "\n".join(lines) + "\n",
                          text, flags=re.S)
        if n != 1:
            sys.exit("the base scenario has no 'noise: source: thesis … non_positive_policy: thesis' block")
        if equal_durations:
            text = text.replace("    laps: 2\n", "    laps: 2\n    circle_time: 62.83\n", 1)
        open(f"{out_dir}/{name}.yaml", "w").write(text)

    write("cells_thesis", [], False)                     # the thesis truths as cells: the same flights
    write("cells_free_circle", ["K", "T_B", "Q_B"], True)
    write("cells_free_laps", ["K", "T_B", "Q_B"], False)
    write("cells_kfree_circle", ["K"], True)
    write("cells_gmfree_circle", ["T_B", "Q_B"], True)


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit("usage: tav_artefact_scenarios.py BASE.yaml RUNS.csv OUTDIR")
    main(*sys.argv[1:])
