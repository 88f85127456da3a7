#include "doe/campaign_result.h"

#include <limits>
#include <stdexcept>

namespace vodoe::doe {
namespace {

// The noise terms each fitted model has, in the order of eq. 2.19.
std::vector<std::string> ModelTermNames(estimation::NoiseModelKind model) {
  switch (model) {
    case estimation::NoiseModelKind::kNK: return {"N", "K"};
    case estimation::NoiseModelKind::kNKGM: return {"N", "K", "T_B", "Q_B"};
    case estimation::NoiseModelKind::kNKGMR:
    case estimation::NoiseModelKind::kAuto: return {"N", "K", "T_B", "Q_B", "R"};
  }
  return {};
}

double TermValue(const estimation::NoiseTerms& t, const std::string& name) {
  if (name == "N") return t.n;
  if (name == "K") return t.k;
  if (name == "T_B") return t.t_b;
  if (name == "Q_B") return t.q_b;
  return t.r;
}

constexpr const char* kCharacteristicNames[] = {"dsigma_B", "sigma_G1_max", "sigma_G2_max", "sigma_G3_max", "e_max"};

}  // namespace

std::string FlightName(const FlightResult& flight) {
  if (!flight.name.empty()) return flight.name;
  return "c" + std::to_string(flight.campaign) + "-r" + std::to_string(flight.run);
}

std::vector<std::string> ResponseNames(estimation::NoiseModelKind model) {
  std::vector<std::string> names;
  for (const std::string& term : ModelTermNames(model)) {
    for (const char* axis : kAxisNames) names.push_back(term + "_" + axis);
  }
  for (const char* c : kCharacteristicNames) names.emplace_back(c);
  return names;
}

double ResponseValue(const FlightResult& flight, estimation::NoiseModelKind model, std::size_t index) {
  constexpr double kMissing = std::numeric_limits<double>::quiet_NaN();
  const std::vector<std::string> terms = ModelTermNames(model);
  const std::size_t noise_count = terms.size() * kAxes;
  if (index < noise_count) {
    const AxisNoiseResult& axis = flight.noise[index % kAxes];
    // An axis whose Allan analysis could not run (too few samples) has no τ and no fit.
    if (axis.tau.empty()) return kMissing;
    return TermValue(axis.fit, terms[index / kAxes]);
  }
  const std::size_t c = index - noise_count;
  if (c >= std::size(kCharacteristicNames)) {
    throw std::out_of_range("Response index " + std::to_string(index) + " is out of range: the noise model " +
                            estimation::NoiseModelName(model) + " has " + std::to_string(noise_count + 5) +
                            " responses.");
  }
  if (!flight.ident.ok) return kMissing;
  switch (c) {
    case 0: return flight.ident.dsigma_B;
    case 1: case 2: case 3: return flight.ident.sigma_G_max[c - 1];
    default: return flight.ident.e_max;
  }
}

}  // namespace vodoe::doe
