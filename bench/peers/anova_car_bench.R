# Peer timing for bench/anova_bench.cc: car::Anova(type = 3) under contr.sum on the same data
# (tests/fixtures/anova/data_07.csv: the 2^4 design, 5 replicates, 80 runs), timed inside R
# (no start-up): lm() + Anova() per call, as a user would run it, for the 2-way and the
# main-effects model. Run from the repository root:   Rscript bench/peers/anova_car_bench.R
suppressPackageStartupMessages(library(car))
options(contrasts = c("contr.sum", "contr.poly"))
d <- read.csv(file.path("tests", "fixtures", "anova", "data_07.csv"))
for (f in c("A", "B", "C", "D")) d[[f]] <- factor(d[[f]])
time_per_call <- function(formula, reps) {
  invisible(Anova(lm(formula, data = d), type = 3))  # warm-up
  t <- system.time(for (i in seq_len(reps)) Anova(lm(formula, data = d), type = 3))[["elapsed"]]
  t / reps
}
two_way <- time_per_call(y ~ (A + B + C + D)^2, 300)
main <- time_per_call(y ~ A + B + C + D, 300)
cat(sprintf("car::Anova type 3, 2-way model, %d runs: %.3f ms per call\n", nrow(d), 1e3 * two_way))
cat(sprintf("car::Anova type 3, main effects, %d runs: %.3f ms per call\n", nrow(d), 1e3 * main))
