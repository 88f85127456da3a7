#include "estimation/allan/allan_variance.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace vodoe::estimation {

namespace {

// Tile of the cumulative sum shared by all τ of one sweep: 4096 doubles = 32 KiB per stream,
// a few dozen streams stay in L2.
constexpr std::int64_t kTile = 4096;
// The sliding window sum of the modified estimator is recomputed from scratch this often (or
// every m steps when m is larger), so that its rounding error does not accumulate over n.
constexpr std::int64_t kModifiedRefresh = 1024;

void CheckRate(double rate_hz) {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) {
    std::ostringstream msg;
    msg << "The sample rate is " << rate_hz << " Hz; it must be a positive finite number.";
    throw std::invalid_argument(msg.str());
  }
}

void CheckFinite(const Eigen::Ref<const Eigen::VectorXd>& y, double rate_hz) {
  for (Eigen::Index i = 0; i < y.size(); ++i) {
    if (!std::isfinite(y[i])) {
      std::ostringstream msg;
      msg << "Sample " << i << " (t = " << static_cast<double>(i) / rate_hz << " s) is " << y[i]
          << "; every sample of an Allan-variance input must be finite.";
      throw std::invalid_argument(msg.str());
    }
  }
}

// S_0 = 0, S_{k+1} = S_k + (y_k − ȳ): the cumulative sum of the mean-removed series (eq. 2.2 is
// invariant to the offset, see the header).
void CumulativeSum(const Eigen::Ref<const Eigen::VectorXd>& y, std::vector<double>& s) {
  const std::int64_t n = y.size();
  s.resize(static_cast<std::size_t>(n + 1));
  const double mean = y.mean();
  double acc = 0.0;
  s[0] = 0.0;
  for (std::int64_t i = 0; i < n; ++i) {
    acc += y[i] - mean;
    s[static_cast<std::size_t>(i + 1)] = acc;
  }
}

// Σ_{k=begin}^{end-1} ((S_{k+2m} − S_{k+m}) − (S_{k+m} − S_k))²; the differences are formed
// before the second difference so that large sums cancel exactly.
double SecondDifferenceSquares(const double* s, std::int64_t m, std::int64_t begin, std::int64_t end) {
  double acc = 0.0;
  const double* s0 = s;
  const double* s1 = s + m;
  const double* s2 = s + 2 * m;
#pragma omp simd reduction(+ : acc)
  for (std::int64_t k = begin; k < end; ++k) {
    const double d = (s2[k] - s1[k]) - (s1[k] - s0[k]);
    acc += d * d;
  }
  return acc;
}

// Overlapping estimator at several m in one sweep over the sum, tile by tile.
void OverlappingSums(const std::vector<double>& s, std::int64_t length,
                     const std::vector<std::int64_t>& m, std::vector<double>& sums) {
  sums.assign(m.size(), 0.0);
  std::int64_t n_max = 0;
  for (const std::int64_t mi : m) n_max = std::max(n_max, length - 2 * mi + 1);
  for (std::int64_t k0 = 0; k0 < n_max; k0 += kTile) {
    for (std::size_t l = 0; l < m.size(); ++l) {
      const std::int64_t n = length - 2 * m[l] + 1;
      if (n <= k0) continue;
      sums[l] += SecondDifferenceSquares(s.data(), m[l], k0, std::min(k0 + kTile, n));
    }
  }
}

double NonOverlappingSum(const std::vector<double>& s, std::int64_t m, std::int64_t n) {
  double acc = 0.0;
  for (std::int64_t j = 0; j < n; ++j) {
    const std::size_t k = static_cast<std::size_t>(j * m);
    const double d = (s[k + 2 * m] - s[k + m]) - (s[k + m] - s[k]);
    acc += d * d;
  }
  return acc;
}

