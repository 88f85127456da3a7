#include "doe/pooled_flights.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vodoe::doe {
namespace {

PooledStatistic Pool(const std::string& name, const std::string& unit, const std::vector<double>& all) {
  PooledStatistic p;
  p.name = name;
  p.unit = unit;
  std::vector<double> v;
  for (double x : all) {
    if (std::isfinite(x)) v.push_back(x);
  }
  p.flights = static_cast<int>(v.size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (v.empty()) {
    p.mean = p.sd = p.min = p.max = nan;
    return p;
  }
  double sum = 0.0;
  for (double x : v) sum += x;
  p.mean = sum / static_cast<double>(v.size());
  double ss = 0.0;
  for (double x : v) ss += (x - p.mean) * (x - p.mean);
  p.sd = v.size() >= 2 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : nan;
  p.min = *std::min_element(v.begin(), v.end());
  p.max = *std::max_element(v.begin(), v.end());
  return p;
}

}  // namespace

std::vector<PooledStatistic> PoolFlights(const std::vector<FlightResult>& flights, estimation::NoiseModelKind model) {
  std::vector<PooledStatistic> out;
  const std::vector<std::string> responses = ResponseNames(model);
  for (std::size_t j = 0; j < responses.size(); ++j) {
    std::vector<double> v;
    for (const FlightResult& f : flights) v.push_back(ResponseValue(f, model, j));
    out.push_back(Pool(responses[j], "", v));
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> ate, rot, scale, interpolated;
  double squares = 0.0, pairs = 0.0;
  for (const FlightResult& f : flights) {
    const TrajectoryErrorResult& t = f.trajectory;
    ate.push_back(t.computed ? t.ate.rmse : nan);
    rot.push_back(t.computed && t.rotation_deg.count > 0 ? t.rotation_deg.rmse : nan);
    scale.push_back(t.computed ? t.sim3_scale : nan);
    interpolated.push_back(t.computed ? t.interpolated_fraction : nan);
    if (t.computed && t.ate.count > 0) {
      squares += static_cast<double>(t.ate.count) * t.ate.rmse * t.ate.rmse;
      pairs += static_cast<double>(t.ate.count);
    }
  }
  out.push_back(Pool("ate_rmse", "m", ate));
  PooledStatistic all = Pool("ate_pooled_rmse", "m", {pairs > 0.0 ? std::sqrt(squares / pairs) : nan});
  all.flights = 0;
  for (const FlightResult& f : flights) all.flights += f.trajectory.computed && f.trajectory.ate.count > 0 ? 1 : 0;
  out.push_back(all);
  out.push_back(Pool("rot_ape_rmse", "deg", rot));
  out.push_back(Pool("sim3_scale", "", scale));
  out.push_back(Pool("interpolated_fraction", "", interpolated));
  return out;
}

}  // namespace vodoe::doe
