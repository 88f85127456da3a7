#include "doe/estimator_comparison.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>

#include "doe/pooled_flights.h"

namespace vodoe::doe {

EstimatorComparison CompareEstimators(const std::vector<std::pair<std::string, CampaignResults>>& estimators,
                                      const std::vector<std::string>& metrics) {
  if (estimators.empty()) throw std::invalid_argument("The comparison needs one or more results files of vodoe analyze.");
  if (metrics.empty()) throw std::invalid_argument("The comparison needs one or more metrics, e.g. ate_rmse.");
  EstimatorComparison c;
  // Per estimator: sequence name -> quantity name -> (value, unit).
  std::vector<std::map<std::string, std::map<std::string, std::pair<double, std::string>>>> figures(estimators.size());
  std::set<std::string> available;
  for (std::size_t e = 0; e < estimators.size(); ++e) {
    const auto& [label, results] = estimators[e];
    if (std::find(c.estimators.begin(), c.estimators.end(), label) != c.estimators.end()) {
      throw std::invalid_argument("The estimator label '" + label + "' is given twice; give each results file its own --label.");
    }
    c.estimators.push_back(label);
    for (const FlightResult& f : results.flights) {
      if (f.status != "logged") {
        throw std::invalid_argument("The results of '" + label + "' are not of vodoe analyze (flight " + FlightName(f) +
                                    " has status '" + f.status + "'); compare the results of logged flights.");
      }
      const std::string name = FlightName(f);
      if (std::find(c.sequences.begin(), c.sequences.end(), name) == c.sequences.end()) c.sequences.push_back(name);
      for (const PooledStatistic& p : PoolFlights({f}, results.noise_model)) {
        if (p.name == "ate_pooled_rmse") continue;  // one flight: the ATE RMSE itself
        figures[e][name][p.name] = {p.flights > 0 ? p.mean : std::numeric_limits<double>::quiet_NaN(), p.unit};
        if (p.flights > 0) available.insert(p.name);
      }
    }
  }
  for (const std::string& metric : metrics) {
    if (!available.count(metric)) {
      std::string list;
      for (const std::string& a : available) list += (list.empty() ? "" : ", ") + a;
      throw std::invalid_argument("No flight of the results has the metric '" + metric + "'; available: " + list + ".");
    }
    ComparedMetric m;
    m.name = metric;
    const std::size_t n_e = estimators.size();
    m.mean.assign(n_e, 0.0);
    m.sequences_with.assign(n_e, 0);
    for (const std::string& s : c.sequences) {
      std::vector<double> row(n_e, std::numeric_limits<double>::quiet_NaN());
      int best = -1;
      for (std::size_t e = 0; e < n_e; ++e) {
        const auto seq = figures[e].find(s);
        if (seq == figures[e].end()) continue;
        const auto q = seq->second.find(metric);
        if (q == seq->second.end()) continue;
        row[e] = q->second.first;
        if (m.unit.empty()) m.unit = q->second.second;
        if (!std::isfinite(row[e])) continue;
        m.mean[e] += row[e];
        ++m.sequences_with[e];
        // Smallest is best, except for a scale, whose best is 1.
        const auto score = [&](double v) { return metric == "sim3_scale" ? std::abs(v - 1.0) : v; };
        if (best < 0 || score(row[e]) < score(row[static_cast<std::size_t>(best)])) best = static_cast<int>(e);
      }
      m.values.push_back(row);
      m.best.push_back(best);
    }
    for (std::size_t e = 0; e < n_e; ++e) {
      m.mean[e] = m.sequences_with[e] > 0 ? m.mean[e] / m.sequences_with[e] : std::numeric_limits<double>::quiet_NaN();
    }
    c.metrics.push_back(std::move(m));
  }
  return c;
}

}  // namespace vodoe::doe
