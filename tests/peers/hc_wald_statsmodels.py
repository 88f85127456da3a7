"""Peer for estimation/linear_model/hc_wald.h and wild_bootstrap_anova.h: the heteroscedasticity-
consistent (HC2, HC3) Wald statistic of every Type III term of an OLS fit of factorial data with
sum-to-zero coding, by statsmodels (OLS(...).fit(cov_type='HC2' | 'HC3'), wald_test(L,
use_f=False): the chi-square form (Rb)'(R V R')^-1 (Rb)), and the restricted fit the wild
restricted bootstrap starts from (the residuals and leverages of the model without the term), by
numpy (lstsq and the diagonal of the hat matrix). Writes into tests/fixtures/hc_wald/:
  cases.csv              id, factors, model (main|2way|full), rows
  data_<id>.csv          the factor columns A, B, D, E and the response y (%.17g)
  statsmodels_<id>.csv   source (A*B style), df, W_hc2, W_hc3
  restricted_<id>.csv    source, run (1-based), u (restricted residual), h (restricted leverage)
Run from the repository root:   /usr/bin/python3 tests/peers/hc_wald_statsmodels.py
(statsmodels 0.13.5, numpy 1.24.2, pandas 1.5.3, patsy of Debian 12 — apt-get install
python3-statsmodels — produced the fixtures.)"""
import itertools
import os

import numpy as np
import pandas as pd
import statsmodels.formula.api as smf

OUT = os.path.join("tests", "fixtures", "hc_wald")
os.makedirs(OUT, exist_ok=True)
rng = np.random.default_rng(20261224)
# spread: the error SD multiplies by this at the second level of the first factor (cells 10-20x apart,
# as the thesis' N along TAV); scale: the response's order of magnitude (the thesis' N are ~1e-4).
CASES = [
    dict(levels=[2, 2, 2, 2], model="2way", reps=1, drop=0, spread=20.0, scale=1e-4),  # thesis-like r = 1
    dict(levels=[2, 2, 2, 2], model="2way", reps=3, drop=0, spread=15.0, scale=1e-4),  # thesis-like r = 3
    dict(levels=[3, 2], model="full", reps=3, drop=2, spread=10.0, scale=1.0),         # 3 levels, unbalanced
    dict(levels=[2, 2, 2, 2], model="main", reps=1, drop=0, spread=20.0, scale=1.0),   # thesis r = 1, main effects
    dict(levels=[2, 2, 2], model="2way", reps=2, drop=0, spread=1.0, scale=1.0),       # homoscedastic
]
NAMES = "ABDE"  # not C: patsy reserves C(...)


def rhs(names, model):
    terms = [f"C({n}, Sum)" for n in names]
    if model == "main":
        return " + ".join(terms)
    if model == "2way":
        return "(" + " + ".join(terms) + ")**2"
    return " * ".join(terms)


def source_name(term):
    return "*".join(part.split(",")[0].replace("C(", "") for part in term.split(":"))


manifest = []
fmt = lambda x: "%.17g" % x
for case_id, case in enumerate(CASES, start=1):
    names = list(NAMES[: len(case["levels"])])
    cells = list(itertools.product(*[range(1, l + 1) for l in case["levels"]]))
    rows = [c for c in cells for _ in range(case["reps"])]
    if case["drop"]:
        rows = [r for i, r in enumerate(rows) if i not in (1, 7)]
    data = pd.DataFrame(rows, columns=names)
    sd = np.where(data[names[0]].to_numpy() == 2, case["spread"], 1.0)
    effects = {n: rng.normal(0, 0.5, l) for n, l in zip(names, case["levels"])}
    mean = 3.0 + sum(effects[n][data[n].to_numpy() - 1] for n in names)
    data["y"] = case["scale"] * (mean + sd * rng.normal(size=len(data)))
    formula = "y ~ " + rhs(names, case["model"])
    fits = {hc: smf.ols(formula, data=data).fit(cov_type=hc) for hc in ("HC2", "HC3")}
    slices = fits["HC2"].model.data.design_info.term_name_slices
    x = fits["HC2"].model.exog
    y = data["y"].to_numpy()
    out, restricted = [], []
    for term, sl in slices.items():
        if term == "Intercept":
            continue
        df = sl.stop - sl.start
        L = np.zeros((df, x.shape[1]))
        L[:, sl] = np.eye(df)
        w = {hc: float(np.squeeze(f.wald_test(L, use_f=False).statistic)) for hc, f in fits.items()}
        out.append((source_name(term), df, w["HC2"], w["HC3"]))
        keep = [j for j in range(x.shape[1]) if not (sl.start <= j < sl.stop)]
        xr = x[:, keep]
        beta, *_ = np.linalg.lstsq(xr, y, rcond=None)
        u = y - xr @ beta
        h = np.diag(xr @ np.linalg.pinv(xr.T @ xr) @ xr.T)
        restricted += [(source_name(term), i + 1, u[i], h[i]) for i in range(len(y))]
    data_out = data.copy()
    data_out["y"] = data_out["y"].map(fmt)
    data_out.to_csv(os.path.join(OUT, "data_%02d.csv" % case_id), index=False)
    pd.DataFrame([(s, d, fmt(a), fmt(b)) for s, d, a, b in out], columns=["source", "df", "W_hc2", "W_hc3"]).to_csv(
        os.path.join(OUT, "statsmodels_%02d.csv" % case_id), index=False)
    pd.DataFrame([(s, i, fmt(u), fmt(h)) for s, i, u, h in restricted], columns=["source", "run", "u", "h"]).to_csv(
        os.path.join(OUT, "restricted_%02d.csv" % case_id), index=False)
    manifest.append((case_id, len(names), case["model"], len(data)))
pd.DataFrame(manifest, columns=["id", "factors", "model", "rows"]).to_csv(os.path.join(OUT, "cases.csv"), index=False)
