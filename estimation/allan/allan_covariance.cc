#include "estimation/allan/allan_covariance.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include <omp.h>

#include "estimation/allan/scratch_array.h"
#include "estimation/allan/second_difference_lags.h"

namespace vodoe::estimation {

namespace {

// The discrete processes of the header, from the continuous coefficients of eq. 2.19.
struct DiscreteTerms {
  long double s2 = 0.0;      // white, per-sample variance N² fs
  long double q = 0.0;       // random walk, step variance K² / fs
  long double gm_var = 0.0;  // Gauss–Markov stationary variance Q_B T_B / 2
  long double phi = 0.0;     // its lag-1 correlation e^{−1/(fs T_B)}
  long double one_minus_phi = 0.0;  // 1 − φ = −expm1(ln φ), consistent with the expm1 of K_S
  long double log_phi = 0.0; // ln φ = −1/(fs T_B)
  bool gm = false;
  double ramp = 0.0;         // R, rate units per second
};

DiscreteTerms Discretise(const NoiseTerms& t, double rate_hz) {
  DiscreteTerms d;
  d.s2 = static_cast<long double>(t.n) * t.n * rate_hz;
  d.q = static_cast<long double>(t.k) * t.k / rate_hz;
  if (t.q_b != 0.0) {
    if (!(t.t_b > 0.0)) {
      std::ostringstream msg;
      msg << "The Allan covariance needs a positive Gauss-Markov time constant with Q_B = " << t.q_b << "; got T_B = "
          << t.t_b << " s.";
      throw std::invalid_argument(msg.str());
    }
    d.gm = true;
    d.gm_var = static_cast<long double>(t.q_b) * t.t_b / 2.0L;
    d.log_phi = -1.0L / (static_cast<long double>(rate_hz) * t.t_b);
    d.phi = std::exp(d.log_phi);
    // Not 1 − φ: rounded φ makes 1 − φ off by ε/(1 − φ) relative, and K_S's two Gauss–Markov
    // terms ∝ 1/(1 − φ) and 1/(1 − φ)² cancel to O(1) at small h — for fs T_B = 10^6 that
    // inconsistency alone made the m = 1 variance of a pure Gauss–Markov series 9 % wrong.
    d.one_minus_phi = -std::expm1(d.log_phi);
  }
  d.ramp = t.r;
  return d;
}

// e^{h ln φ} − 1 for h = 0 … length − 1 without an expm1l call each (~20 ns): with h = B a + b,
//   expm1((Ba + b) ln φ) = expm1(Ba ln φ) + expm1(b ln φ) · e^{Ba ln φ},
// a sum of two terms of one sign (both ≤ 0), so it is accurate to a few long-double ulps from
// length/B + B calls of expm1l (the 4·2^18 lags of a 10^6-sample series took ~20 ms).
class GaussMarkovExpm1 {
 public:
  GaussMarkovExpm1(const DiscreteTerms& d, std::size_t length) {
    if (!d.gm) return;
    for (std::size_t b = 0; b < kBlock; ++b) low_[b] = std::expm1(static_cast<long double>(b) * d.log_phi);
    const std::size_t blocks = length / kBlock + 1;
    high_.resize(blocks);
    high_plus_one_.resize(blocks);
    for (std::size_t a = 0; a < blocks; ++a) {
      high_[a] = std::expm1(static_cast<long double>(a * kBlock) * d.log_phi);
      high_plus_one_[a] = 1.0L + high_[a];
    }
  }
  long double operator()(std::size_t h) const {
    const std::size_t a = h / kBlock;
    return high_[a] + low_[h % kBlock] * high_plus_one_[a];
  }

