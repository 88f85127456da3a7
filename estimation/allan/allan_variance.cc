#include "estimation/allan/allan_variance.h"

#include <algorithm>
#include <cstdlib>
#include <memory>
#include <new>
#include <cmath>
#include <numeric>
#include <sstream>
#include <stdexcept>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace vodoe::estimation {

namespace {

// The overlapping estimator works on tiles of kTile terms k (32 KiB of the cumulative sum per
// stream). Term k at averaging factor m reads S_k, S_{k+m}, S_{k+2m}; for m = kTile·2^i the
// three lie in tiles b, b + 2^i, b + 2^{i+1} exactly. A band of kBandLevels such levels
// i0 … i0+kBandLevels−1 is computed by walking the tiles of one residue class b ≡ r (mod 2^i0)
// in increasing b: the tiles a step needs are the current one and the 2^kBandLevels after it in
// the class, so a window of 2^kBandLevels + 1 tiles (≈ 1 MiB, L2/L3) serves every level of the
// band and each tile comes from DRAM once per band instead of once per level. All m with
// 2m ≤ 2^kBandLevels·kTile (the small ones of any grid) go with the first band, a plain pass
// over the tiles. For N = 10^8 on the octave grid that is 3 passes over the sum instead of ~14.
constexpr std::int64_t kTile = 4096;
constexpr int kBandLevels = 5;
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

// Throws naming the first non-finite sample, if any.
void CheckFiniteSlow(const Eigen::Ref<const Eigen::VectorXd>& y, double rate_hz) {
  for (Eigen::Index i = 0; i < y.size(); ++i) {
    if (!std::isfinite(y[i])) {
      std::ostringstream msg;
      msg << "Sample " << i << " (t = " << static_cast<double>(i) / rate_hz << " s) is " << y[i]
          << "; every sample of an Allan-variance input must be finite.";
      throw std::invalid_argument(msg.str());
    }
  }
}

// The mean of the samples, and the check that every one is finite, in one pass: a sum with a
// NaN or an infinity in it is not finite, so the slow scan only runs to name a bad sample (or
// when a finite series overflows the sum, which then takes the mean of the scaled samples).
double CheckedMean(const Eigen::Ref<const Eigen::VectorXd>& y, double rate_hz) {
  if (y.size() == 0) return 0.0;
  const double mean = y.mean();
  if (std::isfinite(mean)) return mean;
  CheckFiniteSlow(y, rate_hz);
  return (y / static_cast<double>(y.size())).sum();
}

// Storage for the cumulative sum: not value-initialised (it is written once, in order), and on
// Linux in transparent huge pages, which the strided walk of the later bands benefits from.
struct FreeDeleter {
  void operator()(double* p) const { std::free(p); }
};
using SumBuffer = std::unique_ptr<double[], FreeDeleter>;

SumBuffer AllocateSum(std::int64_t count) {
  const std::size_t bytes = static_cast<std::size_t>(count) * sizeof(double);
  void* p = nullptr;
#if defined(__linux__)
  constexpr std::size_t kHuge = std::size_t{2} << 20;
  if (bytes >= kHuge) {
    const std::size_t rounded = (bytes + kHuge - 1) / kHuge * kHuge;
    p = std::aligned_alloc(kHuge, rounded);
    if (p != nullptr) madvise(p, rounded, MADV_HUGEPAGE);
  }
#endif
  if (p == nullptr) p = std::malloc(std::max<std::size_t>(bytes, sizeof(double)));
  if (p == nullptr) throw std::bad_alloc();
  return SumBuffer(static_cast<double*>(p));
}

// S_0 = 0, S_{k+1} = S_k + (y_k − ȳ): the cumulative sum of the mean-removed series (eq. 2.2 is
// invariant to the offset, see the header), in one pass.
SumBuffer CumulativeSum(const Eigen::Ref<const Eigen::VectorXd>& y, double mean) {
  const std::int64_t n = y.size();
  SumBuffer s = AllocateSum(n + 1);
  const double* p = y.data();
  double* q = s.get();
  double acc = 0.0;
  q[0] = 0.0;
  for (std::int64_t i = 0; i < n; ++i) {
    acc += p[i] - mean;
    q[i + 1] = acc;
  }
  return s;
}

// Σ_{k=begin}^{end-1} ((S_{k+2m} − S_{k+m}) − (S_{k+m} − S_k))²; the differences are formed
// before the second difference so that large sums cancel exactly. Eight independent partial
// sums keep the loop throughput-bound rather than bound by the latency of one accumulator.
#if defined(__GNUC__)
#define VODOE_ALLAN_INLINE inline __attribute__((always_inline))
#else
#define VODOE_ALLAN_INLINE inline
#endif
VODOE_ALLAN_INLINE double SecondDifferenceSquaresBody(const double* s, std::int64_t m, std::int64_t begin,
                                                      std::int64_t end) {
  const double* s0 = s + begin;
  const double* s1 = s0 + m;
  const double* s2 = s0 + 2 * m;
  const std::int64_t len = end - begin;
  double a[8] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  std::int64_t k = 0;
  for (; k + 8 <= len; k += 8) {
    for (int j = 0; j < 8; ++j) {
      const double d = (s2[k + j] - s1[k + j]) - (s1[k + j] - s0[k + j]);
      a[j] += d * d;
    }
  }
  double tail = 0.0;
  for (; k < len; ++k) {
    const double d = (s2[k] - s1[k]) - (s1[k] - s0[k]);
    tail += d * d;
  }
  return ((a[0] + a[1]) + (a[2] + a[3])) + ((a[4] + a[5]) + (a[6] + a[7])) + tail;
}

double SecondDifferenceSquaresGeneric(const double* s, std::int64_t m, std::int64_t begin, std::int64_t end) {
  return SecondDifferenceSquaresBody(s, m, begin, end);
}

// The same loop in 256-bit registers where the CPU has AVX2 (chosen at run time; the build
// itself targets baseline x86-64). ISO C++ mode keeps -ffp-contract=off, so the arithmetic, and
// the eight partial sums, are the same as the generic version's: the results are identical.
#if defined(__GNUC__) && defined(__x86_64__)
#define VODOE_ALLAN_AVX2 1
__attribute__((target("avx2"))) double SecondDifferenceSquaresAvx2(const double* s, std::int64_t m,
                                                                    std::int64_t begin, std::int64_t end) {
  return SecondDifferenceSquaresBody(s, m, begin, end);
}
#endif

using SecondDifferenceKernel = double (*)(const double*, std::int64_t, std::int64_t, std::int64_t);

SecondDifferenceKernel ChooseKernel() {
#if defined(VODOE_ALLAN_AVX2)
  if (__builtin_cpu_supports("avx2")) return &SecondDifferenceSquaresAvx2;
#endif
  return &SecondDifferenceSquaresGeneric;
}

double SecondDifferenceSquares(const double* s, std::int64_t m, std::int64_t begin, std::int64_t end) {
  static const SecondDifferenceKernel kernel = ChooseKernel();
  return kernel(s, m, begin, end);
}

// Overlapping estimator at several m (see kTile / kBandLevels for the order of the work).
void OverlappingSums(const double* s, std::int64_t length, const std::vector<std::int64_t>& m,
                     std::vector<double>& sums) {
  sums.assign(m.size(), 0.0);
  const std::int64_t n_max = length - 1;  // terms at m = 1, the most of any m
  if (n_max <= 0) return;
  const std::int64_t tiles = (n_max + kTile - 1) / kTile;
  auto tile = [&](std::size_t l, std::int64_t b) {
    const std::int64_t n = length - 2 * m[l] + 1;
    const std::int64_t lo = b * kTile;
    if (lo < n) sums[l] += SecondDifferenceSquares(s, m[l], lo, std::min(lo + kTile, n));
  };
  constexpr std::int64_t kWindow = std::int64_t{1} << kBandLevels;
  std::vector<std::size_t> first;            // 2m ≤ kWindow·kTile
  std::vector<std::vector<std::size_t>> band;  // band[j]: m = kTile·2^i, i in [j, j+1)·kBandLevels
  std::vector<std::size_t> rest;             // other large m (decade / explicit grids)
  for (std::size_t l = 0; l < m.size(); ++l) {
    const std::int64_t mi = m[l];
    if (2 * mi <= kWindow * kTile) {
      first.push_back(l);
      continue;
    }
    const std::int64_t q = mi / kTile;
    if (mi % kTile == 0 && (q & (q - 1)) == 0) {
      int i = 0;
      while ((std::int64_t{1} << i) < q) ++i;
      const std::size_t j = static_cast<std::size_t>(i / kBandLevels);
      if (band.size() <= j) band.resize(j + 1);
      band[j].push_back(l);
    } else {
      rest.push_back(l);
    }
  }
  for (std::int64_t b = 0; b < tiles; ++b) {
    for (const std::size_t l : first) tile(l, b);
  }
  for (std::size_t j = 1; j < band.size(); ++j) {
    if (band[j].empty()) continue;
    const std::int64_t stride = std::int64_t{1} << (j * kBandLevels);
    for (std::int64_t r = 0; r < stride && r < tiles; ++r) {
      for (std::int64_t b = r; b < tiles; b += stride) {
        for (const std::size_t l : band[j]) tile(l, b);
      }
    }
  }
  for (std::int64_t b = 0; b < tiles; ++b) {
    for (const std::size_t l : rest) tile(l, b);
  }
}

double NonOverlappingSum(const double* s, std::int64_t m, std::int64_t n) {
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
double ModifiedSum(const double* s, std::int64_t m, std::int64_t n) {
  const double* p = s;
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

namespace {

// ComputeAllanVarianceAt after the rate and the samples have been checked (mean: of the samples).
AllanResult AllanVarianceOfChecked(const Eigen::Ref<const Eigen::VectorXd>& samples, double mean,
                                   double rate_hz, AllanEstimator estimator,
                                   const std::vector<std::int64_t>& m) {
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
  const SumBuffer sum = CumulativeSum(samples, mean);
  const double* s = sum.get();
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

// AllanVarianceOfChecked, with samples whose sums overflow (|y| beyond ~1e150) computed in
// scaled arithmetic: the samples times 2^−e (exact), the variances times 2^2e. A variance that is
// itself beyond the range of a double is an error, never a result.
AllanResult ScaledAllanVariance(const Eigen::Ref<const Eigen::VectorXd>& samples, double mean, double rate_hz,
                                AllanEstimator estimator, const std::vector<std::int64_t>& m) {
  AllanResult r = AllanVarianceOfChecked(samples, mean, rate_hz, estimator, m);
  const auto finite = [](const std::vector<double>& v) {
    return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
  };
  if (finite(r.avar)) return r;
  const double largest = samples.cwiseAbs().maxCoeff();
  const int e = std::ilogb(largest);
  const Eigen::VectorXd scaled = samples * std::exp2(-e);
  const AllanResult rs = AllanVarianceOfChecked(scaled, CheckedMean(scaled, rate_hz), rate_hz, estimator, m);
  for (std::size_t l = 0; l < rs.avar.size(); ++l) {
    r.avar[l] = std::ldexp(rs.avar[l], 2 * e);
    r.adev[l] = std::ldexp(rs.adev[l], e);
    if (!std::isfinite(r.avar[l])) {
      std::ostringstream msg;
      msg << "The Allan variance at tau = " << r.tau[l] << " s is beyond the range of a double (the deviation would be "
          << r.adev[l] << ", from samples up to " << largest << " in magnitude); rescale the series (e.g. other units).";
      throw std::invalid_argument(msg.str());
    }
  }
  return r;
}

}  // namespace

AllanResult ComputeAllanVarianceAt(const Eigen::Ref<const Eigen::VectorXd>& samples, double rate_hz,
                                   AllanEstimator estimator, const std::vector<std::int64_t>& m) {
  CheckRate(rate_hz);
  const double mean = CheckedMean(samples, rate_hz);
  return ScaledAllanVariance(samples, mean, rate_hz, estimator, m);
}

AllanResult ComputeAllanVariance(const Eigen::Ref<const Eigen::VectorXd>& samples, double rate_hz,
                                 const AllanOptions& options) {
  CheckRate(rate_hz);
  const double mean = CheckedMean(samples, rate_hz);
  return ScaledAllanVariance(samples, mean, rate_hz, options.estimator,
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
