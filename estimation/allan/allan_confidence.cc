#include "estimation/allan/allan_confidence.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <Eigen/QR>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/special_functions/binomial.hpp>

#include "estimation/huge_pages.h"

namespace vodoe::estimation {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// Greenhall–Riley: the basic sum is evaluated directly up to this many terms (J_max).
constexpr double kJMax = 100.0;
// Riley–Greenhall lag-1 identification: minimum number of averaged points, stopping rule.
constexpr std::int64_t kMinIdentificationPoints = 30;
constexpr double kDeltaThreshold = 0.25;
constexpr int kMaxDifferences = 2;  // Allan variance: d = 2

// Greenhall–Riley eq. 7: the generalised autocovariance kernel sw(t) of the noise exponent.
double Sw(double t, int alpha) {
  const double a = std::abs(t);
  switch (alpha) {
    case 2: return -a;
    case 1: return t == 0.0 ? 0.0 : t * t * std::log(a);
    case 0: return a * a * a;
    case -1: return t == 0.0 ? 0.0 : std::pow(t, 4) * std::log(a);
    case -2: return std::pow(a, 5);
    case -3: return t == 0.0 ? 0.0 : std::pow(t, 6) * std::log(a);
    case -4: return std::pow(a, 7);
    default: break;
  }
  throw std::invalid_argument("The noise exponent alpha = " + std::to_string(alpha) +
                              " is outside +2 … -4, the range of the Greenhall–Riley EDF.");
}

// eq. 8: the kernel after the phase averaging filter of length 1/F (F = ∞: no averaging).
double Sx(double t, double f, int alpha) {
  if (std::isinf(f)) return Sw(t, alpha + 2);
  return f * f * (2.0 * Sw(t, alpha) - Sw(t - 1.0 / f, alpha) - Sw(t + 1.0 / f, alpha));
}

// eq. 9: after the d-th difference (binomial weights).
double Sz(double t, double f, int alpha, int d) {
  double s = 0.0;
  for (int k = -d; k <= d; ++k) {
    const double sign = ((k + d) % 2 == 0) ? 1.0 : -1.0;
    s += sign * boost::math::binomial_coefficient<double>(static_cast<unsigned>(2 * d), static_cast<unsigned>(d + k)) *
         Sx(t + k, f, alpha);
  }
  return (d % 2 == 0) ? s : -s;
}

// eq. 10: the basic sum.
double BasicSum(double j_terms, double m_terms, double s, double f, int alpha, int d) {
  const double s0 = Sz(0.0, f, alpha, d);
  double sum = s0 * s0;
  const double sj = Sz(j_terms / s, f, alpha, d);
  sum += (1.0 - j_terms / m_terms) * sj * sj;
  for (int j = 1; j < static_cast<int>(j_terms); ++j) {
    const double v = Sz(j / s, f, alpha, d);
    sum += 2.0 * (1.0 - j / m_terms) * v * v;
  }
  return sum;
}

double InverseEdfBasic(double j_terms, double m_terms, double s, double f, int alpha, int d) {
  const double s0 = Sz(0.0, f, alpha, d);
  return BasicSum(j_terms, m_terms, s, f, alpha, d) / (s0 * s0 * m_terms);
}

// Tables 1–3 of Greenhall–Riley: (a0, a1) for large r; rows α = +2 … −4, columns d = 1, 2, 3.
struct A0A1 {
  double a0, a1;
};
constexpr A0A1 kNa{-1.0, -1.0};
constexpr A0A1 kTable1[7][3] = {
    {{2.0 / 3.0, 1.0 / 3.0}, {7.0 / 9.0, 1.0 / 2.0}, {22.0 / 25.0, 2.0 / 3.0}},
    {{0.840, 0.345}, {0.997, 0.616}, {1.141, 0.843}},
    {{1.079, 0.368}, {1.033, 0.607}, {1.184, 0.848}},
    {kNa, {1.048, 0.534}, {1.180, 0.816}},
    {kNa, {1.302, 0.535}, {1.175, 0.777}},
    {kNa, kNa, {1.194, 0.703}},
    {kNa, kNa, {1.489, 0.702}},
};
constexpr A0A1 kTable2[7][3] = {
    {{3.0 / 2.0, 1.0 / 2.0}, {35.0 / 18.0, 1.0}, {231.0 / 100.0, 3.0 / 2.0}},
    {{78.6, 25.2}, {790.0, 410.0}, {9950.0, 6520.0}},
    {{2.0 / 3.0, 1.0 / 6.0}, {2.0 / 3.0, 1.0 / 3.0}, {7.0 / 9.0, 1.0 / 2.0}},
    {kNa, {0.852, 0.375}, {0.997, 0.617}},
    {kNa, {1.079, 0.368}, {1.033, 0.607}},
    {kNa, kNa, {1.053, 0.553}},
    {kNa, kNa, {1.302, 0.535}},
};
constexpr A0A1 kTable3[3] = {{6.0, 4.0}, {15.23, 12.0}, {47.8, 40.0}};  // α = +1

A0A1 TableEntry(const A0A1 (&table)[7][3], int alpha, int d) { return table[2 - alpha][d - 1]; }

}  // namespace

