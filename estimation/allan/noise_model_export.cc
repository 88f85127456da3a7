#include "estimation/allan/noise_model_export.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace vodoe::estimation {

namespace {

std::string Number(double v) {
  if (!std::isfinite(v)) return ".nan";
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

void Validate(const std::vector<AxisNoiseModel>& axes, double rate_hz) {
  if (axes.empty()) throw std::invalid_argument("A noise-model export needs at least one axis.");
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) {
    std::ostringstream msg;
    msg << "The noise-model export got the sample rate " << rate_hz << " Hz; it must be a positive number.";
    throw std::invalid_argument(msg.str());
  }
  for (const auto& a : axes) {
    bool plain = !a.axis.empty();
    for (const char c : a.axis) {
      plain = plain && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-');
    }
    if (!plain) {
      throw std::invalid_argument("The axis name '" + a.axis +
                                  "' is not a plain YAML key; use letters, digits, '_' or '-'.");
    }
  }
}

}  // namespace

std::string NoiseModelYaml(const std::vector<AxisNoiseModel>& axes, double rate_hz) {
  Validate(axes, rate_hz);
  std::ostringstream out;
  out << "# Noise terms fitted by vodoe allan (estimation/allan/noise_fit.h).\n"
      << "noise_model:\n"
      << "  rate_hz: " << Number(rate_hz) << "\n"
      << "  psd: \"one-sided S(f) of eq. 2.19 with eq. 2.4's factor 4 (IEEE 952): S = N^2 gives avar N^2/tau\"\n"
      << "  model: " << NoiseModelName(axes.front().fit.model) << "\n"
      << "  axes:\n";
  for (const auto& a : axes) {
    const NoiseTerms& t = a.fit.terms;
    out << "    " << a.axis << ": {N: " << Number(t.n) << ", K: " << Number(t.k) << ", T_B: " << Number(t.t_b)
        << ", Q_B: " << Number(t.q_b) << ", R: " << Number(t.r) << "}\n";
  }
  return out.str();
}

std::string KalibrImuYaml(const std::vector<AxisNoiseModel>& axes, double rate_hz) {
  Validate(axes, rate_hz);
  std::ostringstream out;
  out << "# Kalibr-style summary of the noise terms fitted by vodoe allan, one entry per axis.\n"
      << "# noise_density = N (continuous-time white noise density, unit/sqrt(Hz); discrete std N*sqrt(rate))\n"
      << "# random_walk   = K (rate random walk, unit*sqrt(Hz); discrete step K/sqrt(rate))\n"
      << "update_rate: " << Number(rate_hz) << "\n"
      << "axes: [";
  for (std::size_t i = 0; i < axes.size(); ++i) out << (i ? ", " : "") << axes[i].axis;
  out << "]\nnoise_density: [";
  for (std::size_t i = 0; i < axes.size(); ++i) out << (i ? ", " : "") << Number(axes[i].fit.terms.n);
  out << "]\nrandom_walk: [";
  for (std::size_t i = 0; i < axes.size(); ++i) out << (i ? ", " : "") << Number(axes[i].fit.terms.k);
  out << "]\n# No Kalibr field for these terms:\n";
  for (const auto& a : axes) {
    out << "#   " << a.axis << ": T_B " << Number(a.fit.terms.t_b) << " s, Q_B " << Number(a.fit.terms.q_b) << ", R "
        << Number(a.fit.terms.r) << "\n";
  }
  return out.str();
}

}  // namespace vodoe::estimation