// Σ_j W_j² with W_j = Σ_{i=j}^{j+m-1} D_i, D_i the second difference at i: a sliding window
// sum, recomputed exactly every max(kModifiedRefresh, m) steps so that its rounding error does
// not accumulate over n. (Storing the D_i and advancing four blocks side by side was measured
// 1.6× slower on the benchmark machine.)
double ModifiedSum(const std::vector<double>& s, std::int64_t m, std::int64_t n) {
  const double* p = s.data();
  auto d = [p, m](std::int64_t i) { return (p[i + 2 * m] - p[i + m]) - (p[i + m] - p[i]); };
  const std::int64_t refresh = std::max(kModifiedRefresh, m);
  double acc = 0.0;
  double w = 0.0;
  for (std::int64_t j = 0; j < n; ++j) {
    if (j % refresh == 0) {
      w = 0.0;
      for (std::int64_t i = j; i < j + m; ++i) w += d(i);
    } else {
      w += d(j + m - 1) - d(j - 1);
    }
    acc += w * w;
  }
  return acc;
}

}  // namespace

std::int64_t MaxAveragingFactor(AllanEstimator estimator, std::int64_t length) {
  if (estimator == AllanEstimator::kModified) return std::max<std::int64_t>(0, (length + 1) / 3);
  return std::max<std::int64_t>(0, length / 2);
}

std::int64_t TermCount(AllanEstimator estimator, std::int64_t length, std::int64_t m) {
  switch (estimator) {
    case AllanEstimator::kOverlapping: return length - 2 * m + 1;
    case AllanEstimator::kNonOverlapping: return length / m - 1;
    case AllanEstimator::kModified: return length - 3 * m + 2;
  }
  return 0;
}

std::vector<std::int64_t> AveragingFactors(std::int64_t length, double rate_hz,
                                           const AllanOptions& options) {
  CheckRate(rate_hz);
  const std::int64_t m_max = MaxAveragingFactor(options.estimator, length);
  if (m_max < 1) {
    std::ostringstream msg;
    msg << "The series has " << length << " samples; the " << AllanEstimatorName(options.estimator)
        << " estimator needs at least 2 for the smallest averaging time tau = 1/fs.";
    throw std::invalid_argument(msg.str());
  }
  std::vector<std::int64_t> m;
  switch (options.grid) {
    case TauGrid::kOctave:
      for (std::int64_t v = 1; v <= m_max; v *= 2) m.push_back(v);
      break;
    case TauGrid::kDecade:
      for (std::int64_t decade = 1; decade <= m_max; decade *= 10) {
        for (const std::int64_t f : {1, 2, 4}) {
          if (f * decade <= m_max) m.push_back(f * decade);
        }
      }
      break;
    case TauGrid::kAll:
      m.resize(static_cast<std::size_t>(m_max));
      std::iota(m.begin(), m.end(), std::int64_t{1});
      break;
    case TauGrid::kExplicit: {
      if (options.taus.empty()) {
        throw std::invalid_argument("The explicit tau grid is empty; give at least one averaging time.");
      }
      for (const double tau : options.taus) {
        const double mf = std::round(tau * rate_hz);
        if (!(tau > 0.0) || !std::isfinite(tau) || mf < 1.0) {
          std::ostringstream msg;
          msg << "The averaging time tau = " << tau << " s is shorter than one sample period ("
              << 1.0 / rate_hz << " s at " << rate_hz << " Hz); each tau must be at least 1/fs.";
          throw std::invalid_argument(msg.str());
        }
        if (mf > static_cast<double>(m_max)) {
          std::ostringstream msg;
          msg << "The averaging time tau = " << tau << " s needs m = " << mf << " samples per cluster; the "
              << length << "-sample series allows at most m = " << m_max << " (tau = "
              << static_cast<double>(m_max) / rate_hz << " s) with the "
              << AllanEstimatorName(options.estimator) << " estimator.";
          throw std::invalid_argument(msg.str());
        }
        m.push_back(static_cast<std::int64_t>(mf));
      }
      std::sort(m.begin(), m.end());
      m.erase(std::unique(m.begin(), m.end()), m.end());
      break;
    }
  }
  return m;
}

