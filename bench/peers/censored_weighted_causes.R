# Why the Tobit test and the fit_se weighted F test reject true nulls above alpha on the thesis'
# fitted N (README "Tests for responses at their bound", bench/RESULTS.md session 10), measured
# with peer tools on vodoe's flights: R survival::survreg (the censored-normal model) and metafor
# rma (random-effects meta-regression). Input: the runs table of a thesis run,
#   vodoe run thesis_r3.yaml --replicates 100 --out r3 --no-report --threads 2
#   vodoe export r3/results.h5 --table runs --out r3_runs.csv
# (thesis_r3.yaml = scenarios/thesis.yaml with design.replicates: 3 and flight.reuse: cell), then
#   Rscript bench/peers/censored_weighted_causes.R r3_runs.csv x PART   # axis x or y
# PART: cells | tobit | homoscedastic | metafor (one R process each: R 4.2.2 here aborted with
# "recursive gc invocation" when one process ran them all).
# Prints: per cell the share at the bound, the spread and the fit's SE / spread; the latent-centred
# Tobit LR rejection rate with one scale and with a scale per height x YF stratum; the same LR on
# homoscedastic censored normals with the thesis' censoring at r = 1 and 3; metafor's rate with
# fixed-effect, DL and REML weights (Knapp-Hartung F), cell-centred by the plain cell means.
suppressMessages({library(survival); library(metafor)})
args <- commandArgs(TRUE)
axis <- if (length(args) > 1) args[2] else "x"
part <- if (length(args) > 2) args[3] else "cells"
d <- read.csv(args[1], check.names = FALSE)
d$y <- d[[sprintf("noise/fit[%s][N]", axis)]] * 1e4   # survreg's optimiser wants O(1) values
d$se <- d[[sprintf("noise/se[%s][N]", axis)]] * 1e4
for (f in c("height", "tav", "yf", "light")) d[[f]] <- factor(d[[f]])
options(contrasts = c("contr.sum", "contr.poly"))
form <- ~ (height + tav + yf + light)^2
terms <- attr(terms(form), "term.labels")
alpha <- 0.05
# The log-likelihood of the left-censored normal model (NA when survreg fails).
loglik <- function(Xm, y, ev, strata_of) {
  f <- tryCatch(if (is.null(strata_of)) survreg(Surv(y, ev, type = "left") ~ Xm - 1, dist = "gaussian")
                else survreg(Surv(y, ev, type = "left") ~ Xm - 1 + strata(strata_of), dist = "gaussian"),
                error = function(e) NULL)
  if (is.null(f)) NA else f$loglik[2]
}

if (part == "cells") {
cat("== cells (N_", axis, ", all campaigns pooled)\n", sep = "")
cells <- do.call(rbind, lapply(split(d, d$design_point), function(s) {
  pos <- s$y > 0
  data.frame(cell = s$design_point[1], at_bound = mean(!pos), sd = sd(s$y) * 1e-4,
             se_over_sd = mean(s$se[pos], na.rm = TRUE) / sd(s$y[pos]))
}))
print(cells, digits = 3)
}

