#include "sim/vo_error/spectral_error.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>

#include <unsupported/Eigen/FFT>

namespace vodoe::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string Number(double v) {
  std::string s = std::to_string(v);
  return s;
}

// The smallest 2^a 3^b 5^c ≥ n: sizes kissfft transforms fastest.
Eigen::Index FftSize(Eigen::Index n) {
  for (Eigen::Index m = n;; ++m) {
    Eigen::Index r = m;
    for (Eigen::Index p : {2, 3, 5}) {
      while (r % p == 0) r /= p;
    }
    if (r == 1) return m;
  }
}

}  // namespace

void SpectralErrorModel::Validate() const {
  if (frequencies.empty()) throw std::invalid_argument("the spectral model has no frequencies");
  for (std::size_t i = 0; i < frequencies.size(); ++i) {
    if (!(frequencies[i] > 0.0) || !std::isfinite(frequencies[i])) {
      throw std::invalid_argument("frequency " + std::to_string(i) + " is " + Number(frequencies[i]) +
                                  " Hz; frequencies must be finite and > 0");
    }
    if (i > 0 && !(frequencies[i] > frequencies[i - 1])) {
      throw std::invalid_argument("frequencies must increase: " + Number(frequencies[i]) + " Hz follows " +
                                  Number(frequencies[i - 1]) + " Hz");
    }
  }
  static const char* kAxes[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    if (psd[static_cast<std::size_t>(a)].size() != frequencies.size()) {
      throw std::invalid_argument(std::string("psd.") + kAxes[a] + " has " +
                                  std::to_string(psd[static_cast<std::size_t>(a)].size()) + " values for " +
                                  std::to_string(frequencies.size()) + " frequencies");
    }
    for (std::size_t i = 0; i < frequencies.size(); ++i) {
      const double s = psd[static_cast<std::size_t>(a)][i];
      if (!(s > 0.0) || !std::isfinite(s)) {
        throw std::invalid_argument(std::string("psd.") + kAxes[a] + "[" + std::to_string(i) + "] is " + Number(s) +
                                    "; a PSD value must be finite and > 0");
      }
    }
  }
  for (std::size_t i = 0; i < variation_frequencies.size(); ++i) {
    if (!(variation_frequencies[i] > 0.0) || !std::isfinite(variation_frequencies[i]) ||
        (i > 0 && !(variation_frequencies[i] > variation_frequencies[i - 1]))) {
      throw std::invalid_argument("flight_to_flight.frequencies must be finite, > 0 and increasing: entry " +
                                  std::to_string(i) + " is " + Number(variation_frequencies[i]));
    }
  }
  if (variation_dof < 0 || variation_dof > 1000) {
    throw std::invalid_argument("flight_to_flight.dof is " + std::to_string(variation_dof) + "; it must lie in 0 … 1000");
  }
  for (int a = 0; a < 3; ++a) {
    const std::vector<double>& sd = variation_sd[static_cast<std::size_t>(a)];
    if (sd.size() != variation_frequencies.size()) {
      throw std::invalid_argument(std::string("flight_to_flight.sd.") + kAxes[a] + " has " + std::to_string(sd.size()) +
                                  " values for " + std::to_string(variation_frequencies.size()) + " frequencies");
    }
    for (std::size_t i = 0; i < sd.size(); ++i) {
      if (!(sd[i] >= 0.0) || !std::isfinite(sd[i])) {
        throw std::invalid_argument(std::string("flight_to_flight.sd.") + kAxes[a] + "[" + std::to_string(i) + "] is " +
                                    Number(sd[i]) + "; it must be finite and >= 0");
      }
    }
  }
  bool sampling = false;
  for (const auto& s : variation_sampling_sd) sampling = sampling || !s.empty();
  if (!sampling) return;
  if (!(variation_sampling_duration > 0.0) || !std::isfinite(variation_sampling_duration)) {
    throw std::invalid_argument("flight_to_flight.sampling_duration is " + Number(variation_sampling_duration) +
                                "; with sampling_sd it must be finite and > 0 s");
  }
  for (int a = 0; a < 3; ++a) {
    const std::vector<double>& s = variation_sampling_sd[static_cast<std::size_t>(a)];
    if (s.size() != variation_frequencies.size()) {
      throw std::invalid_argument(std::string("flight_to_flight.sampling_sd.") + kAxes[a] + " has " + std::to_string(s.size()) +
                                  " values for " + std::to_string(variation_frequencies.size()) + " frequencies");
    }
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (!(s[i] >= 0.0) || !std::isfinite(s[i])) {
        throw std::invalid_argument(std::string("flight_to_flight.sampling_sd.") + kAxes[a] + "[" + std::to_string(i) +
                                    "] is " + Number(s[i]) + "; it must be finite and >= 0");
      }
    }
  }
}