 private:
  static constexpr std::size_t kBlock = 64;
  long double low_[kBlock] = {};
  std::vector<long double> high_, high_plus_one_;
};

// The table T(h) = K_S(h), h = 0 … length − 1, for the non-overlapping estimator's pairs.
std::vector<long double> GeneralisedCovarianceTable(const DiscreteTerms& d, std::size_t length) {
  std::vector<long double> table(length);
  const GaussMarkovExpm1 em(d, length);
  for (std::size_t h = 0; h < length; ++h) {
    const long double x = static_cast<long double>(h);
    table[h] = -0.5L * d.s2 * x + d.q * (x * x * x - x) / 12.0L;
    if (d.gm) {
      const long double one_minus = d.one_minus_phi;
      table[h] += -d.gm_var * x * (1.0L + d.phi) / (2.0L * one_minus) -
                  d.gm_var * d.phi * em(h) / (one_minus * one_minus);
    }
  }
  return table;
}

// V_M(t) = Σ_q W_q K_S(|t + (q − 1) M|) = K_S(|t − M|) − 2 K_S(t) + K_S(t + M), t ≥ 0: the second
// difference at step M, shared by every pair whose larger factor is M. It is even in t (W is
// symmetric), so |t| indexes it. Then for a pair of factors M ≥ μ,
//   m_i m_j c(λ) = Σ_{p,q} W_p W_q K_S(|λ + q M − p μ|) = Σ_p W_p V_M(|λ + M − p μ|),
// three lookups a lag instead of nine; λ = lag when M = m_j and −lag when M = m_i (c_ij(d) =
// c_ji(−d)). With the K_S of the header,
//   V_M(t) = −(s²/2 + σ²(1+φ)/(2(1−φ))) A(t) + q (B(t) − A(t))/12 − σ²φ/(1−φ)² E(t),
//   A(t) = Σ_q W_q |t + (q−1)M| = 2(M − t) for t < M, 0 beyond,
//   B(t) = Σ_q W_q |t + (q−1)M|³ = 2M³ + 6Mt² − 2t³ for t < M, 6tM² beyond,
//   E(t) = Σ_q W_q expm1(|t + (q−1)M| ln φ),
// where A and B are integers, exact in long double while 18M³ < 2^64 (M < 2^19; rounded once to
// 64 bits beyond): the white and random-walk parts, which cancelled in the sum of three table
// entries of K_S, now come out exact to rounding,
// and no 16-byte-a-lag table of K_S over 4·max m is written (it was ~17 MB of fresh memory,
// zeroed page by page, for a 10^6-sample series). The Gauss–Markov parts still cancel against
// each other for M(1 − φ) ≪ 1, as they did in K_S, hence long double.
// Each entry is stored as two doubles, hi = V rounded and lo = V − hi (exact: lo has at most the
// 11 bits of the 64-bit mantissa below hi's 53), and hi + lo gives V back exactly: the lag sums
// read them as vectors (second_difference_lags.h).
struct SecondDifferences {
  const double* hi;
  const double* lo;
};

SecondDifferences SecondDifferenceTable(const DiscreteTerms& d, const GaussMarkovExpm1& em, std::int64_t big,
                                        std::int64_t length, ScratchArray<double>& v) {
  v.Reserve(2 * static_cast<std::size_t>(length));
  double* hi = v.data();
  double* lo = v.data() + length;
  const long double m = static_cast<long double>(big);
  long double linear = -0.5L * d.s2, curved = 0.0L;
  if (d.gm) {
    const long double one_minus = d.one_minus_phi;
    linear -= d.gm_var * (1.0L + d.phi) / (2.0L * one_minus);
    curved = -d.gm_var * d.phi / (one_minus * one_minus);
  }
  const long double walk = d.q / 12.0L;
  const auto store = [&](std::int64_t x, long double value) {
    hi[x] = static_cast<double>(value);
    lo[x] = static_cast<double>(value - hi[x]);
  };
  const std::int64_t inner_end = std::min(big, length);
  for (std::int64_t x = 0; x < inner_end; ++x) {
    const long double t = static_cast<long double>(x);
    const long double a = 2.0L * (m - t);
    const long double b = 2.0L * m * m * m + 6.0L * m * t * t - 2.0L * t * t * t;
    long double value = linear * a + walk * (b - a);
    if (d.gm) {
      value += curved * (em(static_cast<std::size_t>(big - x)) - 2.0L * em(static_cast<std::size_t>(x)) +
                         em(static_cast<std::size_t>(x + big)));
    }
    store(x, value);
  }
  // t ≥ M: every |t + (q−1)M| = t + (q−1)M, so A = 0 and E(t) = φ^{t−M} (1 − φ^M)² = (1 + expm1((t−M) ln φ))
  // expm1(M ln φ)², a product of one sign instead of three cancelling terms (one lookup, not three).
  const long double edge = d.gm ? curved * em(static_cast<std::size_t>(big)) * em(static_cast<std::size_t>(big)) : 0.0L;
  for (std::int64_t x = inner_end; x < length; ++x) {
    long double value = walk * (6.0L * static_cast<long double>(x) * m * m);
    if (d.gm) value += edge * (1.0L + em(static_cast<std::size_t>(x - big)));
    store(x, value);
  }
  return {hi, lo};
}

// The closed-form Gauss–Markov tail of c outside the overlap: c(d) = tail · φ^k,
// tail = −b (1 − φ^{m_i})² (1 − φ^{m_j})² / (m_i m_j), b = σ² φ / (1 − φ)².
long double GaussMarkovTail(const DiscreteTerms& d, std::int64_t mi, std::int64_t mj) {
  if (!d.gm) return 0.0L;
  const long double scale = 1.0L / (static_cast<long double>(mi) * static_cast<long double>(mj));
  const long double b = d.gm_var * d.phi / (d.one_minus_phi * d.one_minus_phi);
  const long double fi = -std::expm1(static_cast<long double>(mi) * d.log_phi);  // 1 − φ^{m_i}
  const long double fj = -std::expm1(static_cast<long double>(mj) * d.log_phi);
  return -b * fi * fi * fj * fj * scale;
}

// c_ij(d) at any lag for the non-overlapping estimator (its O(n_i n_j) double loop), from T.
class PairCovariance {
 public:
  PairCovariance(const DiscreteTerms& d, const std::vector<long double>& table, std::int64_t mi, std::int64_t mj)
      : d_(d), table_(table), mi_(mi), mj_(mj) {
    scale_ = 1.0L / (static_cast<long double>(mi) * static_cast<long double>(mj));
    tail_ = GaussMarkovTail(d, mi, mj);
  }
  long double operator()(std::int64_t lag) const {
    if (lag > -2 * mj_ && lag < 2 * mi_) {
      constexpr long double kW[3] = {1.0L, -2.0L, 1.0L};
      long double c = 0.0L;
      for (int p = 0; p < 3; ++p) {
        for (int q = 0; q < 3; ++q) {
          const std::int64_t h = lag + q * mj_ - p * mi_;
          c += kW[p] * kW[q] * table_[static_cast<std::size_t>(h < 0 ? -h : h)];
        }
      }
      return c * scale_;
    }
    if (!d_.gm) return 0.0L;  // outside the overlap only the Gauss–Markov exponential survives
    const std::int64_t e = lag >= 2 * mi_ ? lag - 2 * mi_ : -lag - 2 * mj_;
    return tail_ * std::pow(d_.phi, static_cast<long double>(e));
  }

