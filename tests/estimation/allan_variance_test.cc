// Checks the Allan-variance estimators against published values (NBS14 1000-point set, Riley /
// NIST SP 1065 p. 108; Stable32 1.60 tables on PHASE.DAT) and against a direct O(N·M)
// cluster-mean implementation written here independently of the cumulative-sum engine.
#include "estimation/allan/allan_variance.h"
#include "estimation/stable32_table.h"
#include "test_paths.h"

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace vodoe::estimation {
namespace {

// The published NBS14 values have 7 significant digits: half a unit of the 7th digit.
constexpr double kSevenDigitRelative = 5e-7;
// Stable32 tables print 5 significant digits.
constexpr double kFiveDigitRelative = 5e-5;
// Cumulative-sum engine versus direct cluster means on random series.
constexpr double kReferenceRelative = 1e-12;

Eigen::VectorXd ReadColumn(const std::string& path, bool skip_header) {
  std::ifstream in = vodoe::testing::OpenForReading(path);
  std::string line;
  std::vector<double> v;
  bool first = true;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    if (first && skip_header) {
      first = false;
      continue;
    }
    first = false;
    v.push_back(std::stod(line));
  }
  return Eigen::Map<Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

Eigen::VectorXd Nbs14() { return ReadColumn(vodoe::testing::Fixture("nbs14/nbs14_1000.csv"), true); }

// Frequency from PHASE.DAT by first differences (τ0 = 1 s).
Eigen::VectorXd PhaseDatFrequency() {
  const Eigen::VectorXd x = ReadColumn(vodoe::testing::Fixture("stable32/phasedat/PHASE.DAT"), false);
  if (x.size() < 2) throw std::runtime_error("stable32/phasedat/PHASE.DAT: fewer than two phase points.");
  return x.tail(x.size() - 1) - x.head(x.size() - 1);
}

// Direct definitions: cluster means of the raw samples, no cumulative sums.
double DirectAvar(const Eigen::VectorXd& y, std::int64_t m, AllanEstimator estimator) {
  const std::int64_t n_samples = y.size();
  auto mean = [&](std::int64_t start) { return y.segment(start, m).mean(); };
  double sum = 0.0;
  std::int64_t terms = 0;
  if (estimator == AllanEstimator::kOverlapping || estimator == AllanEstimator::kNonOverlapping) {
    const std::int64_t stride = estimator == AllanEstimator::kOverlapping ? 1 : m;
    for (std::int64_t k = 0; k + 2 * m <= n_samples; k += stride) {
      const double xi = mean(k + m) - mean(k);  // eq. 2.1
      sum += xi * xi;
      ++terms;
    }
    return sum / (2.0 * static_cast<double>(terms));  // eq. 2.2
  }
  // Modified: average of m consecutive overlapping differences of cluster means, NIST SP 1065 eq. 13
  // written on frequency data.
  for (std::int64_t j = 0; j + 3 * m - 1 <= n_samples; ++j) {
    double inner = 0.0;
    for (std::int64_t i = j; i < j + m; ++i) inner += mean(i + m) - mean(i);
    inner /= static_cast<double>(m);
    sum += inner * inner;
    ++terms;
  }
  return sum / (2.0 * static_cast<double>(terms));
}

TEST(AllanVarianceTest, Nbs14MatchesPublishedAdevOadevMdevToSevenDigits) {
  const Eigen::VectorXd y = Nbs14();
  ASSERT_EQ(y.size(), 1000);
  struct Case {
    AllanEstimator estimator;
    double expected[3];
  };
  const Case cases[] = {
      {AllanEstimator::kNonOverlapping, {2.922319e-01, 9.965736e-02, 3.897804e-02}},
      {AllanEstimator::kOverlapping, {2.922319e-01, 9.159953e-02, 3.241343e-02}},
      {AllanEstimator::kModified, {2.922319e-01, 6.172376e-02, 2.170921e-02}},
  };
  for (const Case& c : cases) {
    AllanOptions options;
    options.estimator = c.estimator;
    options.grid = TauGrid::kExplicit;
    options.taus = {1.0, 10.0, 100.0};
    const AllanResult r = ComputeAllanVariance(y, 1.0, options);
    ASSERT_EQ(r.adev.size(), 3u);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(r.adev[i] / c.expected[i] - 1.0, 0.0, kSevenDigitRelative)
          << AllanEstimatorName(c.estimator) << " tau=" << r.tau[i] << " got " << r.adev[i];
    }
  }
}

TEST(AllanVarianceTest, PhaseDatOctaveMatchesStable32SigmaAndTermCount) {
  const Eigen::VectorXd y = PhaseDatFrequency();
  ASSERT_EQ(y.size(), 1000);
  const std::pair<const char*, AllanEstimator> tables[] = {
      {"phase_dat_adev_octave.txt", AllanEstimator::kNonOverlapping},
      {"phase_dat_oadev_octave.txt", AllanEstimator::kOverlapping},
      {"phase_dat_mdev_octave.txt", AllanEstimator::kModified},
  };
  for (const auto& [file, estimator] : tables) {
    const auto rows = ReadStable32(vodoe::testing::Fixture(std::string("stable32/phasedat/") + file));
    ASSERT_EQ(rows.size(), 8u) << file;
    std::vector<std::int64_t> m;
    for (const auto& row : rows) m.push_back(row.af);
    const AllanResult r = ComputeAllanVarianceAt(y, 1.0, estimator, m);
    for (std::size_t i = 0; i < rows.size(); ++i) {
      EXPECT_NEAR(r.adev[i] / rows[i].sigma - 1.0, 0.0, kFiveDigitRelative) << file << " AF " << rows[i].af;
      EXPECT_EQ(r.n[i], rows[i].n) << file << " AF " << rows[i].af;
    }
  }
}

TEST(AllanVarianceTest, AgreesWithDirectClusterMeansOnRandomSeries) {
  std::mt19937_64 rng(20261213);
  std::normal_distribution<double> normal;
  const Eigen::Index n = 3000;
  // White noise with an offset, and white plus a random walk plus a ramp (non-stationary).
  Eigen::VectorXd white(n), mixed(n);
  double walk = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    white[i] = 5.0 + normal(rng);
    walk += 0.05 * normal(rng);
    mixed[i] = 0.3 * normal(rng) + walk + 1e-4 * static_cast<double>(i);
  }
  const std::vector<std::int64_t> m = {1, 2, 3, 7, 16, 50, 333, 999};
  for (const Eigen::VectorXd* y : {&white, &mixed}) {
    for (const AllanEstimator e :
         {AllanEstimator::kOverlapping, AllanEstimator::kNonOverlapping, AllanEstimator::kModified}) {
      const AllanResult r = ComputeAllanVarianceAt(*y, 1.0, e, m);
      for (std::size_t i = 0; i < m.size(); ++i) {
        const double direct = DirectAvar(*y, m[i], e);
        EXPECT_NEAR(r.avar[i] / direct - 1.0, 0.0, kReferenceRelative)
            << AllanEstimatorName(e) << " m=" << m[i];
      }
    }
  }
}