double SpectralErrorModel::PsdAt(int axis, double f) const {
  const std::vector<double>& s = psd[static_cast<std::size_t>(axis)];
  if (f <= frequencies.front()) return s.front();
  if (f >= frequencies.back()) return s.back();
  const auto hi = std::upper_bound(frequencies.begin(), frequencies.end(), f);
  const std::size_t j = static_cast<std::size_t>(hi - frequencies.begin());
  const double w = std::log(f / frequencies[j - 1]) / std::log(frequencies[j] / frequencies[j - 1]);
  return std::exp((1.0 - w) * std::log(s[j - 1]) + w * std::log(s[j]));
}

namespace {
// The node interval and weight of f: u(f) = (1 − w) u_lo + w u_hi.
void NodeWeights(const std::vector<double>& nodes, double f, std::size_t& lo, std::size_t& hi, double& w) {
  if (f <= nodes.front()) {
    lo = hi = 0;
    w = 0.0;
  } else if (f >= nodes.back()) {
    lo = hi = nodes.size() - 1;
    w = 0.0;
  } else {
    hi = static_cast<std::size_t>(std::upper_bound(nodes.begin(), nodes.end(), f) - nodes.begin());
    lo = hi - 1;
    w = std::log(f / nodes[lo]) / std::log(nodes[hi] / nodes[lo]);
  }
}
}  // namespace

double VariationAt(const SpectralErrorModel& m, const std::vector<double>& values, double f) {
  if (m.variation_frequencies.empty()) return 0.0;
  std::size_t lo, hi;
  double w;
  NodeWeights(m.variation_frequencies, f, lo, hi, w);
  return (1.0 - w) * values[lo] + w * values[hi];
}

double VariationVariance(const SpectralErrorModel& m, int axis, double f) {
  if (m.variation_frequencies.empty()) return 0.0;
  std::size_t lo, hi;
  double w;
  NodeWeights(m.variation_frequencies, f, lo, hi, w);
  const std::vector<double>& sd = m.variation_sd[static_cast<std::size_t>(axis)];
  if (lo == hi) return sd[lo] * sd[lo];
  return (1.0 - w) * (1.0 - w) * sd[lo] * sd[lo] + w * w * sd[hi] * sd[hi];
}

