# Peer for the vodoe ANOVA engine: random balanced and unbalanced factorial designs with 2-5
# factors of 2-4 levels, analysed by R's car::Anova (type 3 under contr.sum; also type 2) and
# stats::anova (type 1, sequential). Writes into tests/fixtures/anova/:
#   cases.csv               id, factors, model (main|2way|full), balanced, rows
#   data_<id>.csv           the factor columns A..E and the response y (%.17g)
#   car_<id>.csv            sstype, source, ss, df, F, p   (sources named A, A*B, ...; Error)
#   data_cov.csv, car_cov.csv  a design with a numeric covariate X (y ~ A + B + X + A:B + A:X)
# Run from the repository root:   Rscript tests/peers/anova_car.R
# (R 4.2.2, car 3.1.1 on Debian 12 produced the committed fixtures.)
suppressPackageStartupMessages(library(car))
options(contrasts = c("contr.sum", "contr.poly"))
set.seed(20261213)
out <- file.path("tests", "fixtures", "anova")
dir.create(out, recursive = TRUE, showWarnings = FALSE)
letters5 <- c("A", "B", "C", "D", "E")

cases <- list(
  list(levels = c(3, 4), model = "full", balanced = TRUE, reps = 2),
  list(levels = c(2, 3), model = "full", balanced = FALSE, reps = 1),
  list(levels = c(2, 3, 4), model = "full", balanced = FALSE, reps = 1),
  list(levels = c(3, 2, 2), model = "2way", balanced = TRUE, reps = 2),
  list(levels = c(4, 3, 2), model = "2way", balanced = FALSE, reps = 1),
  list(levels = c(2, 2, 2, 2), model = "2way", balanced = TRUE, reps = 1),
  list(levels = c(2, 2, 2, 2), model = "2way", balanced = TRUE, reps = 5),
  list(levels = c(2, 2, 3, 2), model = "2way", balanced = FALSE, reps = 1),
  list(levels = c(3, 4, 2, 3), model = "main", balanced = FALSE, reps = 1),
  list(levels = c(2, 3, 2, 4, 2), model = "2way", balanced = FALSE, reps = 1),
  list(levels = c(3, 2, 2, 2, 3), model = "main", balanced = TRUE, reps = 1),
  list(levels = c(2, 2, 2, 2, 2), model = "full", balanced = TRUE, reps = 2)
)

fmt <- function(x) sprintf("%.17g", x)
summary_rows <- list()
for (id in seq_along(cases)) {
  cs <- cases[[id]]
  k <- length(cs$levels)
  names <- letters5[1:k]
  grid <- expand.grid(lapply(cs$levels, function(l) seq_len(l)))
  colnames(grid) <- names
  d <- grid[rep(seq_len(nrow(grid)), cs$reps), , drop = FALSE]
  if (!cs$balanced) {
    if (cs$model != "full") {
      # drop about 15% of the cells' runs, keep every two-factor cell non-empty
      repeat {
        keep <- runif(nrow(d)) > 0.15
        ok <- TRUE
        for (i in 1:k) for (j in 1:k) if (i < j) {
          ok <- ok && all(table(d[keep, i], d[keep, j]) > 0)
        }
        if (ok) break
      }
      d <- d[keep, , drop = FALSE]
    }
    extra <- d[sample(nrow(d), ceiling(0.6 * nrow(d)), replace = TRUE), , drop = FALSE]
    d <- rbind(d, extra)
  }
  d <- d[sample(nrow(d)), , drop = FALSE]
  # response: random main effects and interactions plus noise
  y <- 10 + rnorm(nrow(d))
  for (i in 1:k) y <- y + rnorm(cs$levels[i], sd = 0.7)[d[[i]]]
  if (k >= 2) y <- y + 0.5 * rnorm(cs$levels[1] * cs$levels[2])[(d[[1]] - 1) * cs$levels[2] + d[[2]]]
  # factor A is written as text labels (qualitative), the others as numbers
  csv <- d
  csv$A <- paste0("lv", d$A)
  csv$y <- fmt(y)
  write.csv(csv, file.path(out, sprintf("data_%02d.csv", id)), row.names = FALSE, quote = FALSE)

  fd <- as.data.frame(lapply(d, factor))
  fd$y <- y
  rhs <- switch(cs$model,
                main = paste(names, collapse = " + "),
                "2way" = paste0("(", paste(names, collapse = " + "), ")^2"),
                full = paste(names, collapse = " * "))
  fit <- lm(as.formula(paste("y ~", rhs)), data = fd)
  rows <- NULL
  add <- function(type, tab) {
    src <- rownames(tab)
    keep <- src != "(Intercept)"
    src <- gsub(":", "*", src[keep])
    src[src == "Residuals"] <- "Error"
    ss <- tab[keep, grep("Sum Sq", colnames(tab))]
    df <- tab[keep, "Df"]
    f <- tab[keep, grep("F value", colnames(tab))]
    p <- tab[keep, grep("Pr\\(>F\\)", colnames(tab))]
    data.frame(sstype = type, source = src, ss = fmt(ss), df = df, F = fmt(f), p = fmt(p))
  }
  rows <- rbind(add(3, Anova(fit, type = 3)), add(2, Anova(fit, type = 2)), add(1, anova(fit)))
  write.csv(rows, file.path(out, sprintf("car_%02d.csv", id)), row.names = FALSE, quote = FALSE)
  summary_rows[[id]] <- data.frame(id = id, factors = k, levels = paste(cs$levels, collapse = "x"),
                                   model = cs$model, balanced = as.integer(cs$balanced), rows = nrow(d))
}
write.csv(do.call(rbind, summary_rows), file.path(out, "cases.csv"), row.names = FALSE, quote = FALSE)
cat("wrote", length(cases), "cases to", out, "\n")

# A design with a numeric covariate X (natural units, not centred) next to two factors, model
# y ~ A + B + X + A:B + A:X, unbalanced: data_cov.csv and car_cov.csv (types 3, 2 and 1).
nc <- 60
dc <- data.frame(A = sample(c("lo", "mid", "hi"), nc, replace = TRUE), B = sample(1:2, nc, replace = TRUE),
                 X = round(runif(nc, 100, 800), 1))
dc$y <- 2 + c(lo = 0, mid = 0.5, hi = 1.2)[dc$A] + 0.3 * dc$B + 0.002 * dc$X +
        0.001 * dc$X * (dc$A == "hi") + rnorm(nc, sd = 0.4)
write.csv(data.frame(A = dc$A, B = dc$B, X = fmt(dc$X), y = fmt(dc$y)), file.path(out, "data_cov.csv"),
          row.names = FALSE, quote = FALSE)
fc <- data.frame(A = factor(dc$A), B = factor(dc$B), X = dc$X, y = dc$y)
fitc <- lm(y ~ A + B + X + A:B + A:X, data = fc)
write.csv(rbind(add(3, Anova(fitc, type = 3)), add(2, Anova(fitc, type = 2)), add(1, anova(fitc))),
          file.path(out, "car_cov.csv"), row.names = FALSE, quote = FALSE)
cat("wrote the covariate case\n")