if (part == "tobit") {
cat("== Tobit LR (F scale), latent-centred campaigns, r = 3\n")
mu <- sapply(split(d, d$design_point), function(s)
  unname(coef(survreg(Surv(pmax(s$y, 0), s$y > 0, type = "left") ~ 1, dist = "gaussian"))[1]))
names(mu) <- names(split(d, d$design_point))
d$cens <- d$y <= 0
d$yc <- d$y - mu[as.character(d$design_point)]
d$yc[d$cens] <- -mu[as.character(d$design_point[d$cens])]
X <- model.matrix(form, d); assign <- attr(X, "assign")
lr_rates <- function(scale_by) {
  p <- c(); term <- c()
  for (k in unique(d$campaign)) {
    i <- d$campaign == k; n <- sum(i); dfe <- n - ncol(X)
    st <- if (scale_by) interaction(d$height[i], d$yf[i]) else NULL
    l1 <- loglik(X[i, ], d$yc[i], !d$cens[i], st)
    for (t in seq_along(terms)) {
      l0 <- loglik(X[i, assign != t, drop = FALSE], d$yc[i], !d$cens[i], st)
      p <- c(p, pf(expm1(2 * (l1 - l0) / n) * dfe, 1, dfe, lower.tail = FALSE)); term <- c(term, terms[t])
    }
  }
  ok <- is.finite(p)
  cat(sprintf("  %-28s rejected %.3f of %d tests (tav %.2f)\n", if (scale_by) "scale per height x YF:" else "one scale:",
              mean(p[ok] < alpha), sum(ok), mean(p[ok & term == "tav"] < alpha)))
}
lr_rates(FALSE); lr_rates(TRUE)
}

if (part == "homoscedastic") {
cat("== the same LR on homoscedastic censored normals, thesis-like censoring (70 % / 10 % of the cells)\n")
g <- expand.grid(height = factor(1:2), tav = factor(1:2), yf = factor(1:2), light = factor(1:2))
set.seed(1)
for (r in c(1, 3)) {
  s <- g[rep(1:16, each = r), ]; Xs <- model.matrix(form, s); xs_assign <- attr(Xs, "assign")
  m <- ifelse(s$tav == 2, -0.55, 1.3); rej <- 0; tot <- 0
  for (k in 1:300) {
    latent <- m + rnorm(nrow(s)); ev <- latent > 0
    yc <- pmax(latent, 0) - m; yc[!ev] <- -m[!ev]   # centred with the known latent means
    l1 <- loglik(Xs, yc, ev, NULL); if (is.na(l1)) next
    for (t in seq_along(terms)) {
      l0 <- loglik(Xs[, xs_assign != t, drop = FALSE], yc, ev, NULL); if (is.na(l0)) next
      n <- nrow(s); dfe <- n - ncol(Xs)
      rej <- rej + (pf(expm1(2 * (l1 - l0) / n) * dfe, 1, dfe, lower.tail = FALSE) < alpha); tot <- tot + 1
    }
  }
  cat(sprintf("  r = %d: rejected %.3f of %d tests\n", r, rej / tot, tot))
}
}

if (part == "metafor") {
cat("== metafor rma, test = knha, cell-centred by the plain cell means (vodoe's FitSeWeights SE rule)\n")
cm <- tapply(d$y, d$design_point, mean); d$ym <- d$y - as.numeric(cm[as.character(d$design_point)])
for (r in c(1, 3)) {
  rej <- c(FE = 0, DL = 0, REML = 0); tot <- rej; tau2 <- c()
  for (k in unique(d$campaign)) {
    s <- d[d$campaign == k & d$replicate < r, ]
    se <- s$se; ok <- is.finite(se) & se > 0; se[!ok] <- max(se[ok]); s$sei <- se
    for (m in names(rej)) {
      f <- tryCatch(rma(ym, sei = sei, mods = form, data = s, method = m, test = "knha"), error = function(e) NULL)
      if (is.null(f)) next
      if (m == "REML") tau2 <- c(tau2, f$tau2)
      for (t in seq_along(terms)) {
        b <- which(rownames(f$beta) == paste0(gsub(":", "1:", terms[t]), "1"))
        rej[m] <- rej[m] + (anova(f, btt = b)$QMp < alpha); tot[m] <- tot[m] + 1
      }
    }
  }
  cat(sprintf("  r = %d: FE %.3f, DL %.3f, REML %.3f of %d tests; REML tau2 > 0 in %d of %d campaigns\n", r,
              rej["FE"] / tot["FE"], rej["DL"] / tot["DL"], rej["REML"] / tot["REML"], tot["FE"], sum(tau2 > 1e-12),
              length(tau2)))
}
}