 private:
  const DiscreteTerms& d_;
  const std::vector<long double>& table_;
  std::int64_t mi_, mj_;
  long double scale_ = 1.0L, tail_ = 0.0L;
};

// Σ_{k<count} r^k and Σ_{k<count} k·r^k for 0 ≤ r < 1, by doubling blocks — G_{2B} = G_B(1 + r^B),
// H_{2B} = H_B(1 + r^B) + B·r^B·G_B — joined over the bits of `count`: O(log count) sums of
// positive terms, so no cancellation whatever count·(1 − r) is (the closed form
// (1 − r^K)/(1 − r) and its derivative lose every digit when K(1 − r) is small, i.e. for the
// long T_B of a fit to white noise). The Gauss–Markov tails of a 10^6-sample series took 10^6
// lags for every pair of τ this replaces, most of `vodoe allan --fit`.
struct GeometricSums {
  long double g = 0.0L;  // Σ r^k
  long double h = 0.0L;  // Σ k r^k
};

GeometricSums ArithmeticGeometricSums(long double r, std::int64_t count) {
  GeometricSums total;
  long double total_power = 1.0L;  // r^(terms so far)
  long double total_terms = 0.0L;
  long double block_g = 1.0L, block_h = 0.0L, block_power = r;  // a block of one term: k = 0
  long double block_terms = 1.0L;
  while (count > 0) {
    if (count & 1) {  // append the block: its terms k = total_terms + j
      total.h += total_power * (block_h + total_terms * block_g);
      total.g += total_power * block_g;
      total_power *= block_power;
      total_terms += block_terms;
    }
    count >>= 1;
    if (count == 0) break;
    block_h = block_h * (1.0L + block_power) + block_terms * block_power * block_g;
    block_g *= 1.0L + block_power;
    block_power *= block_power;
    block_terms *= 2.0L;
  }
  return total;
}

// Σ_{k,l} c(d_kl)² and Σ_{k,l} c(d_kl) for the overlapping estimator: the pairs grouped by lag
// d = l − k, count(d) = min(n_i, n_j − d) − max(0, −d). Inside the overlap c comes from V_M of
// the larger factor (SecondDifferenceTable); `linear` is false when no ramp needs Σ c.
template <bool linear>
void OverlappingSums(const SecondDifferences& v, const DiscreteTerms& d, std::int64_t mi, std::int64_t ni,
                     std::int64_t mj, std::int64_t nj, long double& s2, long double& s1) {
  auto count = [&](std::int64_t lag) -> long double {
    return static_cast<long double>(std::min(ni, nj - lag) - std::max<std::int64_t>(0, -lag));
  };
  const std::int64_t lo = -(ni - 1), hi = nj - 1;
  const std::int64_t in_lo = std::max(lo, -2 * mj + 1), in_hi = std::min(hi, 2 * mi - 1);
  const std::int64_t big = std::max(mi, mj), small = std::min(mi, mj), sign = mi > mj ? -1 : 1;
  const long double scale = 1.0L / (static_cast<long double>(mi) * static_cast<long double>(mj));
  const auto value = [&v](std::int64_t t) {
    const std::int64_t x = std::abs(t);
    return static_cast<long double>(v.hi[x]) + v.lo[x];
  };
  // u(d) = m_i m_j c(d); the factor 1/(m_i m_j) is applied to the sums once.
  const auto u_at = [&](std::int64_t lag) {
    const std::int64_t t0 = sign * lag + big, t1 = t0 - small, t2 = t1 - small;
    return value(t0) - 2.0L * value(t1) + value(t2);
  };
  // Σ count·u² and Σ count·u over the lags first … last, the even and odd lags in separate
  // accumulators (two chains of long-double additions instead of one; same sums to rounding).
  const auto add_lags = [&](std::int64_t first, std::int64_t last, long double& q2, long double& q1) {
    long double even2 = 0.0L, odd2 = 0.0L, even1 = 0.0L, odd1 = 0.0L;
    std::int64_t lag = first;
    for (; lag < last; lag += 2) {
      const long double u = u_at(lag), w = u_at(lag + 1), nu = count(lag), nw = count(lag + 1);
      even2 += nu * u * u;
      odd2 += nw * w * w;
      if constexpr (linear) {
        even1 += nu * u;
        odd1 += nw * w;
      }
    }
    if (lag == last) {
      const long double u = u_at(lag), nu = count(lag);
      even2 += nu * u * u;
      if constexpr (linear) even1 += nu * u;
    }
    q2 += even2 + odd2;
    if constexpr (linear) q1 += even1 + odd1;
  };
  // Σ count·u² alone (no ramp): runs of λ = sign·lag, ascending, cut where some t_p = λ + M − pμ
  // changes sign (a negative t reads V backwards) or the count's slope changes (lag = 0 and
  // lag = n_j − n_i), summed by CountWeightedSquares.
  const auto add_squares = [&](std::int64_t first, std::int64_t last, long double& q2) {
    const std::int64_t a = sign > 0 ? first : -last, b = sign > 0 ? last : -first;
    std::int64_t cuts[5] = {-big, small - big, 2 * small - big, 0, sign * (nj - ni)};
    std::sort(cuts, cuts + 5);
    std::int64_t start = a;
    for (int c = 0; c <= 5; ++c) {
      const std::int64_t end = c < 5 ? std::min(b, cuts[c] - 1) : b;
      if (end < start) continue;
      SecondDifferenceRun run;
      for (int p = 0; p < 3; ++p) {
        const std::int64_t t = start + big - p * small;
        run.start[p] = t < 0 ? -t : t;
        run.direction[p] = t < 0 ? -1 : 1;
      }
      run.count = end - start + 1;
      run.n0 = static_cast<double>(count(sign * start));
      run.slope = run.count > 1 ? static_cast<double>(count(sign * (start + 1))) - run.n0 : 0.0;
      q2 += CountWeightedSquares(v.hi, v.lo, run);
      start = end + 1;
    }
  };
  long double q2 = 0.0L, q1 = 0.0L;
  if (mi == mj) {
    // c(−d) = c(d) and count(−d) = count(d) (n_i = n_j, in_lo = −in_hi): the lags d > 0 twice.
    const long double u0 = u_at(0), n0 = count(0);
    if constexpr (linear) {
      add_lags(1, in_hi, q2, q1);
    } else {
      add_squares(1, in_hi, q2);
    }
    q2 = n0 * u0 * u0 + 2.0L * q2;
    if constexpr (linear) q1 = n0 * u0 + 2.0L * q1;
  } else if constexpr (linear) {
    add_lags(in_lo, in_hi, q2, q1);
  } else {
    add_squares(in_lo, in_hi, q2);
  }
  s2 += scale * scale * q2;
  if constexpr (linear) s1 += scale * q1;
  if (!d.gm) return;
  // Geometric tails: c(d) = tail · φ^k at k = d − 2m_i to the right and k = −d − 2m_j to the left,
  // over the rest of the ~N lags; the pair count is constant, then falls by one a lag.
  const long double tail = GaussMarkovTail(d, mi, mj);
  const auto add_piece = [&](std::int64_t k0, std::int64_t terms, long double n0, long double slope) {
    if (terms <= 0) return;
    // Σ_{k<terms} (n0 + slope·k) · c(k0 + k)² and · c(k0 + k), c(k) = tail · φ^k.
    const GeometricSums sq = ArithmeticGeometricSums(d.phi * d.phi, terms);
    const GeometricSums lin = ArithmeticGeometricSums(d.phi, terms);
    const long double start = tail * std::pow(d.phi, static_cast<long double>(k0));
    s2 += start * start * (n0 * sq.g + slope * sq.h);
    s1 += start * (n0 * lin.g + slope * lin.h);
  };
  // Right: lags a = 2m_i … nj − 1, count min(ni, nj − d): ni up to d = nj − ni, then nj − d.
  const std::int64_t a = 2 * mi, b = hi, flat_end = std::min(b, nj - ni);
  const std::int64_t right_flat = std::max<std::int64_t>(0, flat_end - a + 1);
  add_piece(0, right_flat, static_cast<long double>(ni), 0.0L);
  const std::int64_t right_first = a + right_flat;
  add_piece(right_flat, b - right_first + 1, static_cast<long double>(nj - right_first), -1.0L);
  // Left: lags −2m_j … −(ni − 1), k = −d − 2m_j, count min(ni + d, nj): nj while
  // k ≤ ni − nj − 2m_j, then ni − 2m_j − k.
  const std::int64_t left_terms = std::max<std::int64_t>(0, ni - 2 * mj);
  const std::int64_t left_flat = std::clamp<std::int64_t>(ni - nj - 2 * mj + 1, 0, left_terms);
  add_piece(0, left_flat, static_cast<long double>(nj), 0.0L);
  add_piece(left_flat, left_terms - left_flat, static_cast<long double>(ni - 2 * mj - left_flat), -1.0L);
}

}  // namespace

bool AllanCovarianceAvailable(AllanEstimator estimator, std::int64_t length) {
  switch (estimator) {
    case AllanEstimator::kOverlapping: return length <= kAllanCovarianceMaxLength;
    case AllanEstimator::kNonOverlapping: return length <= kAllanCovarianceMaxNonOverlappingLength;
    case AllanEstimator::kModified: return false;
  }
  return false;
}

Eigen::MatrixXd AllanCovariance(const NoiseTerms& terms, double rate_hz, std::int64_t length,
                                const std::vector<std::int64_t>& m, AllanEstimator estimator) {
  if (estimator == AllanEstimator::kModified) {
    throw std::invalid_argument("The Allan covariance is implemented for the overlapping and non-overlapping "
                                "estimators, not for the modified Allan variance.");
  }
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) {
    std::ostringstream msg;
    msg << "The Allan covariance needs a positive finite sample rate; got " << rate_hz << " Hz.";
    throw std::invalid_argument(msg.str());
  }
  if (!AllanCovarianceAvailable(estimator, length)) {
    std::ostringstream msg;
    msg << "The Allan covariance of " << length << " samples with the " << AllanEstimatorName(estimator)
        << " estimator is beyond its limit of "
        << (estimator == AllanEstimator::kOverlapping ? kAllanCovarianceMaxLength : kAllanCovarianceMaxNonOverlappingLength)
        << " samples.";
    throw std::invalid_argument(msg.str());
  }
  const std::int64_t max_m = MaxAveragingFactor(estimator, length);
  std::int64_t largest = 0;
  for (std::size_t i = 0; i < m.size(); ++i) {
    if (m[i] < 1 || m[i] > max_m) {
      std::ostringstream msg;
      msg << "Averaging factor " << m[i] << " (entry " << i << ") of the Allan covariance is outside 1 ... " << max_m
          << " for " << length << " samples.";
      throw std::invalid_argument(msg.str());
    }
    largest = std::max(largest, m[i]);
  }
  const DiscreteTerms d = Discretise(terms, rate_hz);
  const bool threads = !omp_in_parallel() && largest > 4096;

