// The known limit of a campaign test chosen by analysis.anova (test, weights) on fitted noise
// terms: one line that `vodoe run`, `vodoe power`, `vodoe plan` and `vodoe sweep` print as a warning
// before they start, so that a test measured to reject true nulls above α on the thesis is never
// used silently. The figures are those of README.md "Tests for responses at their bound" and
// bench/RESULTS.md (sessions 10 and 11, bench/peers/censored_weighted_causes.R): on cell-centred thesis
// data every null hypothesis holds, so a rate above α there is the test's, not the estimator's.
//
//   if (std::string w = AnovaTestCaveat(scenario.analysis.anova); !w.empty()) std::cerr << "warning: " << w << "\n";
//
// Which configurations warn, and why not f, permutation or tobit with its defaults: the least-squares
// F test and the Freedman–Lane test hold α on the same data (0.02–0.09), and so does tobit with its
// scale model and parametric bootstrap (bench/RESULTS.md "Session 11"); the others each assume a
// variance structure or a reference distribution that the fitted N and K do not have —
//   tobit, scale: common (any bootstrap)   one latent normal spread σ in every cell, while the cells
//           of the thesis' N_x differ in spread by up to 20× (the cells near the bound spread most):
//           the common-σ maximum likelihood misplaces the latent means of the censored cells, and
//           the likelihood ratio finds differences that are not there (0.24 on N_x at r = 3; a
//           bootstrap of that same wrong model does not repair it: 0.22);
//   tobit, a scale model, bootstrap: 0   the F scale counts the mean model's error df only, not the
//           scale model's coefficients: liberal (0.07–0.08 with scale: main at r = 3);
//   wild    the wild restricted bootstrap of the HC Wald statistic: its bootstrap errors f(ũ_i)v*_i carry
//           only the residual df of the model without the term, and with few (5 for the 2-way model at
//           r = 1) its W* lacks the tail of W: liberal even on normal errors (0.09 where F is exact,
//           tests/estimation/wild_bootstrap_anova_test.cc), 0.10–0.12 on the thesis at r = 1; the
//           warning names that limit whatever r is (the caveat sees the analysis, not the design);
//   fit_se  weights 1/SE² of the Allan fit, whose SE of N near its bound (the delta method of
//           N = √N², se(N²)/2N) overstates the flight-to-flight spread up to 5×, unevenly across
//           cells; random-effects weights 1/(τ² + SE²) do not help, τ̂² is 0 (metafor DL and REML).
#pragma once

#include <string>

#include "doe/analysis_spec.h"

namespace vodoe::doe {

// The warning for `spec` (without a "warning: " prefix), or empty when the test has no known limit.
std::string AnovaTestCaveat(const AnalysisSpec::Anova& spec);

}  // namespace vodoe::doe
