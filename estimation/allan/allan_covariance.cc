#include "estimation/allan/allan_covariance.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include <omp.h>

namespace vodoe::estimation {

namespace {

// The discrete processes of the header, from the continuous coefficients of eq. 2.19.
struct DiscreteTerms {
  long double s2 = 0.0;      // white, per-sample variance N² fs
  long double q = 0.0;       // random walk, step variance K² / fs
  long double gm_var = 0.0;  // Gauss–Markov stationary variance Q_B T_B / 2
  long double phi = 0.0;     // its lag-1 correlation e^{−1/(fs T_B)}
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
  }
  d.ramp = t.r;
  return d;
}

// K_S(h), h ≥ 0, the generalised covariance of the header (long double: the parts cancel).
long double GeneralisedCovariance(const DiscreteTerms& d, long double h) {
  long double v = -0.5L * d.s2 * h + d.q * (h * h * h - h) / 12.0L;
  if (d.gm) {
    const long double one_minus = 1.0L - d.phi;
    v += -d.gm_var * h * (1.0L + d.phi) / (2.0L * one_minus) -
         d.gm_var * d.phi * std::expm1(h * d.log_phi) / (one_minus * one_minus);
  }
  return v;
}

constexpr long double kW[3] = {1.0L, -2.0L, 1.0L};

class PairSums {
 public:
  PairSums(const DiscreteTerms& d, const std::vector<long double>& table, std::int64_t mi, std::int64_t mj)
      : d_(d), table_(table), mi_(mi), mj_(mj) {
    scale_ = 1.0L / (static_cast<long double>(mi) * static_cast<long double>(mj));
    if (d.gm) {
      const long double b = d.gm_var * d.phi / ((1.0L - d.phi) * (1.0L - d.phi));
      const long double fi = 1.0L - std::pow(d.phi, static_cast<long double>(mi));
      const long double fj = 1.0L - std::pow(d.phi, static_cast<long double>(mj));
      tail_ = -b * fi * fi * fj * fj * scale_;
    }
  }
  // c_ij(d) where the windows overlap: −2 m_j < d < 2 m_i.
  long double Inside(std::int64_t lag) const {
    long double c = 0.0L;
    for (int p = 0; p < 3; ++p) {
      for (int q = 0; q < 3; ++q) {
        const std::int64_t h = lag + q * mj_ - p * mi_;
        c += kW[p] * kW[q] * table_[static_cast<std::size_t>(h < 0 ? -h : h)];
      }
    }
    return c * scale_;
  }
  // c_ij(d) outside the overlap: only the Gauss–Markov exponential survives.
  long double Outside(std::int64_t lag) const {
    if (!d_.gm) return 0.0L;
    const std::int64_t e = lag >= 2 * mi_ ? lag - 2 * mi_ : -lag - 2 * mj_;
    return tail_ * std::pow(d_.phi, static_cast<long double>(e));
  }
  long double c(std::int64_t lag) const { return (lag > -2 * mj_ && lag < 2 * mi_) ? Inside(lag) : Outside(lag); }
  long double tail() const { return tail_; }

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
// d = l − k, count(d) = min(n_i, n_j − d) − max(0, −d).
void OverlappingSums(const PairSums& s, const DiscreteTerms& d, std::int64_t mi, std::int64_t ni, std::int64_t mj,
                     std::int64_t nj, long double& s2, long double& s1) {
  auto count = [&](std::int64_t lag) -> long double {
    return static_cast<long double>(std::min(ni, nj - lag) - std::max<std::int64_t>(0, -lag));
  };
  const std::int64_t lo = -(ni - 1), hi = nj - 1;
  const std::int64_t in_lo = std::max(lo, -2 * mj + 1), in_hi = std::min(hi, 2 * mi - 1);
  for (std::int64_t lag = in_lo; lag <= in_hi; ++lag) {
    const long double c = s.Inside(lag), n = count(lag);
    s2 += n * c * c;
    s1 += n * c;
  }
  if (!d.gm) return;
  // Geometric tails: c(d) = tail · φ^k at k = d − 2m_i to the right and k = −d − 2m_j to the left,
  // over the rest of the ~N lags; the pair count is constant, then falls by one a lag.
  const long double tail = s.tail();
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
  // |h| < 2(m_i + m_j) inside the overlap.
  std::vector<long double> table(static_cast<std::size_t>(4 * largest + 1));
  for (std::size_t h = 0; h < table.size(); ++h) table[h] = GeneralisedCovariance(d, static_cast<long double>(h));

  const Eigen::Index count = static_cast<Eigen::Index>(m.size());
  Eigen::MatrixXd cov(count, count);
  std::vector<std::pair<Eigen::Index, Eigen::Index>> pairs;
  for (Eigen::Index i = 0; i < count; ++i) {
    for (Eigen::Index j = i; j < count; ++j) pairs.emplace_back(i, j);
  }
  // The pairs are independent, and a pair of long τ costs O(m_i + m_j) exact long double sums
  // (most of `vodoe allan --fit` on 10^6 samples): threads share them when nothing outside runs
  // in parallel (a campaign's flights already do). Each entry is computed alone, so the matrix
  // does not depend on the thread count.
  const std::int64_t pair_count = static_cast<std::int64_t>(pairs.size());
#pragma omp parallel for schedule(dynamic) if (!omp_in_parallel() && largest > 4096)
  for (std::int64_t pair = 0; pair < pair_count; ++pair) {
    const auto [i, j] = pairs[static_cast<std::size_t>(pair)];
    const std::int64_t mi = m[static_cast<std::size_t>(i)], mj = m[static_cast<std::size_t>(j)];
    const std::int64_t ni = TermCount(estimator, length, mi), nj = TermCount(estimator, length, mj);
    const PairSums sums(d, table, mi, mj);
    long double s2 = 0.0L, s1 = 0.0L;
    if (estimator == AllanEstimator::kOverlapping) {
      OverlappingSums(sums, d, mi, ni, mj, nj, s2, s1);
    } else {
      for (std::int64_t k = 0; k < ni; ++k) {
        for (std::int64_t l = 0; l < nj; ++l) {
          const long double c = sums.c(l * mj - k * mi);
          s2 += c * c;
          s1 += c;
        }
      }
    }
    const long double mu_i = d.ramp * static_cast<double>(mi) / rate_hz;  // R τ_i
    const long double mu_j = d.ramp * static_cast<double>(mj) / rate_hz;
    const long double v = (2.0L * s2 + 4.0L * mu_i * mu_j * s1) /
                          (4.0L * static_cast<long double>(ni) * static_cast<long double>(nj));
    cov(i, j) = cov(j, i) = static_cast<double>(v);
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