  const Eigen::Index count = static_cast<Eigen::Index>(m.size());
  Eigen::MatrixXd cov(count, count);
  const auto factor = [&](Eigen::Index i) { return m[static_cast<std::size_t>(i)]; };
  // Entry (i, j), i ≤ j, from the sums over its pairs of terms.
  const auto store = [&](Eigen::Index i, Eigen::Index j, long double s2, long double s1) {
    const std::int64_t mi = factor(i), mj = factor(j);
    const std::int64_t ni = TermCount(estimator, length, mi), nj = TermCount(estimator, length, mj);
    const long double mu_i = d.ramp * static_cast<double>(mi) / rate_hz;  // R τ_i
    const long double mu_j = d.ramp * static_cast<double>(mj) / rate_hz;
    const long double v = (2.0L * s2 + 4.0L * mu_i * mu_j * s1) /
                          (4.0L * static_cast<long double>(ni) * static_cast<long double>(nj));
    cov(i, j) = cov(j, i) = static_cast<double>(v);
  };
  // The pairs are independent, and a pair of long τ costs O(m_i + m_j) exact long double sums
  // (most of `vodoe allan --fit` on 10^6 samples): threads share them when nothing outside runs
  // in parallel (a campaign's flights already do). Each entry is computed alone, so the matrix
  // does not depend on the thread count.
  if (estimator == AllanEstimator::kNonOverlapping) {
    // |h| < 2(m_i + m_j) inside the overlap.
    const std::vector<long double> table = GeneralisedCovarianceTable(d, static_cast<std::size_t>(4 * largest + 1));
    std::vector<std::pair<Eigen::Index, Eigen::Index>> pairs;
    for (Eigen::Index i = 0; i < count; ++i) {
      for (Eigen::Index j = i; j < count; ++j) pairs.emplace_back(i, j);
    }
    const std::int64_t pair_count = static_cast<std::int64_t>(pairs.size());
#pragma omp parallel for schedule(dynamic) if (threads)
    for (std::int64_t pair = 0; pair < pair_count; ++pair) {
      const auto [i, j] = pairs[static_cast<std::size_t>(pair)];
      const std::int64_t mi = factor(i), mj = factor(j);
      const std::int64_t ni = TermCount(estimator, length, mi), nj = TermCount(estimator, length, mj);
      const PairCovariance c(d, table, mi, mj);
      long double s2 = 0.0L, s1 = 0.0L;
      for (std::int64_t k = 0; k < ni; ++k) {
        for (std::int64_t l = 0; l < nj; ++l) {
          const long double x = c(l * mj - k * mi);
          s2 += x * x;
          s1 += x;
        }
      }
      store(i, j, s2, s1);
    }
    return cov;
  }
  // Overlapping: the pairs grouped by the entry of their larger factor, which owns the table V_M
  // they read (SecondDifferenceTable); the groups of the largest factors, most of the work, first.
  std::vector<std::vector<Eigen::Index>> partners(static_cast<std::size_t>(count));
  for (Eigen::Index i = 0; i < count; ++i) {
    for (Eigen::Index j = i; j < count; ++j) {
      const bool j_owns = factor(j) >= factor(i);
      partners[static_cast<std::size_t>(j_owns ? j : i)].push_back(j_owns ? i : j);
    }
  }
  std::vector<Eigen::Index> owners;
  for (Eigen::Index o = 0; o < count; ++o) {
    if (!partners[static_cast<std::size_t>(o)].empty()) owners.push_back(o);
  }
  std::stable_sort(owners.begin(), owners.end(), [&](Eigen::Index a, Eigen::Index b) { return factor(a) > factor(b); });
  const bool linear = d.ramp != 0.0;
  // |t ± M| < 4 max m at every lookup of every V_M.
  const GaussMarkovExpm1 em(d, static_cast<std::size_t>(4 * largest + 1));
  const std::int64_t owner_count = static_cast<std::int64_t>(owners.size());
#pragma omp parallel if (threads)
  {
    ScratchArray<double> v;  // one buffer a thread: V_M of its current owner
#pragma omp for schedule(dynamic)
    for (std::int64_t k = 0; k < owner_count; ++k) {
      const Eigen::Index o = owners[static_cast<std::size_t>(k)];
      const std::vector<Eigen::Index>& group = partners[static_cast<std::size_t>(o)];
      const std::int64_t big = factor(o);
      std::int64_t small = 0;
      for (Eigen::Index i : group) small = std::max(small, factor(i));
      // |t| < M + 2μ at every lag of the overlap (−2M < λ < 2μ).
      const SecondDifferences v_m = SecondDifferenceTable(d, em, big, big + 2 * small, v);
      for (Eigen::Index other : group) {
        const Eigen::Index i = std::min(o, other), j = std::max(o, other);
        const std::int64_t mi = factor(i), mj = factor(j);
        const std::int64_t ni = TermCount(estimator, length, mi), nj = TermCount(estimator, length, mj);
        long double s2 = 0.0L, s1 = 0.0L;
        if (linear) {
          OverlappingSums<true>(v_m, d, mi, ni, mj, nj, s2, s1);
        } else {
          OverlappingSums<false>(v_m, d, mi, ni, mj, nj, s2, s1);
        }
        store(i, j, s2, s1);
      }
    }
  }
  return cov;
}

Eigen::MatrixXd AllanCovariance(const NoiseTerms& terms, const AllanResult& result) {
  return AllanCovariance(terms, result.rate_hz, result.length, result.m, result.estimator);
}

double EffectiveCount(const Eigen::MatrixXd& c) {
  const Eigen::Index n = c.rows();
  if (n == 0) return 0.0;
  double sum = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      const double denom = c(i, i) * c(j, j);
      if (!(denom > 0.0)) {
        if (i == j) sum += 1.0;
        continue;
      }
      sum += c(i, j) * c(i, j) / denom;
    }
  }
  return static_cast<double>(n) * static_cast<double>(n) / sum;
}

}  // namespace vodoe::estimation
