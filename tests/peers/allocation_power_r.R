# Peer for the analytic power of general factorials (doe/allocation_power.h) on equal variances:
# unbalanced 3x2 and 3x2x2 designs with fixed cell means, the noncentrality of each Type III term
# from car::Anova (contr.sum) of the cell means replicated over the runs, λ_t = SS_t / σ², and the
# power of the F test from R's own noncentral F, pf(qf(1 − α, df_t, df_E), df_t, df_E, ncp = λ_t,
# lower.tail = FALSE). The full model fits any cell means, so there is no lack of fit; a small
# orthogonal residual (zero in every cell mean) is added so that car::Anova has an error term; it
# changes no Type III sum of squares of the terms.
# Writes tests/fixtures/allocation_power/r_noncentral_f.csv:
#   case, levels (e.g. 3x2), counts (cell order, first factor fastest), means, sigma2, term, df, error_df, lambda, power
# Run from the repository root:   Rscript tests/peers/allocation_power_r.R
# (R 4.2.2, car 3.1.1 on Debian 12 produced the committed fixture.)
suppressPackageStartupMessages(library(car))
options(contrasts = c("contr.sum", "contr.poly"))
alpha <- 0.05
cases <- list(
  list(levels = c(3, 2), counts = c(2, 3, 5, 4, 2, 3), means = c(1.0, 1.6, 0.7, 1.2, 2.1, 0.9), sigma2 = 0.4),
  list(levels = c(3, 2), counts = c(4, 2, 2, 2, 6, 3), means = c(0.5, 0.5, 1.4, 0.5, 0.5, 0.5), sigma2 = 0.25),
  list(levels = c(3, 2, 2), counts = c(2, 3, 2, 4, 2, 2, 3, 2, 5, 2, 2, 3),
       means = c(1.0, 1.3, 0.6, 1.8, 1.1, 1.4, 0.9, 2.2, 1.0, 1.5, 0.8, 1.7), sigma2 = 0.3)
)
fmt <- function(x) sprintf("%.17g", x)
rows <- c("case,levels,counts,means,sigma2,term,df,error_df,lambda,power")
for (id in seq_along(cases)) {
  cs <- cases[[id]]
  k <- length(cs$levels)
  grid <- expand.grid(lapply(cs$levels, function(l) factor(seq_len(l))))
  colnames(grid) <- LETTERS[1:k]
  runs <- grid[rep(seq_len(nrow(grid)), cs$counts), , drop = FALSE]
  mu <- rep(cs$means, cs$counts)
  # A residual with mean zero in every cell: the SS of the terms do not see it.
  cell <- rep(seq_len(nrow(grid)), cs$counts)
  e <- ave(seq_along(mu) %% 3 - 1, cell, FUN = function(v) v - mean(v)) * 1e-3
  runs$y <- mu + e
  f <- as.formula(paste("y ~", paste(LETTERS[1:k], collapse = " * ")))
  fit <- lm(f, data = runs)
  a <- Anova(fit, type = 3)
  df_e <- fit$df.residual
  for (term in rownames(a)) {
    if (term %in% c("(Intercept)", "Residuals")) next
    ss <- a[term, "Sum Sq"]
    df <- a[term, "Df"]
    lambda <- ss / cs$sigma2
    power <- pf(qf(1 - alpha, df, df_e), df, df_e, ncp = lambda, lower.tail = FALSE)
    rows <- c(rows, paste(id, paste(cs$levels, collapse = "x"), paste(cs$counts, collapse = " "),
                          paste(fmt(cs$means), collapse = " "), fmt(cs$sigma2), gsub(":", "*", term), df, df_e,
                          fmt(lambda), fmt(power), sep = ","))
  }
}
writeLines(rows, file.path("tests", "fixtures", "allocation_power", "r_noncentral_f.csv"))
