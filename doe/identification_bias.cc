#include "doe/identification_bias.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <stdexcept>

#include "estimation/subspace/model_invariants.h"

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

// What one flight gives a row: a value, or the reason it has none.
enum class Use { kValue, kUnstable, kFailed };

// The (estimate, truth) pairs of one row and its dropped counts, per cell and pooled.
struct Tally {
  struct Cell {
    std::vector<double> estimates, truths;
    int unstable = 0, failed = 0;
  };
  std::map<int, Cell> cells;
  Cell all;

  void Add(int cell, Use use, double estimate = kNaN, double truth = kNaN) {
    for (Cell* c : {&cells[cell], &all}) {
      if (use == Use::kUnstable) {
        ++c->unstable;
      } else if (use == Use::kFailed || !std::isfinite(estimate) || !std::isfinite(truth)) {
        ++c->failed;
      } else {
        c->estimates.push_back(estimate);
        c->truths.push_back(truth);
      }
    }
  }

  // Per cell then pooled; nothing when no flight of known truth was added.
  void Emit(const std::string& quantity, const std::string& method, const std::string& input,
            std::vector<BiasRow>& out) const {
    if (cells.empty()) return;
    auto add = [&](const Cell& c, int cell) {
      BiasRow r = SummarizeErrors(c.estimates, c.truths);
      r.quantity = quantity;
      r.method = method;
      r.input = input;
      r.cell = cell;
      r.dropped_unstable = c.unstable;
      r.dropped_failed = c.failed;
      out.push_back(std::move(r));
    };
    for (const auto& [cell, c] : cells) add(c, cell);
    add(all, -1);
  }
};

// An identified model that is not stable, as an innovation form: its A has no H2 norm, and a
// predictor A − K C that is not stable makes the identification fail (IdentifyFlightModel) —
// either way no comparison with the truth means what it says. Decided on the matrices, which
// the results file keeps for failed identifications too.
bool Unstable(const IdentResult& ident) {
  const Eigen::MatrixXd& a = ident.A;
  if (a.rows() == 0 || a.rows() != a.cols() || !a.allFinite()) return false;
  if (estimation::SpectralRadius(a) >= 1.0) return true;
  const Eigen::MatrixXd& k = ident.K;
  const Eigen::MatrixXd& c = ident.C;
  if (k.rows() != a.rows() || c.cols() != a.rows() || k.cols() != c.rows() || !k.allFinite() || !c.allFinite()) {
    return false;
  }
  return estimation::SpectralRadius(a - k * c) >= 1.0;
}

}  // namespace

BiasRow SummarizeErrors(const std::vector<double>& estimates, const std::vector<double>& truths) {
  if (estimates.size() != truths.size()) {
    throw std::invalid_argument("SummarizeErrors needs one truth per estimate, got " + std::to_string(estimates.size()) +
                                " estimates and " + std::to_string(truths.size()) + " truths.");
  }
  BiasRow r;
  r.n = static_cast<int>(estimates.size());
  std::vector<double> errors(estimates.size());
  for (std::size_t i = 0; i < estimates.size(); ++i) errors[i] = estimates[i] - truths[i];
  r.error_quantiles = ComputeSampleQuantiles(errors);
  if (r.n == 0) {
    r.truth = r.mean = r.bias = r.sd = r.rmse = kNaN;
    return r;
  }
  double sum_est = 0.0, sum_truth = 0.0, sum_e = 0.0, sum_e2 = 0.0;
  for (std::size_t i = 0; i < estimates.size(); ++i) {
    sum_est += estimates[i];
    sum_truth += truths[i];
    sum_e += errors[i];
    sum_e2 += errors[i] * errors[i];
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
    for (const double e : errors) ss += (e - r.bias) * (e - r.bias);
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
    Tally tally;
    for (const FlightResult& f : results.flights) {
      const AxisNoiseResult& a = f.noise[static_cast<std::size_t>(axis)];
      if (!a.truth_known) continue;
      if (f.status != "completed" || a.tau.empty()) {
        tally.Add(f.design_point, Use::kFailed);
      } else {
        tally.Add(f.design_point, Use::kValue, TermOf(a.fit, term), TermOf(a.truth, term));
      }
    }
    tally.Emit(names[j], "allan-fit", "", out);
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
    std::string method, input;
    for (const FlightResult& f : results.flights) {
      if (k >= f.ident_variants.size()) continue;
      order = std::max(order, f.ident_variants[k].eig_abs_true.size());
      method = f.ident_variants[k].method;
      input = f.ident_variants[k].input;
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
    // Each flight's use is decided once per variant: an unstable model is left out of every
    // quantity alike.
    std::vector<Use> use(results.flights.size(), Use::kFailed);
    std::vector<bool> known(results.flights.size(), false);
    for (std::size_t i = 0; i < results.flights.size(); ++i) {
      const FlightResult& f = results.flights[i];
      if (k >= f.ident_variants.size()) continue;
      const IdentVariant& v = f.ident_variants[k];
      // The truth is known when the state-space component is the whole error (a failed
      // identification has no comparison, truth_known false, but its flight still counts).
      if (!f.state_space_truth.alone && !v.truth_known) continue;
      known[i] = true;
      if (f.status != "completed") continue;
      if (Unstable(v.ident)) {
        use[i] = Use::kUnstable;
      } else if (v.ident.ok && v.truth_known && v.ident.noise_consistent) {
        use[i] = Use::kValue;
      }  // else failed — a noise model whose Σe is not its residuals' covariance included
    }
    for (const auto& [name, get] : quantities) {
      Tally tally;
      for (std::size_t i = 0; i < results.flights.size(); ++i) {
        if (!known[i]) continue;
        const FlightResult& f = results.flights[i];
        if (use[i] != Use::kValue) {
          tally.Add(f.design_point, use[i]);
          continue;
        }
        const auto [est, truth] = get(f.ident_variants[k]);
        tally.Add(f.design_point, Use::kValue, est, truth);
      }
      tally.Emit(name, method, input, out);
    }
  }
  return out;
}

}  // namespace vodoe::doe
