#include "estimation/allan/second_difference_lags.h"

#include <cstring>

namespace vodoe::estimation {

namespace {

// Lanes are 256-bit GCC vectors in both builds (two SSE halves in the baseline one), so the generic
// and AVX2 kernels add in the same order. They never cross a call (everything is always_inline
// into one kernel), so GCC's note that passing them changes the ABI does not apply.
#pragma GCC diagnostic ignored "-Wpsabi"
typedef double Lanes __attribute__((vector_size(32)));
typedef long long LaneIndex __attribute__((vector_size(32)));

// Four consecutive lags of one lookup: entries s + d k … s + d (k + 3).
template <int direction>
inline __attribute__((always_inline)) Lanes Load(const double* v, std::int64_t s, std::int64_t k) {
  Lanes x;
  if constexpr (direction > 0) {
    std::memcpy(&x, v + s + k, sizeof x);
  } else {
    std::memcpy(&x, v + s - k - 3, sizeof x);
    x = __builtin_shuffle(x, LaneIndex{3, 2, 1, 0});
  }
  return x;
}

// u = a − 2b + c from hi/lo parts, in double-double (header); works on lanes or scalars alike.
template <typename T>
inline __attribute__((always_inline)) T Combination(const T& ah, const T& al, const T& bh, const T& bl, const T& ch,
                                                    const T& cl) {
  const T s = ah + ch;  // TwoSum(ah, ch) = s + e exactly
  const T sv = s - ah;
  const T e = (ah - (s - sv)) + (ch - sv);
  const T m = -2.0 * bh;  // exact
  const T t = s + m;      // TwoSum(s, m) = t + f exactly
  const T tv = t - s;
  const T f = (s - (t - tv)) + (m - tv);
  const T low = (e + f) + ((al + cl) - 2.0 * bl);
  return t + low;
}

template <int d0, int d1, int d2>
inline __attribute__((always_inline)) long double Body(const double* hi, const double* lo,
                                                       const SecondDifferenceRun& r) {
  constexpr std::int64_t kFlush = 256;
  const std::int64_t s0 = r.start[0], s1 = r.start[1], s2 = r.start[2];
  long double total = 0.0L;
  std::int64_t k = 0;
  const Lanes step = {0.0, 1.0, 2.0, 3.0};
  while (k + 4 <= r.count) {
    const std::int64_t block_end = k + kFlush < r.count ? k + kFlush : r.count;
    Lanes sum = {0.0, 0.0, 0.0, 0.0};
    for (; k + 4 <= block_end; k += 4) {
      const Lanes u = Combination(Load<d0>(hi, s0, k), Load<d0>(lo, s0, k), Load<d1>(hi, s1, k),
                                  Load<d1>(lo, s1, k), Load<d2>(hi, s2, k), Load<d2>(lo, s2, k));
      const Lanes n = r.n0 + r.slope * (static_cast<double>(k) + step);
      sum += n * (u * u);
    }
    total += (static_cast<long double>(sum[0]) + sum[1]) + (static_cast<long double>(sum[2]) + sum[3]);
  }
  for (; k < r.count; ++k) {
    const double u = Combination(hi[s0 + d0 * k], lo[s0 + d0 * k], hi[s1 + d1 * k], lo[s1 + d1 * k], hi[s2 + d2 * k],
                                 lo[s2 + d2 * k]);
    const double n = r.n0 + r.slope * static_cast<double>(k);
    total += n * (u * u);
  }
  return total;
}

// The directions of a run are ordered (t_0 > t_1 > t_2 in allan_covariance.cc, a negative t is
// read backwards): −−−, +−−, ++− or +++.
template <typename Kernel>
long double Dispatch(const double* hi, const double* lo, const SecondDifferenceRun& r) {
  const int pattern = (r.direction[0] > 0) + (r.direction[1] > 0) + (r.direction[2] > 0);
  switch (pattern) {
    case 0: return Kernel::template Run<-1, -1, -1>(hi, lo, r);
    case 1: return Kernel::template Run<1, -1, -1>(hi, lo, r);
    case 2: return Kernel::template Run<1, 1, -1>(hi, lo, r);
    default: return Kernel::template Run<1, 1, 1>(hi, lo, r);
  }
}

struct Generic {
  template <int d0, int d1, int d2>
  static long double Run(const double* hi, const double* lo, const SecondDifferenceRun& r) {
    return Body<d0, d1, d2>(hi, lo, r);
  }
};

#if defined(__GNUC__) && defined(__x86_64__)
#define VODOE_LAGS_AVX2 1
struct Avx2 {
  template <int d0, int d1, int d2>
  __attribute__((target("avx2"))) static long double Run(const double* hi, const double* lo,
                                                         const SecondDifferenceRun& r) {
    return Body<d0, d1, d2>(hi, lo, r);
  }
};
#endif

bool HasAvx2() {
#ifdef VODOE_LAGS_AVX2
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
#else
  return false;
#endif
}

}  // namespace

long double CountWeightedSquares(const double* hi, const double* lo, const SecondDifferenceRun& run) {
  if (run.count <= 0) return 0.0L;
#ifdef VODOE_LAGS_AVX2
  if (HasAvx2()) return Dispatch<Avx2>(hi, lo, run);
#endif
  return Dispatch<Generic>(hi, lo, run);
}

}  // namespace vodoe::estimation