TEST(AllanVarianceTest, ModifiedAgreesWithDirectDefinitionOnLongSeries) {
  // Long enough for the four-block sliding sums of the modified estimator (n > 4 · 1024).
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal;
  Eigen::VectorXd y(20000);
  double walk = 0.0;
  for (Eigen::Index i = 0; i < y.size(); ++i) {
    walk += 0.01 * normal(rng);
    y[i] = normal(rng) + walk;
  }
  const std::vector<std::int64_t> m = {1, 2, 5, 13, 1500, 4096};
  const AllanResult r = ComputeAllanVarianceAt(y, 1.0, AllanEstimator::kModified, m);
  for (std::size_t i = 0; i < m.size(); ++i) {
    if (m[i] > 13) continue;  // the direct sum is O(N·m²)
    EXPECT_NEAR(r.avar[i] / DirectAvar(y, m[i], AllanEstimator::kModified) - 1.0, 0.0, kReferenceRelative) << m[i];
  }
  // Large m (blocks of m steps): the same definition summed directly, O(n·m), on plain prefix
  // sums of the raw samples (no mean removal, no sliding window); 1e-10 for their rounding.
  for (std::size_t i = 4; i < m.size(); ++i) {
    const std::int64_t mi = m[i];
    const Eigen::Index n = y.size() - 3 * mi + 2;
    Eigen::VectorXd c(y.size() + 1);
    c[0] = 0.0;
    for (Eigen::Index k = 0; k < y.size(); ++k) c[k + 1] = c[k] + y[k];  // plain prefix sums
    double sum = 0.0;
    for (Eigen::Index j = 0; j < n; ++j) {
      double inner = 0.0;
      for (Eigen::Index q = j; q < j + mi; ++q) inner += (c[q + 2 * mi] - c[q + mi]) - (c[q + mi] - c[q]);
      sum += inner * inner;
    }
    const double md = static_cast<double>(mi);
    EXPECT_NEAR(r.avar[i] / (sum / (2.0 * md * md * md * md * n)) - 1.0, 0.0, 1e-10) << mi;
  }
}

