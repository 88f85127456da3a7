// Compares two results files of the same scenario and campaign count flown with
// `flight.reuse: none` and `flight.reuse: cell` (issue 12): per response and ANOVA source the
// rejection rate at alpha with its Wilson 95 % interval in each file and the two-proportion z;
// per noise term and axis the mean bias (fit − truth) with its 95 % interval; per
// identification statistic the mean over all flights with its 95 % interval and Welch z. Rows
// whose |z| exceeds 3 are marked "differs". Markdown on standard output, for bench/RESULTS.md.
//
//   reuse_compare none/results.h5 cell/results.h5 [alpha]
//
// The intervals treat the flights (and campaigns) as independent, which they are with
// reuse: none; with reuse: cell the flights of one design point share a path, so its interval
// is a lower bound where the path matters (the identification statistics).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "doe/campaign_result.h"
#include "results/campaign_store.h"

namespace {

using vodoe::doe::CampaignResults;
using vodoe::doe::FlightResult;

struct Rate {
  int k = 0, n = 0;
  double p() const { return n ? static_cast<double>(k) / n : NAN; }
};

// Wilson score interval, 95 %.
std::pair<double, double> Wilson(const Rate& r) {
  if (r.n == 0) return {NAN, NAN};
  const double z = 1.959963984540054, n = r.n, p = r.p();
  const double centre = (p + z * z / (2 * n)) / (1 + z * z / n);
  const double half = z / (1 + z * z / n) * std::sqrt(p * (1 - p) / n + z * z / (4 * n * n));
  return {centre - half, centre + half};
}

double TwoProportionZ(const Rate& a, const Rate& b) {
  if (a.n == 0 || b.n == 0) return NAN;
  const double pooled = static_cast<double>(a.k + b.k) / (a.n + b.n);
  const double se = std::sqrt(pooled * (1 - pooled) * (1.0 / a.n + 1.0 / b.n));
  return se > 0 ? (a.p() - b.p()) / se : 0.0;
}

std::map<std::string, Rate> Rejections(const CampaignResults& r, double alpha) {
  std::map<std::string, Rate> out;
  for (const auto& c : r.anova) {
    for (const auto& resp : c.responses) {
      if (!resp.ok) continue;
      for (const auto& s : resp.sources) {
        Rate& rate = out[resp.response + " | " + s.name];
        ++rate.n;
        rate.k += s.p < alpha;
      }
    }
  }
  return out;
}

struct Moments {
  double mean = NAN, se = NAN;
  int n = 0;
};

Moments MeanOf(const CampaignResults& r, const std::function<double(const FlightResult&)>& f) {
  double s = 0, s2 = 0;
  int n = 0;
  for (const FlightResult& x : r.flights) {
    const double v = f(x);
    if (!std::isfinite(v)) continue;
    s += v;
    s2 += v * v;
    ++n;
  }
  Moments m;
  m.n = n;
  if (n < 2) return m;
  m.mean = s / n;
  m.se = std::sqrt(std::max(0.0, (s2 - n * m.mean * m.mean) / (n - 1)) / n);
  return m;
}

const char* Verdict(double z) { return std::isfinite(z) && std::abs(z) > 3.0 ? "differs" : "agrees"; }

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: reuse_compare NONE.h5 CELL.h5 [alpha]\n");
    return 2;
  }
  const CampaignResults a = vodoe::results::ReadCampaignHdf5(argv[1]);
  const CampaignResults b = vodoe::results::ReadCampaignHdf5(argv[2]);
  const double alpha = argc > 3 ? std::atof(argv[3]) : 0.05;
  std::printf("A = %s (flight_reuse %s, %zu flights, %zu campaigns analysed)\n", argv[1], a.flight_reuse.c_str(),
              a.flights.size(), a.anova.size());
  std::printf("B = %s (flight_reuse %s, block %d, %zu flights, %zu campaigns analysed)\n\n", argv[2],
              b.flight_reuse.c_str(), b.flight_reuse_block, b.flights.size(), b.anova.size());

  std::printf("| response \\| source | rejection A [95 %%] | rejection B [95 %%] | z | |\n|---|---|---|---|---|\n");
  const auto ra = Rejections(a, alpha), rb = Rejections(b, alpha);
  int differ = 0, rows = 0;
  for (const auto& [name, x] : ra) {
    const auto it = rb.find(name);
    if (it == rb.end()) continue;
    const Rate& y = it->second;
    const auto [al, ah] = Wilson(x);
    const auto [bl, bh] = Wilson(y);
    const double z = TwoProportionZ(x, y);
    ++rows;
    differ += std::abs(z) > 3.0;
    std::printf("| %s | %.3f [%.3f, %.3f] | %.3f [%.3f, %.3f] | %.2f | %s |\n", name.c_str(), x.p(), al, ah, y.p(), bl,
                bh, z, Verdict(z));
  }
  std::printf("\n%d of %d rejection rates differ (|z| > 3)\n\n", differ, rows);

  std::printf("| statistic | mean A ± 1.96 se | mean B ± 1.96 se | z | |\n|---|---|---|---|---|\n");
  const char* terms[] = {"N", "K", "T_B", "Q_B"};
  const char* axes[] = {"x", "y", "z"};
  std::vector<std::pair<std::string, std::function<double(const FlightResult&)>>> stats;
  for (int t = 0; t < 4; ++t) {
    for (int k = 0; k < 3; ++k) {
      stats.emplace_back(std::string("bias ") + terms[t] + "_" + axes[k], [t, k](const FlightResult& f) {
        const auto& n = f.noise[k];
        const double fit[] = {n.fit.n, n.fit.k, n.fit.t_b, n.fit.q_b}, truth[] = {n.truth.n, n.truth.k, n.truth.t_b, n.truth.q_b};
        return fit[t] - truth[t];
      });
    }
  }
  stats.emplace_back("ident ok", [](const FlightResult& f) { return f.ident.ok ? 1.0 : 0.0; });
  stats.emplace_back("dsigma_B", [](const FlightResult& f) { return f.ident.ok ? f.ident.dsigma_B : NAN; });
  for (int k = 0; k < 3; ++k) {
    stats.emplace_back("sigma_G" + std::to_string(k + 1) + "_max",
                       [k](const FlightResult& f) { return f.ident.ok ? f.ident.sigma_G_max[k] : NAN; });
  }
  stats.emplace_back("e_max", [](const FlightResult& f) { return f.ident.ok ? f.ident.e_max : NAN; });
  for (int k = 0; k < 3; ++k) {
    stats.emplace_back(std::string("predictor |y-ŷ| mean ") + axes[k],
                       [k](const FlightResult& f) { return f.ident.ok ? f.ident.predictor_abs_mean[k] : NAN; });
  }
  stats.emplace_back("largest |eig A|", [](const FlightResult& f) {
    double m = NAN;
    for (const auto& e : f.ident.eig_A) m = std::isnan(m) ? std::abs(e) : std::max(m, std::abs(e));
    return f.ident.ok ? m : NAN;
  });
  stats.emplace_back("tracking_rms", [](const FlightResult& f) { return f.tracking_rms; });
  differ = 0;
  for (const auto& [name, f] : stats) {
    const Moments x = MeanOf(a, f), y = MeanOf(b, f);
    const double se = std::sqrt(x.se * x.se + y.se * y.se);
    const double z = se > 0 ? (x.mean - y.mean) / se : 0.0;
    differ += std::abs(z) > 3.0;
    std::printf("| %s | %.4g ± %.2g | %.4g ± %.2g | %.2f | %s |\n", name.c_str(), x.mean, 1.96 * x.se, y.mean,
                1.96 * y.se, z, Verdict(z));
  }
  std::printf("\n%d of %zu statistics differ (|z| > 3)\n", differ, stats.size());
  return 0;
}
