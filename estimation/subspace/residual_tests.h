// The residual tests of an identified model, as MATLAB's `resid` and Ljung (1999, System
// Identification, §16.6) apply them: are the one-step prediction errors white, and are they
// uncorrelated with past inputs? A model that passes both has captured the dynamics of the
// input channel and the colour of the noise.
//
//  - Whiteness, per output: the Ljung–Box statistic Q = T (T + 2) Σ_{k=1..h} r_k² / (T − k) of the
//    residual autocorrelations r_k, χ²(h) under whiteness (Ljung & Box 1978).
//  - Independence of past inputs, per output: the residual e_j(t) regressed on the lagged inputs
//    u(t − 1), …, u(t − h) (all inputs, centred): T' R² is χ²(rank) under independence — the
//    statistic N R̂ᵀ P⁻¹ R̂ of Ljung's eq. 16.59, which, unlike a band around each
//    cross-correlation, stays valid for coloured (here smooth) inputs. Lags start at 1: with
//    u = VO position = p + y, u(t) contains e(t) by construction, and correlation with future
//    inputs is feedback, not model error (MATLAB's `resid` says the same of negative lags).
//
//   ResidualTests rt = TestResiduals(e, u, 20);   // rt.ljung_box_p(j), rt.cross_p(j)
#pragma once

#include <Eigen/Core>

namespace vodoe::estimation {

struct ResidualTests {
  int lags = 0;                    // h of both tests
  Eigen::VectorXd ljung_box_q;     // per output
  Eigen::VectorXd ljung_box_p;     // P(χ²(h) > Q)
  Eigen::VectorXd cross_statistic; // per output: T' R² of the lagged-input regression
  Eigen::VectorXd cross_df;        // its degrees of freedom (the rank of the lagged inputs)
  Eigen::VectorXd cross_p;         // P(χ²(df) > T' R²)
};

// e: T × l residuals, u: T × m inputs (m may be 0: no cross test, cross_* NaN). Throws
// std::invalid_argument when T < 4 h or the sizes differ.
ResidualTests TestResiduals(const Eigen::MatrixXd& e, const Eigen::MatrixXd& u, int lags);

}  // namespace vodoe::estimation
