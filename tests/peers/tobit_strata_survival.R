# Peer for estimation/linear_model/heteroscedastic_censored_regression.h: left-censored normal
# linear models with one scale per stratum, fitted by R's
#   survival::survreg(Surv(y, y > limit, type = "left") ~ X - 1 + strata(s), dist = "gaussian")
# with the effect-coded (contr.sum) model matrix X. One scale per stratum is the log-linear scale
# model log σ_i = z_i'γ with z the saturated effect-coded design of the stratum factors (for one
# two-level factor: intercept and its effect column; for a product of two: intercept, both main
# effects and their interaction). Writes into tests/fixtures/tobit_strata/:
#   cases.csv          id, factors, model (main|2way), strata (the factors of the scale, A:B style), rows, censored
#   data_<id>.csv      the factor columns A..D, the response y (= limit when censored) and limit (%.17g)
#   fit_<id>.csv       quantity (loglik, beta1 … betaP in model.matrix order), value
#   sigma_<id>.csv     per run, survreg's scale of its stratum
# Run from the repository root:   Rscript tests/peers/tobit_strata_survival.R
# (R 4.2.2, survival 3.5-3 on Debian 12 — apt-get install r-cran-survival — produced the fixtures.)
suppressPackageStartupMessages(library(survival))
options(contrasts = c("contr.sum", "contr.poly"))
set.seed(20261224)
out <- file.path("tests", "fixtures", "tobit_strata")
dir.create(out, recursive = TRUE, showWarnings = FALSE)
letters4 <- c("A", "B", "C", "D")

# spread: the latent sd per level of the first stratum factor (then of the second, multiplied);
# shift: the latent mean added at each level of B (the thesis-like case puts B = 2 near the bound).
cases <- list(
  list(levels = c(2, 2, 2), model = "2way", reps = 3, strata = c("A"), scale = 1, sd = c(0.3, 1.2),
       sd2 = c(1, 1), shift = c(0.5, 0.5)),
  list(levels = c(2, 2, 2), model = "main", reps = 4, strata = c("A", "B"), scale = 1, sd = c(0.4, 1.0),
       sd2 = c(0.6, 1.5), shift = c(0, 0)),
  # thesis-like: values of scale 1e-4; at B = 1 far above the bound with a small spread, at B = 2
  # near the bound (30-70 % censored) with a 10x larger one.
  list(levels = c(2, 2, 2, 2), model = "2way", reps = 3, strata = c("B"), scale = 1e-4, sd = c(1, 1),
       sd2 = c(0.15, 1.5), shift = c(2.5, -0.2))
)
fmt <- function(x) sprintf("%.17g", x)
manifest <- data.frame()
for (id in seq_along(cases)) {
  cs <- cases[[id]]
  k <- length(cs$levels)
  grid <- expand.grid(lapply(cs$levels, function(l) factor(seq_len(l))))
  names(grid) <- letters4[1:k]
  d <- grid[rep(seq_len(nrow(grid)), each = cs$reps), , drop = FALSE]
  rhs <- switch(cs$model, main = paste(names(grid), collapse = " + "),
                "2way" = paste0("(", paste(names(grid), collapse = " + "), ")^2"))
  X <- model.matrix(as.formula(paste("~", rhs)), d)
  beta <- c(0.2, rnorm(ncol(X) - 1, sd = 0.25))
  a <- as.integer(d$A)
  b <- as.integer(d$B)
  sd <- cs$sd[a] * cs$sd2[b]
  latent <- cs$scale * (as.vector(X %*% beta) + cs$shift[b] + rnorm(nrow(X), sd = sd))
  limit <- rep(0, nrow(X))
  event <- latent > limit
  y <- ifelse(event, latent, limit)
  d$y <- y
  d$limit <- limit
  write.csv(data.frame(lapply(d, function(col) if (is.factor(col)) as.character(col) else fmt(col))),
            file.path(out, sprintf("data_%02d.csv", id)), row.names = FALSE, quote = FALSE)
  s <- interaction(d[, cs$strata, drop = FALSE], drop = TRUE)
  ctrl <- survreg.control(rel.tolerance = 1e-13, maxiter = 200)
  fit <- survreg(Surv(y, event, type = "left") ~ X - 1 + strata(s), dist = "gaussian", control = ctrl)
  rows <- data.frame(quantity = c("loglik", paste0("beta", seq_len(ncol(X)))),
                     value = fmt(c(fit$loglik[2], coef(fit))))
  write.csv(rows, file.path(out, sprintf("fit_%02d.csv", id)), row.names = FALSE, quote = FALSE)
  write.csv(data.frame(sigma = fmt(fit$scale[as.integer(s)])), file.path(out, sprintf("sigma_%02d.csv", id)),
            row.names = FALSE, quote = FALSE)
  manifest <- rbind(manifest, data.frame(id = id, factors = k, model = cs$model,
                                         strata = paste(cs$strata, collapse = ":"), rows = nrow(X),
                                         censored = sum(!event)))
}
write.csv(manifest, file.path(out, "cases.csv"), row.names = FALSE, quote = FALSE)
