# Peer for estimation/linear_model/censored_regression.h: left-censored normal linear models of
# factorial data fitted by R's survival::survreg(Surv(y, y > limit, type = "left") ~ X - 1,
# dist = "gaussian") with the effect-coded (contr.sum) model matrix, and the Type III reduced
# models (the columns of one term dropped). Writes into tests/fixtures/tobit/:
#   cases.csv          id, factors, model (main|2way|full), rows, censored
#   data_<id>.csv      the factor columns A..D, the response y (= limit when censored) and limit (%.17g)
#   survreg_<id>.csv   dropped (full | the term, A*B style), loglik, scale, df
#   lp_<id>.csv        the full model's linear predictor x_i' beta, one per run
# Run from the repository root:   Rscript tests/peers/tobit_survival.R
# (R 4.2.2, survival 3.5-3 on Debian 12 — apt-get install r-cran-survival — produced the fixtures.)
suppressPackageStartupMessages(library(survival))
options(contrasts = c("contr.sum", "contr.poly"))
set.seed(20261223)
out <- file.path("tests", "fixtures", "tobit")
dir.create(out, recursive = TRUE, showWarnings = FALSE)
letters4 <- c("A", "B", "C", "D")

cases <- list(
  list(levels = c(2, 2, 2), model = "2way", reps = 3, limit = "zero"),
  list(levels = c(2, 2, 2, 2), model = "main", reps = 1, limit = "zero"),
  list(levels = c(3, 2), model = "full", reps = 4, limit = "varying"),
  list(levels = c(2, 2, 2, 2), model = "2way", reps = 3, limit = "zero")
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
                "2way" = paste0("(", paste(names(grid), collapse = " + "), ")^2"),
                full = paste(names(grid), collapse = " * "))
  X <- model.matrix(as.formula(paste("~", rhs)), d)
  beta <- c(0.2, rnorm(ncol(X) - 1, sd = 0.35))
  latent <- as.vector(X %*% beta) + rnorm(nrow(X), sd = 0.5)
  limit <- if (cs$limit == "zero") rep(0, nrow(X)) else round(runif(nrow(X), -0.4, 0.2), 3)
  event <- latent > limit
  y <- ifelse(event, latent, limit)
  d$y <- y
  d$limit <- limit
  write.csv(data.frame(lapply(d, function(col) if (is.factor(col)) as.character(col) else fmt(col))),
            file.path(out, sprintf("data_%02d.csv", id)), row.names = FALSE, quote = FALSE)
  ctrl <- survreg.control(rel.tolerance = 1e-13, maxiter = 200)
  fitx <- function(M) survreg(Surv(y, event, type = "left") ~ M - 1, dist = "gaussian", control = ctrl)
  full <- fitx(X)
  labels <- attr(terms(as.formula(paste("~", rhs))), "term.labels")
  assign <- attr(X, "assign")
  rows <- data.frame(dropped = "full", loglik = fmt(full$loglik[2]), scale = fmt(full$scale), df = ncol(X))
  for (t in seq_along(labels)) {
    reduced <- fitx(X[, assign != t, drop = FALSE])
    rows <- rbind(rows, data.frame(dropped = gsub(":", "*", labels[t]), loglik = fmt(reduced$loglik[2]),
                                   scale = fmt(reduced$scale), df = sum(assign != t)))
  }
  write.csv(rows, file.path(out, sprintf("survreg_%02d.csv", id)), row.names = FALSE, quote = FALSE)
  write.csv(data.frame(lp = fmt(as.vector(X %*% coef(full)))), file.path(out, sprintf("lp_%02d.csv", id)),
            row.names = FALSE, quote = FALSE)
  manifest <- rbind(manifest, data.frame(id = id, factors = k, model = cs$model, rows = nrow(X),
                                         censored = sum(!event)))
}
write.csv(manifest, file.path(out, "cases.csv"), row.names = FALSE, quote = FALSE)
