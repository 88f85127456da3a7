// log Φ(u) and the inverse Mills ratio λ(u) = φ(u)/Φ(u) of the standard normal, accurate far into
// the lower tail: the censored runs' terms of the Tobit likelihoods (censored_regression.h,
// heteroscedastic_censored_regression.h) and their derivatives.
//
//   NormalLogCdfMills lp = NormalLogCdf(u);   // lp.log_cdf = log Φ(u), lp.mills = λ(u)
//
// Below u = −30, Φ(u) ≈ 5e-198 is close to underflow: the first terms of the asymptotic series
// Φ(u) ≈ φ(u)/(−u) (1 − 1/u² + 3/u⁴) (Abramowitz & Stegun 26.2.12) take over, whose error there is
// below 1e-8 relative.
#pragma once

namespace vodoe::estimation {

struct NormalLogCdfMills {
  double log_cdf = 0.0, mills = 0.0;
};

NormalLogCdfMills NormalLogCdf(double u);

}  // namespace vodoe::estimation