// Long enough (2^21 samples, octave m up to 2^20) to run the banded sweep of the large
// averaging factors, checked against the plain second difference of the phase, one τ at a time.
TEST(AllanVarianceTest, BandedSweepOfLargeFactorsAgreesWithAPlainSecondDifferenceLoop) {
  constexpr double kRelativeTolerance = 1e-12;
  const std::int64_t length = std::int64_t{1} << 21;
  std::mt19937_64 rng(20261213);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::VectorXd y(length);
  double walk = 0.0;
  for (std::int64_t i = 0; i < length; ++i) {
    walk += 1e-3 * normal(rng);
    y[i] = 0.5 + normal(rng) + walk;  // offset, white and rate random walk
  }
  const AllanResult r = ComputeAllanVariance(y, 1.0, AllanOptions{});
  ASSERT_GE(r.m.back(), std::int64_t{1} << 19);
  // x_k = sum of the first k samples (τ0 = 1 s); the constant offset cancels in the difference.
  std::vector<long double> x(static_cast<std::size_t>(length) + 1, 0.0L);
  for (std::int64_t i = 0; i < length; ++i) x[static_cast<std::size_t>(i) + 1] = x[static_cast<std::size_t>(i)] + y[i];
  for (std::size_t j = 0; j < r.m.size(); ++j) {
    const std::int64_t m = r.m[j];
    const std::int64_t terms = length - 2 * m + 1;
    long double sum = 0.0L;
    for (std::int64_t k = 0; k < terms; ++k) {
      const long double d = x[static_cast<std::size_t>(k + 2 * m)] - 2.0L * x[static_cast<std::size_t>(k + m)] +
                            x[static_cast<std::size_t>(k)];
      sum += d * d;
    }
    const double expected = static_cast<double>(sum / (2.0L * m * m * terms));
    EXPECT_NEAR(r.avar[j], expected, kRelativeTolerance * expected) << "m = " << m;
    EXPECT_EQ(r.n[j], terms) << "m = " << m;
  }
}

TEST(AllanVarianceTest, TauIsMOverRateAndVarianceScalesWithRate) {
  const Eigen::VectorXd y = Nbs14();
  const AllanResult a = ComputeAllanVariance(y, 1.0);
  const AllanResult b = ComputeAllanVariance(y, 15.0);
  ASSERT_EQ(a.m, b.m);
  for (std::size_t i = 0; i < a.m.size(); ++i) {
    EXPECT_DOUBLE_EQ(b.tau[i], static_cast<double>(a.m[i]) / 15.0);
    EXPECT_DOUBLE_EQ(a.avar[i], b.avar[i]);  // rate-type data: the variance depends on m only
  }
}

TEST(AllanVarianceTest, TimeSeriesAxisOverloadUsesTheColumnAndNamesItInErrors) {
  TimeSeries ts{.rate_hz = 1.0, .samples = Eigen::MatrixXd(1000, 2), .names = {"x", "y"}};
  ts.samples.col(0) = Nbs14();
  ts.samples.col(1) = Eigen::VectorXd::Ones(1000);
  ts.samples(7, 1) = std::nan("");
  EXPECT_EQ(ComputeAllanVariance(ts, 0).avar, ComputeAllanVariance(ts.samples.col(0), 1.0).avar);
  try {
    ComputeAllanVariance(ts, 1);
    FAIL() << "NaN accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("y: Sample 7", 0), 0u) << e.what();
  }
  EXPECT_THROW(ComputeAllanVariance(ts, 2), std::invalid_argument);
}