double GreenhallEdf(int alpha, int d, std::int64_t m, std::int64_t phase_points, bool overlapping,
                    bool modified) {
  if (d < 1 || d > 3 || alpha > 2 || alpha < -4 || alpha + 2 * d <= 1) {
    std::ostringstream msg;
    msg << "The Greenhall–Riley EDF needs 1 <= d <= 3 and alpha + 2d > 1 with -4 <= alpha <= 2; got alpha = "
        << alpha << ", d = " << d << ".";
    throw std::invalid_argument(msg.str());
  }
  const double md = static_cast<double>(m);
  const double f = modified ? 1.0 : md;     // filter factor
  const double s = overlapping ? md : 1.0;  // stride factor
  const double length = md / f + md * d;    // L, in phase samples
  const double m_terms = 1.0 + std::floor(s * (static_cast<double>(phase_points) - length) / md);  // M
  if (m_terms < 1.0) {
    std::ostringstream msg;
    msg << "The averaging factor m = " << m << " leaves no term in " << phase_points << " phase points.";
    throw std::invalid_argument(msg.str());
  }
  const double j_terms = std::min(m_terms, (d + 1) * s);  // J
  const double r = m_terms / s;
  double inv_edf = 0.0;
  if (modified) {  // case 1: modified variances, all α
    if (j_terms <= kJMax) {
      inv_edf = InverseEdfBasic(j_terms, m_terms, s, 1.0, alpha, d);
    } else if (r > d + 1) {
      const A0A1 a = TableEntry(kTable1, alpha, d);
      inv_edf = (a.a0 - a.a1 / r) / r;
    } else {
      inv_edf = InverseEdfBasic(kJMax, kJMax, kJMax / r, 1.0, alpha, d);
    }
  } else if (alpha <= 0) {  // case 2: unmodified, α ≤ 0
    if (j_terms <= kJMax) {
      const double f_prime = md * (d + 1) <= kJMax ? md : kInfinity;
      inv_edf = InverseEdfBasic(j_terms, m_terms, s, f_prime, alpha, d);
    } else if (r > d + 1) {
      const A0A1 a = TableEntry(kTable2, alpha, d);
      inv_edf = (a.a0 - a.a1 / r) / r;
    } else {
      inv_edf = InverseEdfBasic(kJMax, kJMax, kJMax / r, kInfinity, alpha, d);
    }
  } else if (alpha == 1) {  // case 3: unmodified, flicker of the integral
    const A0A1 b = kTable3[d - 1];
    if (j_terms <= kJMax) {
      inv_edf = InverseEdfBasic(j_terms, m_terms, s, md, 1, d);
    } else if (r > d + 1) {
      const A0A1 a = TableEntry(kTable2, alpha, d);
      const double c = b.a0 + b.a1 * std::log(md);
      inv_edf = (a.a0 - a.a1 / r) / (c * c * r);
    } else {
      const double c = b.a0 + b.a1 * std::log(md);
      const double s0 = 1.0;
      inv_edf = BasicSum(kJMax, kJMax, kJMax / r, kJMax / r, 1, d) / (c * c * kJMax * s0);
    }
  } else {  // case 4: unmodified, α = 2
    const double k = std::ceil(r);
    if (k <= d) {
      inv_edf = InverseEdfBasic(j_terms, m_terms, s, md, alpha, d);  // eq. 13 directly
    } else {
      const double a0 = boost::math::binomial_coefficient<double>(static_cast<unsigned>(4 * d), static_cast<unsigned>(2 * d)) /
                        std::pow(boost::math::binomial_coefficient<double>(static_cast<unsigned>(2 * d), static_cast<unsigned>(d)), 2);
      const double a1 = d / 2.0;
      inv_edf = (a0 - a1 / r) / m_terms;
    }
  }
  return 1.0 / inv_edf;
}

