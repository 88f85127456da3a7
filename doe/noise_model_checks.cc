#include "doe/noise_model_checks.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vodoe::doe {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double Median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The summary of the identifications ident_of(f) of the completed flights.
template <typename IdentOf>
NoiseModelCheckSummary Summarize(const CampaignResults& results, double alpha, IdentOf ident_of) {
  NoiseModelCheckSummary s;
  std::vector<double> ratios;
  int consistent = 0, lb_any = 0, cross_any = 0;
  std::array<int, kAxes> lb{}, cross{};
  for (const FlightResult& f : results.flights) {
    if (f.status != "completed" && f.status != "logged") continue;
    const IdentResult* id = ident_of(f);
    if (id == nullptr) continue;
    ++s.flights;
    if (!id->ok) continue;
    ++s.identified;
    consistent += id->noise_consistent ? 1 : 0;
    bool lb_rejects = false, cross_rejects = false;
    for (int a = 0; a < kAxes; ++a) {
      if (std::isfinite(id->innovation_cov_ratio[a])) ratios.push_back(id->innovation_cov_ratio[a]);
      const bool l = id->ljung_box_p[a] < alpha, c = id->input_correlation_p[a] < alpha;
      lb[a] += l;
      cross[a] += c;
      lb_rejects = lb_rejects || l;
      cross_rejects = cross_rejects || c;
    }
    lb_any += lb_rejects;
    cross_any += cross_rejects;
  }
  const double n = s.identified > 0 ? static_cast<double>(s.identified) : kNaN;
  s.consistent_share = consistent / n;
  s.ratio_median = Median(ratios);
  s.ratio_min = ratios.empty() ? kNaN : *std::min_element(ratios.begin(), ratios.end());
  s.ratio_max = ratios.empty() ? kNaN : *std::max_element(ratios.begin(), ratios.end());
  for (int a = 0; a < kAxes; ++a) {
    s.ljung_box_rejection[a] = lb[a] / n;
    s.input_correlation_rejection[a] = cross[a] / n;
  }
  s.ljung_box_rejection_any = lb_any / n;
  s.input_correlation_rejection_any = cross_any / n;
  return s;
}

}  // namespace

std::vector<NoiseModelCheckSummary> SummarizeNoiseModelChecks(const CampaignResults& results, double alpha) {
  std::vector<NoiseModelCheckSummary> out;
  std::size_t variants = 0;
  for (const FlightResult& f : results.flights) variants = std::max(variants, f.ident_variants.size());
  if (variants == 0) {
    NoiseModelCheckSummary s = Summarize(results, alpha, [](const FlightResult& f) { return &f.ident; });
    s.method = "primary";
    out.push_back(std::move(s));
    return out;
  }
  for (std::size_t k = 0; k < variants; ++k) {
    NoiseModelCheckSummary s = Summarize(results, alpha, [k](const FlightResult& f) -> const IdentResult* {
      return k < f.ident_variants.size() ? &f.ident_variants[k].ident : nullptr;
    });
    for (const FlightResult& f : results.flights) {
      if (k < f.ident_variants.size()) {
        s.method = f.ident_variants[k].method;
        s.input = f.ident_variants[k].input;
        break;
      }
    }
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace vodoe::doe
