#include "doe/identification_bias.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <stdexcept>

namespace vodoe::doe {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double TermOf(const estimation::NoiseTerms& t, int term) {
  switch (term) {
    case 0: return t.n;
    case 1: return t.k;
    case 2: return t.t_b;
    case 3: return t.q_b;
    default: return t.r;
  }
}

}  // namespace

BiasRow SummarizeErrors(const std::vector<double>& estimates, const std::vector<double>& truths) {
  if (estimates.size() != truths.size()) {
    throw std::invalid_argument("SummarizeErrors needs one truth per estimate, got " + std::to_string(estimates.size()) +
                                " estimates and " + std::to_string(truths.size()) + " truths.");
  }
  BiasRow r;
  r.n = static_cast<int>(estimates.size());
  if (r.n == 0) {
    r.truth = r.mean = r.bias = r.sd = r.rmse = kNaN;
    return r;
  }
  double sum_est = 0.0, sum_truth = 0.0, sum_e = 0.0, sum_e2 = 0.0;
  for (std::size_t i = 0; i < estimates.size(); ++i) {
    const double e = estimates[i] - truths[i];
    sum_est += estimates[i];
    sum_truth += truths[i];
    sum_e += e;
    sum_e2 += e * e;
  }
  const double n = r.n;
  r.mean = sum_est / n;
  r.truth = sum_truth / n;
  r.bias = sum_e / n;
  r.rmse = std::sqrt(sum_e2 / n);
  if (r.n < 2) {
    r.sd = kNaN;
  } else {
    double ss = 0.0;  // two-pass: the errors can be tiny against their mean
    for (std::size_t i = 0; i < estimates.size(); ++i) {
      const double d = estimates[i] - truths[i] - r.bias;
      ss += d * d;
    }
    r.sd = std::sqrt(ss / (n - 1.0));
  }
  return r;
}

std::vector<BiasRow> NoiseTermBias(const CampaignResults& results) {
  const std::vector<std::string> names = ResponseNames(results.noise_model);
  const std::size_t noise_count = names.size() - 5;  // the last five are model characteristics
  std::vector<BiasRow> out;
  for (std::size_t j = 0; j < noise_count; ++j) {
    const int term = static_cast<int>(j / kAxes), axis = static_cast<int>(j % kAxes);
    std::map<int, std::pair<std::vector<double>, std::vector<double>>> cells;
    std::vector<double> all_est, all_truth;
    for (const FlightResult& f : results.flights) {
      const AxisNoiseResult& a = f.noise[static_cast<std::size_t>(axis)];
      if (f.status != "completed" || a.tau.empty() || !a.truth_known) continue;
      const double est = TermOf(a.fit, term), truth = TermOf(a.truth, term);
      if (!std::isfinite(est) || !std::isfinite(truth)) continue;
      auto& [e, t] = cells[f.design_point];
      e.push_back(est);
      t.push_back(truth);
      all_est.push_back(est);
      all_truth.push_back(truth);
    }
    if (all_est.empty()) continue;
    auto add = [&](const std::vector<double>& e, const std::vector<double>& t, int cell) {
      BiasRow r = SummarizeErrors(e, t);
      r.quantity = names[j];
      r.method = "allan-fit";
      r.cell = cell;
      out.push_back(std::move(r));
    };
    for (const auto& [cell, pair] : cells) add(pair.first, pair.second, cell);
    add(all_est, all_truth, -1);
  }
  return out;
}

std::vector<BiasRow> IdentificationBias(const CampaignResults& results) {
  std::vector<BiasRow> out;
  if (results.flights.empty()) return out;
  const std::size_t variants = results.flights.front().ident_variants.size();
  for (std::size_t k = 0; k < variants; ++k) {
    // The quantities of this variant, each a function of the variant giving (estimate, truth).
    using Getter = std::function<std::pair<double, double>(const IdentVariant&)>;
    std::vector<std::pair<std::string, Getter>> quantities;
    std::size_t order = 0;
    for (const FlightResult& f : results.flights) {
      if (k < f.ident_variants.size()) order = std::max(order, f.ident_variants[k].eig_abs_true.size());
    }
    for (std::size_t i = 0; i < order; ++i) {
      quantities.emplace_back("eig_abs_" + std::to_string(i + 1), [i](const IdentVariant& v) {
        if (v.eig_abs.size() != v.eig_abs_true.size() || i >= v.eig_abs.size()) return std::make_pair(kNaN, kNaN);
        return std::make_pair(v.eig_abs[i], v.eig_abs_true[i]);
      });
    }
    quantities.emplace_back("rel_h2_error", [](const IdentVariant& v) { return std::make_pair(v.rel_h2_error, 0.0); });
    // The noise channel against the reachable (minimum-phase) truth, and against the generator's form.
    quantities.emplace_back("rel_h2_noise_error",
                            [](const IdentVariant& v) { return std::make_pair(v.rel_h2_noise_error, 0.0); });
    quantities.emplace_back("rel_h2_noise_error_generator",
                            [](const IdentVariant& v) { return std::make_pair(v.rel_h2_noise_error_generator, 0.0); });
    quantities.emplace_back("rel_freq_error", [](const IdentVariant& v) { return std::make_pair(v.rel_freq_error, 0.0); });
    quantities.emplace_back("dsigma_B", [](const IdentVariant& v) { return std::make_pair(v.ident.dsigma_B, v.dsigma_B_true); });
    for (int a = 0; a < kAxes; ++a) {
      quantities.emplace_back("sigma_G" + std::to_string(a + 1) + "_max", [a](const IdentVariant& v) {
        return std::make_pair(v.ident.sigma_G_max[a], v.sigma_G_max_true[a]);
      });
    }
    for (const auto& [name, get] : quantities) {
      std::map<int, std::pair<std::vector<double>, std::vector<double>>> cells;
      std::vector<double> all_est, all_truth;
      std::string method, input;
      for (const FlightResult& f : results.flights) {
        if (k >= f.ident_variants.size() || f.status != "completed") continue;
        const IdentVariant& v = f.ident_variants[k];
        method = v.method;
        input = v.input;
        if (!v.truth_known) continue;
        const auto [est, truth] = get(v);
        if (!std::isfinite(est) || !std::isfinite(truth)) continue;
        cells[f.design_point].first.push_back(est);
        cells[f.design_point].second.push_back(truth);
        all_est.push_back(est);
        all_truth.push_back(truth);
      }
      if (all_est.empty()) continue;
      auto add = [&](const std::vector<double>& e, const std::vector<double>& t, int cell) {
        BiasRow r = SummarizeErrors(e, t);
        r.quantity = name;
        r.method = method;
        r.input = input;
        r.cell = cell;
        out.push_back(std::move(r));
      };
      for (const auto& [cell, pair] : cells) add(pair.first, pair.second, cell);
      add(all_est, all_truth, -1);
    }
  }
  return out;
}

}  // namespace vodoe::doe
