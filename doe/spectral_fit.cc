#include "doe/spectral_fit.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "estimation/allan/allan_variance.h"
#include "estimation/spectral/pooled_psd.h"
#include "sim/vo_error/spectral_error.h"

namespace vodoe::doe {
namespace {

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double SampleVariance(const std::vector<double>& v) {
  if (v.size() < 2) return 0.0;
  double mean = 0.0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  double ss = 0.0;
  for (double x : v) ss += (x - mean) * (x - mean);
  return ss / static_cast<double>(v.size() - 1);
}

}  // namespace

double LogAllanLevel(const Eigen::MatrixX3d& error, double rate_hz) {
  const std::int64_t n = error.rows();
  std::vector<std::int64_t> m;
  for (std::int64_t k = 1; 8 * k <= n; k *= 2) m.push_back(k);
  if (m.empty()) throw std::invalid_argument("a series of " + std::to_string(n) + " samples is too short for its Allan level");
  double sum = 0.0;
  int count = 0;
  for (int a = 0; a < 3; ++a) {
    const estimation::AllanResult r =
        estimation::ComputeAllanVarianceAt(error.col(a), rate_hz, estimation::AllanEstimator::kOverlapping, m);
    for (double v : r.avar) {
      sum += std::log(std::max(v, 1e-300));
      ++count;
    }
  }
  return sum / count;
}

SpectralCell FitSpectralCell(const std::vector<const IngestedFlight*>& trials, const std::map<std::string, std::string>& levels,
                             const SpectralFitOptions& options) {
  if (trials.empty()) throw std::invalid_argument("a spectral cell needs at least one logged flight");
  SpectralCell cell;
  cell.levels = levels;
  std::vector<double> rates, durations;
  for (const IngestedFlight* f : trials) {
    if (f->analysed_error.rows() < 64) {
      throw std::invalid_argument("flight '" + f->name + "' has " + std::to_string(f->analysed_error.rows()) +
                                  " analysed samples; the spectral model needs at least 64 per flight");
    }
    rates.push_back(f->rate_hz);
    durations.push_back(static_cast<double>(f->analysed_error.rows() - 1) / f->rate_hz);
  }
  for (int a = 0; a < 3; ++a) {
    std::vector<Eigen::VectorXd> series;
    for (const IngestedFlight* f : trials) series.push_back(f->analysed_error.col(a));
    const estimation::PooledPsd psd = estimation::EstimatePooledPsd(series, rates, options.bins_per_decade);
    if (a == 0) cell.model.frequencies = psd.frequencies;
    // A bin of exactly zero power (a constant axis) would make log S undefined: floor it far below
    // the rest, where it adds nothing to any Allan variance.
    const double floor = *std::max_element(psd.psd.begin(), psd.psd.end()) * 1e-12;
    std::vector<double>& out = cell.model.psd[static_cast<std::size_t>(a)];
    for (double p : psd.psd) out.push_back(std::max(p, floor > 0.0 ? floor : 1e-30));
  }
  cell.model.Validate();
  cell.logged_flights = static_cast<int>(trials.size());
  cell.logged_duration = Median(durations);
  cell.logged_rate = Median(rates);

  // The flight-to-flight variation per axis and τ (the header): L = ln σ²(τ) at the octave
  // m ≤ n/8 of the shortest trial, its spread between the trials against the model's own.
  const IngestedFlight* shortest = *std::min_element(trials.begin(), trials.end(), [](const IngestedFlight* p, const IngestedFlight* q) {
    return p->analysed_error.rows() < q->analysed_error.rows();
  });
  std::vector<std::int64_t> m;
  for (std::int64_t k = 1; 8 * k <= shortest->analysed_error.rows(); k *= 2) m.push_back(k);
  const std::size_t points = m.size();
  auto log_avar = [&](const Eigen::MatrixX3d& e, double rate, int a) {
    const estimation::AllanResult r = estimation::ComputeAllanVarianceAt(e.col(a), rate, estimation::AllanEstimator::kOverlapping, m);
    std::vector<double> out;
    for (double v : r.avar) out.push_back(std::log(std::max(v, 1e-300)));
    return out;
  };
  const double n = static_cast<double>(trials.size());
  std::array<std::vector<double>, 3> between, sampling;
  for (int a = 0; a < 3; ++a) {
    std::vector<std::vector<double>> real(points);
    for (const IngestedFlight* f : trials) {
      const std::vector<double> l = log_avar(f->analysed_error, f->rate_hz, a);
      for (std::size_t i = 0; i < points; ++i) real[i].push_back(l[i]);
    }
    between[static_cast<std::size_t>(a)].resize(points);
    sampling[static_cast<std::size_t>(a)].assign(points, 0.0);
    for (std::size_t i = 0; i < points; ++i) between[static_cast<std::size_t>(a)][i] = SampleVariance(real[i]);
  }
  for (std::size_t j = 0; j < trials.size(); ++j) {
    std::array<std::vector<std::vector<double>>, 3> copies;
    for (auto& c : copies) c.assign(points, {});
    for (int s = 0; s < options.calibration_flights; ++s) {
      sim::StreamKey key;
      key.seed = options.seed;
      key.design_point = static_cast<std::uint32_t>(j);
      key.replicate = static_cast<std::uint32_t>(s);
      key.stream = sim::StreamId::kSpectralError;
      const Eigen::MatrixX3d e = sim::GenerateSpectralError(cell.model, trials[j]->rate_hz, trials[j]->analysed_error.rows(), key);
      for (int a = 0; a < 3; ++a) {
        const std::vector<double> l = log_avar(e, trials[j]->rate_hz, a);
        for (std::size_t i = 0; i < points; ++i) copies[static_cast<std::size_t>(a)][i].push_back(l[i]);
      }
    }
    for (int a = 0; a < 3; ++a) {
      for (std::size_t i = 0; i < points; ++i) sampling[static_cast<std::size_t>(a)][i] += SampleVariance(copies[static_cast<std::size_t>(a)][i]) / n;
    }
  }
  // Nodes at the first, middle and last τ, at the frequency an Allan variance at τ weighs most
  // (0.37/τ); each node takes the mean excess variance of the τ nearest to it. The predictive
  // variance of a new flight adds the uncertainty of the cell's mean from n trials: s²(1 + 1/n)
  // + V_sampling/n, on the log-amplitude scale (ln σ² = 2u: variances / 4).
  std::vector<std::size_t> node_index = {0};
  if (points >= 3) node_index.push_back((points - 1) / 2);
  if (points >= 2) node_index.push_back(points - 1);
  for (std::size_t b : node_index) cell.model.variation_frequencies.push_back(0.37 * shortest->rate_hz / static_cast<double>(m[b]));
  std::reverse(cell.model.variation_frequencies.begin(), cell.model.variation_frequencies.end());  // increasing f
  // Pooled over the three axes: a trial that relocalised or lost track is off on every axis, and
  // 3(n − 1) degrees of freedom steady the estimate that n − 1 per axis would not.
  std::vector<double> sd, sampling_sd;
  for (std::size_t b = 0; b < node_index.size(); ++b) {
    double excess = 0.0, noise = 0.0;
    int count = 0;
    for (int a = 0; a < 3; ++a) {
      for (std::size_t i = 0; i < points; ++i) {
        std::size_t nearest = 0;
        for (std::size_t c = 1; c < node_index.size(); ++c) {
          const auto d = [&](std::size_t x) { return x > i ? x - i : i - x; };
          if (d(node_index[c]) < d(node_index[nearest])) nearest = c;
        }
        if (nearest != b) continue;
        const double v_real = between[static_cast<std::size_t>(a)][i], v_sim = sampling[static_cast<std::size_t>(a)][i];
        excess += trials.size() >= 2 ? std::max(0.0, v_real - v_sim) / 4.0 : 0.0;
        noise += v_sim / 4.0;
        ++count;
      }
    }
    excess /= count;
    noise /= count;
    sd.push_back(std::sqrt(excess * (1.0 + 1.0 / n) + noise / n));
    sampling_sd.push_back(std::sqrt(noise));
  }
  std::reverse(sd.begin(), sd.end());
  std::reverse(sampling_sd.begin(), sampling_sd.end());
  for (auto& axis : cell.model.variation_sd) axis = sd;
  cell.model.variation_dof = trials.size() >= 2 ? static_cast<int>(trials.size()) - 1 : 0;
  // The sampling spread takes the scale's uncertainty too (sim/vo_error/spectral_error.h): the
  // n − 1 degrees of freedom are those of the trials' whole spread, sampling included.
  if (cell.model.variation_dof > 0) {
    for (auto& axis : cell.model.variation_sampling_sd) axis = sampling_sd;
    cell.model.variation_sampling_duration = cell.logged_duration;
  }
  cell.model.Validate();
  return cell;
}

}  // namespace vodoe::doe