double AllanEdf(AllanEstimator estimator, int alpha, std::int64_t m, std::int64_t length) {
  const int a = std::max(alpha, -2);  // rate ramp counted as random walk, see the header
  switch (estimator) {
    case AllanEstimator::kOverlapping: return GreenhallEdf(a, 2, m, length + 1, true, false);
    case AllanEstimator::kNonOverlapping: return GreenhallEdf(a, 2, m, length + 1, false, false);
    case AllanEstimator::kModified: return GreenhallEdf(a, 2, m, length + 1, true, true);
  }
  return 0.0;
}

namespace {

// Riley–Greenhall's loop on the detrended m-averages x[0..n): difference until δ < 0.25 (or
// d = 2). In place, without temporaries: at m = 1 the series is as long as the input, and the
// three n-vectors per difference the direct form allocated were most of `vodoe allan`'s memory
// traffic (and, fresh from the kernel, its page faults). The mean is removed in place before the
// lag-1 sums; the next difference of the centred values equals that of the raw ones.
void LagOneExponent(double* x, Eigen::Index n, int& alpha, double* delta_out) {
  int d = 0;
  while (true) {
    Eigen::Map<Eigen::VectorXd> c(x, n);
    c.array() -= c.mean();
    const double denominator = c.squaredNorm();
    const double r1 = denominator > 0.0 ? c.head(n - 1).dot(c.tail(n - 1)) / denominator : 0.0;
    const double delta = r1 / (1.0 + r1);
    if (delta < kDeltaThreshold || d >= kMaxDifferences) {
      alpha = static_cast<int>(-std::round(2.0 * delta)) - 2 * d;
      alpha = std::clamp(alpha, -2, 2);
      if (delta_out != nullptr) *delta_out = delta;
      return;
    }
    for (Eigen::Index i = 0; i + 1 < n; ++i) x[i] = x[i + 1] - x[i];
    --n;
    ++d;
  }
}

}  // namespace

bool IdentifyNoiseExponent(const Eigen::Ref<const Eigen::VectorXd>& samples, std::int64_t m, int& alpha,
                           double* delta) {
  const Eigen::Index points = samples.size() / m;
  if (points < kMinIdentificationPoints) return false;
  Eigen::VectorXd x(points);
  for (Eigen::Index i = 0; i < points; ++i) x[i] = samples.segment(i * m, m).mean();
  // Remove a straight line (frequency drift), least squares with Eigen.
  Eigen::MatrixXd design(points, 2);
  design.col(0).setOnes();
  design.col(1) = Eigen::VectorXd::LinSpaced(points, 0.0, static_cast<double>(points - 1));
  x -= design * design.colPivHouseholderQr().solve(x);
  LagOneExponent(x.data(), x.size(), alpha, delta);
  return true;
}

LagOneNoiseIdentifier::LagOneNoiseIdentifier(const Eigen::Ref<const Eigen::VectorXd>& samples) {
  const Eigen::Index n = samples.size();
  sum_.resize(n + 1);
  AdviseHugePages(sum_.data(), static_cast<std::size_t>(n + 1) * sizeof(double));
  sum_[0] = 0.0;
  if (n == 0) return;
  // Mean and scale without overflow: the samples divided by their largest magnitude (a power of
  // two, so that the scaling is exact) lie in [−1, 1].
  const double largest = samples.cwiseAbs().maxCoeff();
  const double scale = largest > 0.0 && std::isfinite(largest) ? std::exp2(-std::ilogb(largest)) : 1.0;
  const double mean = (samples * scale).mean();
  double acc = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    acc += samples[i] * scale - mean;
    sum_[i + 1] = acc;
  }
}

