# Peer for vodoe's regression and diagnostics: R's lm (coefficients, SEs, t, p, confint,
# predict with confidence and prediction intervals) on a random thesis-like data set
# y = a + b*x1 + c*x2 + d*x3 (16 runs), and shapiro.test (Royston's algorithm) on samples of
# several sizes. Writes tests/fixtures/regression/{data,lm,predict,shapiro}.csv.
# Run from the repository root:   Rscript tests/peers/regression_r.R   (R 4.2.2, Debian 12)
set.seed(4713)
out <- file.path("tests", "fixtures", "regression")
dir.create(out, recursive = TRUE, showWarnings = FALSE)
fmt <- function(x) sprintf("%.17g", x)
n <- 16
d <- data.frame(x1 = rep(c(1, 2), 8), x2 = runif(n, 0.1, 0.5), x3 = round(runif(n, 100, 800)))
d$y <- 0.3 + 0.05 * d$x1 - 0.4 * d$x2 + 2e-4 * d$x3 + rnorm(n, sd = 0.03)
write.csv(data.frame(x1 = fmt(d$x1), x2 = fmt(d$x2), x3 = fmt(d$x3), y = fmt(d$y)),
          file.path(out, "data.csv"), row.names = FALSE, quote = FALSE)
fit <- lm(y ~ x1 + x2 + x3, data = d)
s <- summary(fit)
co <- s$coefficients
ci <- confint(fit, level = 0.95)
write.csv(data.frame(name = rownames(co), estimate = fmt(co[, 1]), se = fmt(co[, 2]), t = fmt(co[, 3]),
                     p = fmt(co[, 4]), ci_low = fmt(ci[, 1]), ci_high = fmt(ci[, 2])),
          file.path(out, "lm.csv"), row.names = FALSE, quote = FALSE)
f <- s$fstatistic
write.csv(data.frame(sigma = fmt(s$sigma), r2 = fmt(s$r.squared), adj_r2 = fmt(s$adj.r.squared),
                     F = fmt(f[1]), p = fmt(pf(f[1], f[2], f[3], lower.tail = FALSE))),
          file.path(out, "lm_summary.csv"), row.names = FALSE, quote = FALSE)
new <- data.frame(x1 = c(1.5, 2.5), x2 = c(0.3, 0.05), x3 = c(450, 900))
pc <- predict(fit, new, interval = "confidence", se.fit = TRUE)
pp <- predict(fit, new, interval = "prediction")
write.csv(data.frame(x1 = fmt(new$x1), x2 = fmt(new$x2), x3 = fmt(new$x3), fit = fmt(pc$fit[, 1]),
                     se_fit = fmt(pc$se.fit), conf_low = fmt(pc$fit[, 2]), conf_high = fmt(pc$fit[, 3]),
                     pred_low = fmt(pp[, 2]), pred_high = fmt(pp[, 3])),
          file.path(out, "predict.csv"), row.names = FALSE, quote = FALSE)
# Shapiro-Wilk on samples of sizes covering the small-n (3, 4-11) and large-n branches.
rows <- NULL
k <- 0
for (m in c(3, 5, 8, 11, 12, 16, 25, 80, 400)) {
  for (shape in c("normal", "exponential")) {
    k <- k + 1
    x <- if (shape == "normal") rnorm(m, 2, 3) else rexp(m)
    st <- shapiro.test(x)
    rows <- rbind(rows, data.frame(sample = k, n = m, W = fmt(st$statistic), p = fmt(st$p.value),
                                   values = paste(fmt(x), collapse = " ")))
  }
}
write.csv(rows, file.path(out, "shapiro.csv"), row.names = FALSE, quote = FALSE)
cat("wrote regression fixtures to", out, "\n")
