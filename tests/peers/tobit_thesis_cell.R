# R survival::survreg's censored-normal fit of one cell of the thesis' fitted N_y (300 values, 148
# at the bound 0; tests/fixtures/tobit/thesis_n_y_cell_2.csv, written from `vodoe export --table runs`
# of `vodoe run` of the thesis at r = 3, flight.reuse: cell, 100 campaigns, design point 2). survreg
# is fitted on y * 1e4 (its optimiser's scale) and the answer mapped back: mean and scale divided
# by 1e4, loglik + n_uncensored · log(1e4) (each uncensored density carries 1/σ).
# (R 4.2.2, survival 3.5-3 on Debian 12.)
#   Rscript tests/peers/tobit_thesis_cell.R
# writes tests/fixtures/tobit/survreg_thesis_n_y_cell_2.csv; read by tests/estimation/censored_regression_test.cc.
suppressMessages(library(survival))
d <- read.csv("tests/fixtures/tobit/thesis_n_y_cell_2.csv")
s <- 1e4
f <- survreg(Surv(pmax(d$y * s, 0), d$y > 0, type = "left") ~ 1, dist = "gaussian",
             control = survreg.control(rel.tolerance = 1e-13, maxiter = 100))
out <- data.frame(mean = unname(coef(f)[1]) / s, scale = f$scale / s,
                  loglik = f$loglik[2] + sum(d$y > 0) * log(s))
write.csv(format(out, digits = 17), "tests/fixtures/tobit/survreg_thesis_n_y_cell_2.csv", row.names = FALSE, quote = FALSE)