AllanResult ComputeAllanVarianceAt(const Eigen::Ref<const Eigen::VectorXd>& samples, double rate_hz,
                                   AllanEstimator estimator, const std::vector<std::int64_t>& m) {
  CheckRate(rate_hz);
  CheckFinite(samples, rate_hz);
  const std::int64_t length = samples.size();
  const std::int64_t m_max = MaxAveragingFactor(estimator, length);
  for (const std::int64_t mi : m) {
    if (mi < 1 || mi > m_max) {
      std::ostringstream msg;
      msg << "The averaging factor m = " << mi << " is outside 1…" << m_max << ", the range the "
          << AllanEstimatorName(estimator) << " estimator allows for " << length << " samples.";
      throw std::invalid_argument(msg.str());
    }
  }
  AllanResult r;
  r.estimator = estimator;
  r.rate_hz = rate_hz;
  r.length = length;
  r.m = m;
  r.tau.resize(m.size());
  r.avar.resize(m.size());
  r.adev.resize(m.size());
  r.n.resize(m.size());
  std::vector<double> s;
  CumulativeSum(samples, s);
  std::vector<double> sums;
  if (estimator == AllanEstimator::kOverlapping) OverlappingSums(s, length, m, sums);
  for (std::size_t l = 0; l < m.size(); ++l) {
    const std::int64_t mi = m[l];
    const std::int64_t n = TermCount(estimator, length, mi);
    const double md = static_cast<double>(mi);
    double avar = 0.0;
    switch (estimator) {
      case AllanEstimator::kOverlapping: avar = sums[l] / (2.0 * md * md * static_cast<double>(n)); break;
      case AllanEstimator::kNonOverlapping:
        avar = NonOverlappingSum(s, mi, n) / (2.0 * md * md * static_cast<double>(n));
        break;
      case AllanEstimator::kModified:
        avar = ModifiedSum(s, mi, n) / (2.0 * md * md * md * md * static_cast<double>(n));
        break;
    }
    r.tau[l] = md / rate_hz;
    r.avar[l] = avar;
    r.adev[l] = std::sqrt(avar);
    r.n[l] = n;
  }
  return r;
}

AllanResult ComputeAllanVariance(const Eigen::Ref<const Eigen::VectorXd>& samples, double rate_hz,
                                 const AllanOptions& options) {
  CheckRate(rate_hz);
  CheckFinite(samples, rate_hz);
  return ComputeAllanVarianceAt(samples, rate_hz, options.estimator,
                                AveragingFactors(samples.size(), rate_hz, options));
}

AllanResult ComputeAllanVariance(const TimeSeries& series, Eigen::Index axis, const AllanOptions& options) {
  if (axis < 0 || axis >= series.Axes()) {
    std::ostringstream msg;
    msg << "The series has " << series.Axes() << " axes; axis " << axis << " does not exist.";
    throw std::invalid_argument(msg.str());
  }
  try {
    return ComputeAllanVariance(series.samples.col(axis), series.rate_hz, options);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(series.AxisName(axis) + ": " + e.what());
  }
}

std::string AllanEstimatorName(AllanEstimator estimator) {
  switch (estimator) {
    case AllanEstimator::kOverlapping: return "oadev";
    case AllanEstimator::kNonOverlapping: return "adev";
    case AllanEstimator::kModified: return "mdev";
  }
  return "?";
}

AllanEstimator ParseAllanEstimator(const std::string& name) {
  if (name == "oadev") return AllanEstimator::kOverlapping;
  if (name == "adev") return AllanEstimator::kNonOverlapping;
  if (name == "mdev") return AllanEstimator::kModified;
  throw std::invalid_argument("The estimator '" + name + "' is not one of oadev, adev, mdev.");
}

void ParseTauGrid(const std::string& text, AllanOptions& options) {
  options.taus.clear();
  if (text == "octave") {
    options.grid = TauGrid::kOctave;
    return;
  }
  if (text == "decade") {
    options.grid = TauGrid::kDecade;
    return;
  }
  if (text == "all") {
    options.grid = TauGrid::kAll;
    return;
  }
  options.grid = TauGrid::kExplicit;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    std::size_t used = 0;
    double value = 0.0;
    try {
      value = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    while (used < item.size() && item[used] == ' ') ++used;
    if (item.empty() || used != item.size()) {
      throw std::invalid_argument("The tau grid '" + text + "' is neither octave, decade, all nor a comma-separated list of seconds ('" +
                                  item + "' is not a number).");
    }
    options.taus.push_back(value);
  }
  if (options.taus.empty()) {
    throw std::invalid_argument("The tau grid '" + text + "' is empty; give octave, decade, all or a list of seconds.");
  }
}

}  // namespace vodoe::estimation