bool LagOneNoiseIdentifier::Identify(std::int64_t m, int& alpha, double* delta) {
  const Eigen::Index points = (sum_.size() - 1) / m;
  if (points < kMinIdentificationPoints) return false;
  if (scratch_.size() < points) {
    scratch_.resize(points);
    AdviseHugePages(scratch_.data(), static_cast<std::size_t>(points) * sizeof(double));
  }
  Eigen::Map<Eigen::VectorXd> x(scratch_.data(), points);
  const double inv_m = 1.0 / static_cast<double>(m);
  for (Eigen::Index i = 0; i < points; ++i) x[i] = (sum_[(i + 1) * m] - sum_[i * m]) * inv_m;
  // Remove the least-squares line a + b·i in closed form: i about its mean ī = (P − 1)/2, whose
  // squared deviations sum to P(P² − 1)/12.
  const double p = static_cast<double>(points);
  const double i_mean = (p - 1.0) / 2.0;
  const double x_mean = x.mean();
  double sxy = 0.0;
  for (Eigen::Index i = 0; i < points; ++i) sxy += (static_cast<double>(i) - i_mean) * (x[i] - x_mean);
  const double slope = sxy / (p * (p * p - 1.0) / 12.0);
  for (Eigen::Index i = 0; i < points; ++i) x[i] -= x_mean + slope * (static_cast<double>(i) - i_mean);
  const double largest = x.cwiseAbs().maxCoeff();
  if (largest > 0.0 && std::isfinite(largest)) x /= largest;
  LagOneExponent(x.data(), points, alpha, delta);
  return true;
}

VarianceInterval ChiSquaredInterval(double variance, double edf, double confidence) {
  if (!(confidence > 0.0 && confidence < 1.0)) {
    std::ostringstream msg;
    msg << "The confidence level is " << confidence << "; it must lie strictly between 0 and 1.";
    throw std::invalid_argument(msg.str());
  }
  const boost::math::chi_squared_distribution<double> chi2(edf);
  const double tail = (1.0 - confidence) / 2.0;
  return {variance * edf / boost::math::quantile(chi2, 1.0 - tail),
          variance * edf / boost::math::quantile(chi2, tail)};
}

AllanIntervals ComputeConfidenceIntervals(const Eigen::Ref<const Eigen::VectorXd>& samples,
                                          const AllanResult& result, const AllanConfidenceOptions& options) {
  if (options.fixed_alpha && (options.alpha > 2 || options.alpha < -2)) {
    throw std::invalid_argument("The fixed noise exponent alpha = " + std::to_string(options.alpha) +
                                " is outside +2 … -2.");
  }
  AllanIntervals ci;
  const std::size_t count = result.m.size();
  ci.alpha.resize(count);
  ci.edf.resize(count);
  ci.avar_low.resize(count);
  ci.avar_high.resize(count);
  ci.adev_low.resize(count);
  ci.adev_high.resize(count);
  int alpha = 0;  // white until a τ with enough points says otherwise
  std::optional<LagOneNoiseIdentifier> identifier;
  if (!options.fixed_alpha) identifier.emplace(samples);
  // Identify on the τ in increasing order so that long τ inherit the last identified exponent.
  std::vector<std::size_t> order(count);
  for (std::size_t i = 0; i < count; ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return result.m[a] < result.m[b]; });
  for (const std::size_t i : order) {
    if (options.fixed_alpha) {
      alpha = options.alpha;
    } else {
      identifier->Identify(result.m[i], alpha);
    }
    // The Allan EDF theory needs α + 2d > 1; α = +2, +1 are valid for d = 2.
    ci.alpha[i] = alpha;
    ci.edf[i] = AllanEdf(result.estimator, alpha, result.m[i], result.length);
    const VarianceInterval v = ChiSquaredInterval(result.avar[i], ci.edf[i], options.confidence);
    ci.avar_low[i] = v.low;
    ci.avar_high[i] = v.high;
    ci.adev_low[i] = std::sqrt(v.low);
    ci.adev_high[i] = std::sqrt(v.high);
  }
  return ci;
}

}  // namespace vodoe::estimation
