"""Peer for estimation/linear_model/permutation_anova.h: the exact permutation p-value of a
one-way ANOVA's F statistic, every distinct assignment of the values to the groups enumerated by
scipy.stats.permutation_test (permutation_type='independent', n_resamples=inf, alternative
'greater'). With one term, the Freedman–Lane reduced model is the intercept alone, so its test is
this classical exact randomisation test when given every permutation but the identity.
Writes tests/fixtures/permutation/oneway.csv: case, group, y (%.17g), then exact_<case>.csv: F, p.
Run from the repository root:   /usr/bin/python3 tests/peers/permutation_scipy.py
(scipy 1.10.1, numpy 1.24.2 of Debian 12 produced the fixtures.)"""
import os

import numpy as np
from scipy import stats

OUT = os.path.join("tests", "fixtures", "permutation")
os.makedirs(OUT, exist_ok=True)
rng = np.random.default_rng(20261223)
CASES = {1: [4, 4], 2: [3, 3, 3], 3: [4, 4]}
rows = []
for case, sizes in CASES.items():
    shift = {1: 0.9, 2: 0.7, 3: 0.0}[case]
    # Skewed, heavy-tailed values (a lognormal): where the F distribution's tail is not exact.
    groups = [np.exp(rng.normal(shift * g, 1.0, n)) for g, n in enumerate(sizes)]
    for g, values in enumerate(groups):
        rows += [(case, g + 1, "%.17g" % v) for v in values]
    statistic = lambda *samples: stats.f_oneway(*samples).statistic
    res = stats.permutation_test(groups, statistic, permutation_type="independent", n_resamples=np.inf,
                                 alternative="greater")
    with open(os.path.join(OUT, "exact_%d.csv" % case), "w") as f:
        f.write("F,p\n%.17g,%.17g\n" % (res.statistic, res.pvalue))
with open(os.path.join(OUT, "oneway.csv"), "w") as f:
    f.write("case,group,y\n")
    for r in rows:
        f.write("%d,%d,%s\n" % r)