TEST(AllanVarianceTest, GridsHaveTheDocumentedAveragingFactors) {
  AllanOptions o;
  EXPECT_EQ(AveragingFactors(1000, 1.0, o), (std::vector<std::int64_t>{1, 2, 4, 8, 16, 32, 64, 128, 256}));  // m ≤ N/2
  o.grid = TauGrid::kDecade;
  EXPECT_EQ(AveragingFactors(1000, 1.0, o), (std::vector<std::int64_t>{1, 2, 4, 10, 20, 40, 100, 200, 400}));
  o.grid = TauGrid::kAll;
  EXPECT_EQ(AveragingFactors(9, 1.0, o).size(), 4u);
  o.estimator = AllanEstimator::kModified;
  EXPECT_EQ(AveragingFactors(9, 1.0, o).back(), 3);  // n = 9 - 3·3 + 2 = 2 terms
  o.grid = TauGrid::kExplicit;
  o.taus = {0.5, 0.2, 0.5};
  EXPECT_EQ(AveragingFactors(1000, 10.0, o), (std::vector<std::int64_t>{2, 5}));
}

TEST(AllanVarianceTest, BadInputIsRejectedWithTheValueAndPlace) {
  Eigen::VectorXd y = Eigen::VectorXd::Ones(100);
  y[42] = std::nan("");
  try {
    ComputeAllanVariance(y, 10.0);
    FAIL() << "NaN accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("Sample 42"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ComputeAllanVariance(Eigen::VectorXd::Ones(100), 0.0), std::invalid_argument);
  EXPECT_THROW(ComputeAllanVariance(Eigen::VectorXd::Ones(1), 1.0), std::invalid_argument);
  EXPECT_THROW(ComputeAllanVariance(Eigen::VectorXd(), 1.0), std::invalid_argument);
  AllanOptions o;
  o.grid = TauGrid::kExplicit;
  o.taus = {60.0};
  EXPECT_THROW(ComputeAllanVariance(Eigen::VectorXd::Ones(100), 1.0, o), std::invalid_argument);
  EXPECT_THROW(ParseTauGrid("1,abc", o), std::invalid_argument);
  EXPECT_THROW(ParseAllanEstimator("totdev"), std::invalid_argument);
}

// Samples beyond ~1e150 overflow the plain sums of squares: they are accumulated scaled by a
// power of two and give the variance of the unscaled series exactly scaled; a variance beyond the
// range of a double (samples of ±1e308) is an error naming tau, never an inf result.
TEST(AllanVarianceTest, HugeSamplesAreScaledAndOverflowingVariancesRefused) {
  Eigen::VectorXd y(4000);
  for (Eigen::Index i = 0; i < y.size(); ++i) y[i] = std::sin(0.37 * static_cast<double>(i * i % 1013));
  const AllanResult unit = ComputeAllanVariance(y, 10.0);
  const double scale = std::ldexp(1.0, 500);  // ~3.3e150: the sums of D² overflow at large m unscaled
  const AllanResult big = ComputeAllanVariance(y * scale, 10.0);
  ASSERT_EQ(big.avar.size(), unit.avar.size());
  for (std::size_t l = 0; l < unit.avar.size(); ++l) {
    ASSERT_TRUE(std::isfinite(big.avar[l]));
    EXPECT_NEAR(big.adev[l] / scale, unit.adev[l], 1e-12 * unit.adev[l]);
  }
  Eigen::VectorXd extreme(1000);
  for (Eigen::Index i = 0; i < extreme.size(); ++i) extreme[i] = (i % 2 == 0 ? 1e308 : -1e308);
  for (const AllanEstimator e : {AllanEstimator::kOverlapping, AllanEstimator::kNonOverlapping, AllanEstimator::kModified}) {
    AllanOptions o;
    o.estimator = e;
    try {
      ComputeAllanVariance(extreme, 1.0, o);
      FAIL() << "an overflowing Allan variance was returned";
    } catch (const std::invalid_argument& err) {
      EXPECT_NE(std::string(err.what()).find("is beyond the range of a double"), std::string::npos) << err.what();
    }
  }
}

}  // namespace
}  // namespace vodoe::estimation
