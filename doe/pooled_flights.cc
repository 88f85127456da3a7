#include "doe/pooled_flights.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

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

// "trans_part, 1 m all": the relation and delta setting of an evo RPE figure.
std::string EvoRpeKey(const estimation::RelativePoseErrorResult& e) {
  std::ostringstream s;
  s << estimation::PoseRelationName(e.relation) << ", " << e.options.delta << " " << estimation::DeltaUnitName(e.options.unit)
    << (e.options.all_pairs ? " all" : "") << (e.options.pairs_from_reference ? " ref" : "");
  return s.str();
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

  // rpg's RPE at the lengths every flight with an RPE has.
  std::vector<double> lengths;
  bool first = true;
  for (const FlightResult& f : flights) {
    if (f.trajectory.rpe.empty()) continue;
    std::vector<double> own;
    for (const estimation::RelativeError& e : f.trajectory.rpe) own.push_back(e.length);
    if (first) {
      lengths = own;
      first = false;
    } else {
      std::vector<double> shared;
      for (double l : lengths) {
        if (std::find(own.begin(), own.end(), l) != own.end()) shared.push_back(l);
      }
      lengths = shared;
    }
  }
  for (double l : lengths) {
    std::vector<double> trans, rot;
    for (const FlightResult& f : flights) {
      for (const estimation::RelativeError& e : f.trajectory.rpe) {
        if (e.length != l) continue;
        trans.push_back(e.translation.count > 0 ? e.translation.mean : nan);
        rot.push_back(e.rotation_deg.count > 0 ? e.rotation_deg.mean : nan);
      }
    }
    std::ostringstream label;
    label << "[L=" << l << "]";
    out.push_back(Pool("rpe_trans_mean" + label.str(), "m", trans));
    out.push_back(Pool("rpe_rot_mean" + label.str(), "deg", rot));
  }

  // evo's RPE, per setting and relation, in the order of the first flight that has it.
  std::vector<std::string> keys;
  std::vector<std::string> units;
  for (const FlightResult& f : flights) {
    for (const estimation::RelativePoseErrorResult& e : f.trajectory.evo_rpe) {
      const std::string key = EvoRpeKey(e);
      if (std::find(keys.begin(), keys.end(), key) == keys.end()) {
        keys.push_back(key);
        units.push_back(estimation::PoseRelationUnit(e.relation));
      }
    }
  }
  for (std::size_t k = 0; k < keys.size(); ++k) {
    std::vector<double> v;
    for (const FlightResult& f : flights) {
      double x = nan;
      for (const estimation::RelativePoseErrorResult& e : f.trajectory.evo_rpe) {
        if (EvoRpeKey(e) == keys[k] && e.statistics.count > 0) x = e.statistics.rmse;
      }
      v.push_back(x);
    }
    out.push_back(Pool("evo_rpe_rmse[" + keys[k] + "]", units[k], v));
  }
  return out;
}

std::vector<PooledCell> PoolCells(const CampaignResults& results) {
  std::map<int, PooledCell> cells;
  for (std::size_t i = 0; i < results.flights.size(); ++i) {
    const FlightResult& f = results.flights[i];
    PooledCell& c = cells[f.design_point];
    c.design_point = f.design_point;
    c.flights.push_back(i);
    if (c.flights.size() == 1) {
      for (const DesignRun& run : results.design.runs) {
        if (run.run != f.run) continue;
        for (std::size_t j = 0; j < results.design.factors.size() && j < run.levels.size(); ++j) {
          c.levels += (c.levels.empty() ? "" : " ") + results.design.factors[j].name + "=" + run.levels[j].label;
        }
      }
    }
  }
  std::vector<PooledCell> out;
  for (auto& [point, cell] : cells) {
    std::vector<FlightResult> trials;
    for (std::size_t i : cell.flights) trials.push_back(results.flights[i]);
    cell.statistics = PoolFlights(trials, results.noise_model);
    out.push_back(std::move(cell));
  }
  return out;
}

}  // namespace vodoe::doe
