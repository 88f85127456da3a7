"""Peer for estimation/linear_model/weighted_anova.h: the Type III F test of every term of a
weighted least-squares fit of factorial data, by statsmodels (WLS with sum-to-zero coding, the
Wald F test of each term's coefficients, which is what anova_lm(typ=3) reports for a WLS fit).
Writes into tests/fixtures/wls/:
  cases.csv          id, factors, model (main|2way|full), rows
  data_<id>.csv      the factor columns A, B, D, E, the response y and the weight w (%.17g)
  statsmodels_<id>.csv  source (A*B style), df, F, p; and Error, df, scale (weighted SSE / df)
Run from the repository root:   /usr/bin/python3 tests/peers/wls_statsmodels.py
(statsmodels 0.13.5, numpy 1.24.2, patsy of Debian 12 — apt-get install python3-statsmodels —
produced the fixtures.)"""
import itertools
import os

import numpy as np
import pandas as pd
import statsmodels.formula.api as smf

OUT = os.path.join("tests", "fixtures", "wls")
os.makedirs(OUT, exist_ok=True)
rng = np.random.default_rng(20261223)
CASES = [
    dict(levels=[2, 2, 2, 2], model="2way", reps=1, drop=0),
    dict(levels=[2, 2, 2], model="2way", reps=3, drop=0),
    dict(levels=[3, 2], model="full", reps=3, drop=2),   # unbalanced: two runs removed
    dict(levels=[2, 2, 2, 2], model="2way", reps=3, drop=0),
]
NAMES = "ABDE"  # not C: patsy reserves C(...)


def rhs(names, model):
    terms = [f"C({n}, Sum)" for n in names]
    if model == "main":
        return " + ".join(terms)
    if model == "2way":
        return "(" + " + ".join(terms) + ")**2"
    return " * ".join(terms)


manifest = []
for case_id, case in enumerate(CASES, start=1):
    names = list(NAMES[: len(case["levels"])])
    cells = list(itertools.product(*[range(1, l + 1) for l in case["levels"]]))
    rows = [c for c in cells for _ in range(case["reps"])]
    if case["drop"]:
        rows = [r for i, r in enumerate(rows) if i not in (1, 7)]
    data = pd.DataFrame(rows, columns=names)
    se = np.exp(rng.normal(-1.0, 0.6, len(data)))           # per-run standard errors
    effects = {n: rng.normal(0, 0.3, l) for n, l in zip(names, case["levels"])}
    mean = 1.0 + sum(effects[n][data[n].to_numpy() - 1] for n in names)
    data["y"] = mean + se * rng.normal(size=len(data))
    data["w"] = 1.0 / se**2
    fit = smf.wls("y ~ " + rhs(names, case["model"]), data=data, weights=data["w"]).fit()
    slices = fit.model.data.design_info.term_name_slices
    out = []
    for term, sl in slices.items():
        if term == "Intercept":
            continue
        L = np.zeros((sl.stop - sl.start, len(fit.params)))
        L[:, sl] = np.eye(sl.stop - sl.start)
        test = fit.f_test(L)
        source = "*".join(part.split(",")[0].replace("C(", "") for part in term.split(":"))
        out.append((source, test.df_num, float(np.squeeze(test.fvalue)), float(np.squeeze(test.pvalue))))
    out.append(("Error", fit.df_resid, fit.scale, float("nan")))
    fmt = lambda x: "%.17g" % x
    data_out = data.copy()
    data_out[["y", "w"]] = data_out[["y", "w"]].apply(lambda col: col.map(fmt))
    data_out.to_csv(os.path.join(OUT, "data_%02d.csv" % case_id), index=False)
    pd.DataFrame([(s, fmt(d), fmt(f), fmt(p)) for s, d, f, p in out], columns=["source", "df", "F", "p"]).to_csv(
        os.path.join(OUT, "statsmodels_%02d.csv" % case_id), index=False)
    manifest.append((case_id, len(names), case["model"], len(data)))
pd.DataFrame(manifest, columns=["id", "factors", "model", "rows"]).to_csv(os.path.join(OUT, "cases.csv"), index=False)