Eigen::MatrixX3d GenerateSpectralError(const SpectralErrorModel& m, double rate, Eigen::Index n, const StreamKey& key) {
  if (!(rate > 0.0) || !std::isfinite(rate)) throw std::invalid_argument("the spectral error needs a rate > 0 Hz");
  Eigen::MatrixX3d out = Eigen::MatrixX3d::Zero(n, 3);
  if (n <= 0) return out;
  // This flight's log-amplitude at each node, axis by axis.
  StreamKey variation_key = key;
  variation_key.substream = 0;
  RandomStream variation_rng(variation_key);
  double w = 1.0;  // the flight's χ² scale draw ν/χ²_ν (the header)
  if (m.variation_dof > 0 && !m.variation_frequencies.empty()) {
    double chi2 = 0.0;
    for (int i = 0; i < m.variation_dof; ++i) chi2 += std::pow(variation_rng.Normal(), 2);
    w = static_cast<double>(m.variation_dof) / std::max(chi2, 1e-12);
  }
  const double sampling_share =
      m.variation_sampling_duration > 0.0 ? m.variation_sampling_duration * rate / static_cast<double>(n) : 0.0;  // T_0/T
  std::array<std::vector<double>, 3> node_values;
  for (int a = 0; a < 3; ++a) {
    const std::vector<double>& sd = m.variation_sd[static_cast<std::size_t>(a)];
    const std::vector<double>& ss = m.variation_sampling_sd[static_cast<std::size_t>(a)];
    for (std::size_t i = 0; i < sd.size(); ++i) {
      const double sampling = ss.empty() ? 0.0 : ss[i] * ss[i] * sampling_share;
      const double variance = std::max(0.0, w * sd[i] * sd[i] + (w - 1.0) * sampling);
      node_values[static_cast<std::size_t>(a)].push_back(std::sqrt(variance) * variation_rng.Normal());
    }
  }

  const Eigen::Index size = FftSize(std::max<Eigen::Index>(2 * n, 8));
  const double df = rate / static_cast<double>(size);
  Eigen::FFT<double> fft;
  std::vector<std::complex<double>> spectrum(static_cast<std::size_t>(size));
  std::vector<std::complex<double>> series;
  for (int a = 0; a < 3; ++a) {
    StreamKey axis_key = key;
    axis_key.substream = static_cast<std::uint32_t>(1 + a);
    RandomStream rng(axis_key);
    std::fill(spectrum.begin(), spectrum.end(), std::complex<double>(0.0, 0.0));
    // Hermitian spectrum: c_k and c_{M−k} = conj(c_k); the inverse transform is then real and
    // x_j = Σ_k c_k e^{2πi jk/M} (Eigen's inverse divides by M, undone below).
    for (Eigen::Index k = 1; 2 * k <= size; ++k) {
      const double f = static_cast<double>(k) * df;
      const double gain = std::exp(2.0 * VariationAt(m, node_values[static_cast<std::size_t>(a)], f) -
                                   2.0 * VariationVariance(m, a, f));
      const double power = m.PsdAt(a, f) * gain * df;  // two-sided: the ±f pair carries 2 S Δf
      if (2 * k == size) {
        spectrum[static_cast<std::size_t>(k)] = std::sqrt(power) * rng.Normal();
      } else {
        const double re = rng.Normal(), im = rng.Normal();
        const std::complex<double> c = std::sqrt(power / 2.0) * std::complex<double>(re, im);
        spectrum[static_cast<std::size_t>(k)] = c;
        spectrum[static_cast<std::size_t>(size - k)] = std::conj(c);
      }
    }
    fft.inv(series, spectrum);
    const double scale = static_cast<double>(size);
    for (Eigen::Index j = 0; j < n; ++j) out(j, a) = scale * series[static_cast<std::size_t>(j)].real();
  }
  return out;
}

double SpectralAllanVariance(const SpectralErrorModel& m, int axis, double tau, double rate) {
  const double h = 1.0 / rate;
  const double mm = std::max(1.0, std::round(tau * rate));
  const double t = mm * h;
  const double nyquist = rate / 2.0;
  // The integrand oscillates with period 1/τ in f and the PSD spans decades: a log grid from far
  // below 1/τ (where it grows as f⁴ S) plus a linear grid fine against 1/τ up to Nyquist.
  const double f_low = std::min(m.frequencies.front(), 1.0 / t) * 1e-3;
  std::vector<double> grid;
  for (double f = f_low; f < 0.05 / t && f < nyquist; f *= 1.02) grid.push_back(f);
  const double step = std::min(0.01 / t, nyquist / 2000.0);
  for (double f = std::max(f_low, grid.empty() ? f_low : grid.back()); f < nyquist; f += step) grid.push_back(f);
  grid.push_back(nyquist);
  auto integrand = [&](double f) {
    const double a = std::sin(kPi * f * t), b = mm * std::sin(kPi * f * h);
    const double a2 = a * a;
    return m.PsdAt(axis, f) * a2 * a2 / (b * b);
  };
  double sum = 0.0;
  double prev_f = grid.front(), prev_v = integrand(prev_f);
  for (std::size_t i = 1; i < grid.size(); ++i) {
    const double v = integrand(grid[i]);
    sum += 0.5 * (v + prev_v) * (grid[i] - prev_f);
    prev_f = grid[i];
    prev_v = v;
  }
  return 4.0 * sum;
}

}  // namespace vodoe::sim
