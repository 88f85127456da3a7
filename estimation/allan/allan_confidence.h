// Confidence intervals of an Allan-variance estimate: the chi-squared distribution with the
// equivalent degrees of freedom (EDF) of the estimator at each τ for the dominant power-law
// noise there, the method of Stable32 and NIST SP 1065 §5.3.
//
//   EDF      C. A. Greenhall and W. J. Riley, "Uncertainty of stability variances based on
//            finite differences", Proc. 35th PTTI (2003): the exact EDF of a quadratic
//            estimator of a power-law noise, eq. 7–13 and Tables 1–3 of that paper (the
//            algorithm Stable32 1.60 uses; it reproduces Stable32's Min/Max Sigma).
//   noise    W. J. Riley and C. A. Greenhall, "Power law noise identification using the lag 1
//            autocorrelation", Proc. 18th EFTF (2004): the m-averaged series is differenced
//            until δ = r₁/(1 + r₁) < 0.25; α = −2(round(δ·2)/2 + d). Needs ≥ 30 averaged points;
//            at longer τ the exponent of the last τ that had them is kept.
//   interval σ²·edf/χ²_{1−p/2}(edf) ≤ σ²_true ≤ σ²·edf/χ²_{p/2}(edf), NIST SP 1065 eq. 45,
//            with Boost.Math's chi-squared quantiles.
//
// α is the exponent of the (rate) PSD S(f) ∝ f^α: 0 white (N, eq. 2.7), −1 flicker (bias
// instability B, eq. 2.12), −2 random walk (K, eq. 2.9), +1 / +2 flicker / white noise of the
// integral (not expected in VO errors). The rate ramp (f^−3, eq. 2.18) is outside the EDF
// theory (α + 2d > 1 fails) and is counted as −2.
//
//   AllanIntervals ci = ComputeConfidenceIntervals(y, r);   // 68.27 % by default
//   // ci.adev_low[i] ≤ r.adev[i] ≤ ci.adev_high[i]
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "estimation/allan/allan_variance.h"

namespace vodoe::estimation {

// Greenhall–Riley EDF of a variance based on d-th differences (d = 1, 2, 3; d = 2 for Allan),
// averaging factor m, `phase_points` phase samples (N + 1 for N rate samples), for noise
// exponent α (requires α + 2d > 1). Throws std::invalid_argument outside that domain.
double GreenhallEdf(int alpha, int d, std::int64_t m, std::int64_t phase_points, bool overlapping,
                    bool modified);

// The EDF of an Allan estimator on `length` rate samples at averaging factor m.
double AllanEdf(AllanEstimator estimator, int alpha, std::int64_t m, std::int64_t length);

// The dominant noise exponent of `samples` averaged over clusters of m, by the lag-1
// autocorrelation (see the header); returns false (alpha untouched) when fewer than 30
// averaged points remain. A linear trend of the averages is removed first. This is the direct
// definition (the m-averages formed from the samples, O(N) per m); `delta`, when given, receives
// the δ = r₁/(1 + r₁) of the last difference taken.
bool IdentifyNoiseExponent(const Eigen::Ref<const Eigen::VectorXd>& samples, std::int64_t m, int& alpha,
                           double* delta = nullptr);

// The same identification at many averaging factors from one cumulative sum of the series:
// the m-average i is (S_{(i+1)m} − S_{im})/m, so one O(N) pass builds S and each m then costs
// O(N/m) — O(N) in total for the octave grid (Σ N/2^k < 2N) instead of O(N) per τ. S is formed
// from the mean-removed samples (the identification does not depend on an offset) and the
// averages are scaled to unit maximum before the lag-1 sums (r₁ does not depend on the scale),
// so that samples up to ±1.8e308 do not overflow. Agrees with IdentifyNoiseExponent to rounding
// (tested: equal α, δ to 1e-9).
class LagOneNoiseIdentifier {
 public:
  explicit LagOneNoiseIdentifier(const Eigen::Ref<const Eigen::VectorXd>& samples);
  // As IdentifyNoiseExponent(samples, m, alpha, delta). Not const: the m-averages are formed
  // in one scratch buffer kept across calls (an identifier serves one thread).
  bool Identify(std::int64_t m, int& alpha, double* delta = nullptr);

 private:
  Eigen::VectorXd sum_;      // S_0 = 0, S_{k+1} = S_k + (y_k − ȳ)·scale
  Eigen::VectorXd scratch_;  // the m-averages of the current Identify
};

// The interval on a variance with `edf` degrees of freedom at two-sided `confidence`.
struct VarianceInterval {
  double low = 0.0;
  double high = 0.0;
};
VarianceInterval ChiSquaredInterval(double variance, double edf, double confidence);

struct AllanConfidenceOptions {
  // Two-sided confidence level; the default erf(1/√2) = 0.6827 is "one sigma" (Stable32's 0.683).
  double confidence = 0.682689492137085897;
  // When set (one of +2 … −2) this exponent is used at every τ instead of the lag-1 estimate;
  // the simulated series of the tests know their noise, real data does not.
  bool fixed_alpha = false;
  int alpha = 0;
};

struct AllanIntervals {
  std::vector<int> alpha;     // noise exponent used at each τ
  std::vector<double> edf;    // equivalent degrees of freedom
  std::vector<double> avar_low, avar_high;
  std::vector<double> adev_low, adev_high;
};

// Intervals for each τ of `result`, computed on the same `samples`. Throws std::invalid_argument
// when the options are out of range (confidence not in (0, 1), α outside +2 … −2).
AllanIntervals ComputeConfidenceIntervals(const Eigen::Ref<const Eigen::VectorXd>& samples,
                                          const AllanResult& result,
                                          const AllanConfidenceOptions& options = {});

}  // namespace vodoe::estimation
