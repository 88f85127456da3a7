#include "estimation/spectral/pooled_psd.h"

#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>

#include <unsupported/Eigen/FFT>

namespace vodoe::estimation {
namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

PooledPsd EstimatePooledPsd(const std::vector<Eigen::VectorXd>& series, const std::vector<double>& rates,
                            int bins_per_decade) {
  if (series.empty()) throw std::invalid_argument("the PSD needs at least one series");
  if (series.size() != rates.size()) {
    throw std::invalid_argument("the PSD needs one rate per series: " + std::to_string(series.size()) + " series, " +
                                std::to_string(rates.size()) + " rates");
  }
  if (bins_per_decade < 1) throw std::invalid_argument("bins_per_decade must be at least 1");
  struct Ordinate {
    double f, p;
  };
  std::vector<Ordinate> all;
  double f_low = INFINITY, f_high = 0.0;
  Eigen::FFT<double> fft;
  for (std::size_t s = 0; s < series.size(); ++s) {
    const Eigen::VectorXd& x = series[s];
    const double fs = rates[s];
    if (!(fs > 0.0) || !std::isfinite(fs)) {
      throw std::invalid_argument("series " + std::to_string(s) + " has rate " + std::to_string(fs) + " Hz");
    }
    if (x.size() < 16) {
      throw std::invalid_argument("series " + std::to_string(s) + " has " + std::to_string(x.size()) +
                                  " samples; the PSD needs at least 16");
    }
    if (!x.allFinite()) throw std::invalid_argument("series " + std::to_string(s) + " has a non-finite value");
    const Eigen::Index length = x.size() - 1;
    std::vector<double> d(static_cast<std::size_t>(length));
    double mean = 0.0;
    for (Eigen::Index j = 0; j < length; ++j) mean += (d[static_cast<std::size_t>(j)] = x[j + 1] - x[j]);
    mean /= static_cast<double>(length);
    double w2 = 0.0;
    for (Eigen::Index j = 0; j < length; ++j) {
      const double w = std::pow(std::sin(kPi * (static_cast<double>(j) + 0.5) / static_cast<double>(length)), 2);
      d[static_cast<std::size_t>(j)] = w * (d[static_cast<std::size_t>(j)] - mean);
      w2 += w * w;
    }
    std::vector<std::complex<double>> spectrum;
    fft.fwd(spectrum, d);
    // k = 1 is kept though biased where the spectrum is flat at the lowest frequencies: there the
    // differenced power is O(1/L) and the taper's main lobe fills it from k = 0 and 2 (13× too
    // high on white noise), while on red spectra, as VIO errors are there, it is close (a random
    // walk: 0.8×) and without it the table would be held flat below 2/T, too low for a red error
    // (the held-out coverage of tests/doe/predictive_check_test.cc fell by 3–5 points).
    for (Eigen::Index k = 1; 2 * k <= length; ++k) {
      const double f = static_cast<double>(k) * fs / static_cast<double>(length);
      const double pd = std::norm(spectrum[static_cast<std::size_t>(k)]) / (fs * w2);
      const double gain = 4.0 * std::pow(std::sin(kPi * f / fs), 2);
      all.push_back({f, pd / gain});
      f_low = std::min(f_low, f);
      f_high = std::max(f_high, f);
    }
  }
  const double decades = std::log10(f_high / f_low);
  const int bins = std::max(1, static_cast<int>(std::ceil(decades * bins_per_decade + 1e-9)));
  std::vector<double> sum_p(static_cast<std::size_t>(bins), 0.0), sum_logf(static_cast<std::size_t>(bins), 0.0);
  std::vector<int> count(static_cast<std::size_t>(bins), 0);
  for (const Ordinate& o : all) {
    int b = static_cast<int>(std::floor(std::log10(o.f / f_low) * bins_per_decade));
    b = std::min(std::max(b, 0), bins - 1);
    sum_p[static_cast<std::size_t>(b)] += o.p;
    sum_logf[static_cast<std::size_t>(b)] += std::log(o.f);
    ++count[static_cast<std::size_t>(b)];
  }
  PooledPsd out;
  for (int b = 0; b < bins; ++b) {
    const int c = count[static_cast<std::size_t>(b)];
    if (c == 0) continue;
    out.frequencies.push_back(std::exp(sum_logf[static_cast<std::size_t>(b)] / c));
    out.psd.push_back(sum_p[static_cast<std::size_t>(b)] / c);
    out.ordinates.push_back(c);
  }
  return out;
}

}  // namespace vodoe::estimation
