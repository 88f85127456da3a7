#include "doe/predictive_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include <omp.h>
#include <stdexcept>

#include "doe/flight_analysis.h"
#include "doe/flight_setup.h"
#include "doe/noise_term_models.h"
#include "doe/sample_quantiles.h"
#include "estimation/ingest/trajectory_alignment.h"
#include "sim/vo_error/vo_error_model.h"

namespace vodoe::doe {
namespace {

// The run of the scenario's design whose levels are the logged flight's, by factor name.
const DesignRun& MatchingRun(const Manifest& manifest, const ManifestFlight& flight, const Design& d) {
  std::vector<std::string> labels(d.factors.size());
  std::vector<double> values(d.factors.size(), std::nan(""));
  for (std::size_t i = 0; i < d.factors.size(); ++i) {
    const Factor& sf = d.factors[i];
    std::size_t k = 0;
    while (k < manifest.factors.size() && manifest.factors[k].name != sf.name) ++k;
    if (k == manifest.factors.size()) {
      throw std::invalid_argument("The scenario's factor '" + sf.name + "' is not a factor of the manifest " +
                                  manifest.source + ", so flight '" + flight.name +
                                  "' has no level of it; check a scenario against the campaign it describes.");
    }
    const Factor& mf = manifest.factors[k];
    const int level = flight.level_index[k];
    labels[i] = mf.labels[static_cast<std::size_t>(level)];
    if (mf.IsQuantitative()) values[i] = mf.values[static_cast<std::size_t>(level)];
  }
  for (const DesignRun& run : d.runs) {
    bool same = true;
    for (std::size_t i = 0; i < d.factors.size() && same; ++i) {
      const FactorSetting& s = run.levels[i];
      same = d.factors[i].IsQuantitative() && std::isfinite(values[i]) ? s.value == values[i] : s.label == labels[i];
    }
    if (same) return run;
  }
  std::string cell;
  for (std::size_t i = 0; i < d.factors.size(); ++i) cell += (i ? ", " : "") + d.factors[i].name + "=" + labels[i];
  throw std::invalid_argument("Flight '" + flight.name + "' was flown at " + cell +
                              ", which is not a run of the scenario's design; check a scenario against the campaign it describes.");
}

// The error drawn on a uniform grid at `rate` over the span of t, read at t (linear).
Eigen::MatrixX3d ErrorAtTimes(const sim::VoErrorParameters& e, const Eigen::VectorXd& t, const Eigen::MatrixX3d& mocap,
                              const sim::StreamKey& key) {
  const double t0 = t[0];
  const Eigen::Index n = static_cast<Eigen::Index>(std::floor((t[t.size() - 1] - t0) * e.rate + 1e-9)) + 2;
  // The generator's truth input on its grid: the MOCAP positions, nearest pair (only the
  // state-space component reads it).
  Eigen::MatrixX3d truth(n, 3);
  Eigen::Index k = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double ti = t0 + static_cast<double>(i) / e.rate;
    while (k + 1 < t.size() && t[k + 1] <= ti) ++k;
    truth.row(i) = mocap.row(k);
  }
  const sim::VoErrorSeries s = sim::GenerateVoError(e, truth, Eigen::VectorXd::Zero(n), key);
  Eigen::MatrixX3d out(t.size(), 3);
  for (Eigen::Index j = 0; j < t.size(); ++j) {
    const double x = (t[j] - t0) * e.rate;
    const Eigen::Index i = std::min<Eigen::Index>(static_cast<Eigen::Index>(std::floor(x)), n - 2);
    const double w = x - static_cast<double>(i);
    out.row(j) = (1.0 - w) * s.total.row(i) + w * s.total.row(i + 1);
  }
  return out;
}

// What the analysis of one simulated copy gives.
struct Copy {
  std::array<std::vector<double>, 3> adev;
  std::array<std::array<double, 5>, 3> terms{};
  double ate = 0.0;
  bool ok = false;
};

Copy AnalyseCopy(const Manifest& manifest, const IngestedFlight& real, const Eigen::MatrixX3d& simulated_error) {
  Copy c;
  const IngestSpec& spec = manifest.ingest;
  IngestedFlight g;
  g.name = real.name;
  g.vo_path = real.vo_path;
  g.t = real.t;
  g.mocap = real.mocap;
  const Eigen::MatrixX3d vo = real.mocap + simulated_error;
  const Eigen::Index fit_rows = std::max<Eigen::Index>(1, std::min(real.aligned_on, vo.rows()));
  estimation::Alignment alignment;
  if (spec.alignment == estimation::AlignmentKind::kOrigin) {
    // The first VO pose onto the first MOCAP pose: the simulated VO shares the MOCAP's
    // orientation, so the origin alignment is the translation of the first error.
    g.vo = vo.rowwise() - simulated_error.row(0);
  } else {
    estimation::AlignmentOptions options;
    if (spec.gravity_axis >= 0) options.vertical_axis = spec.gravity_axis;
    alignment = estimation::AlignPointSets(vo.topRows(fit_rows), real.mocap.topRows(fit_rows), spec.alignment, options);
    g.vo = alignment.Apply(vo);
  }
  g.error = g.vo - g.mocap;
  c.ate = std::sqrt(g.error.rowwise().squaredNorm().mean());
  FormAnalysedSeries(spec, "flight '" + real.name + "' (simulated)", g);
  for (int a = 0; a < 3; ++a) {
    const AxisNoiseResult r = AnalyzeAxisNoise(g.analysed_error.col(a), g.rate_hz, manifest.analysis);
    c.adev[static_cast<std::size_t>(a)] = r.adev;
    for (int k = 0; k < 5; ++k) c.terms[static_cast<std::size_t>(a)][static_cast<std::size_t>(k)] = NoiseCoefficient(r.fit, k);
  }
  c.ok = true;
  return c;
}

CheckedValue Compare(double real, std::vector<double> copies, double band) {
  CheckedValue v;
  v.real = real;
  v.simulated = static_cast<int>(copies.size());
  if (copies.empty() || !std::isfinite(real)) return v;
  std::sort(copies.begin(), copies.end());
  v.low = SampleQuantile(copies, (1.0 - band) / 2.0);
  v.median = SampleQuantile(copies, 0.5);
  v.high = SampleQuantile(copies, (1.0 + band) / 2.0);
  v.inside = real >= v.low && real <= v.high;
  // z on log scale where every value is positive, else on the natural scale.
  const bool positive = real > 0.0 && copies.front() > 0.0;
  double mean = 0.0, ss = 0.0;
  for (double x : copies) mean += positive ? std::log(x) : x;
  mean /= static_cast<double>(copies.size());
  for (double x : copies) ss += std::pow((positive ? std::log(x) : x) - mean, 2);
  const double sd = copies.size() > 1 ? std::sqrt(ss / static_cast<double>(copies.size() - 1)) : 0.0;
  const double r = positive ? std::log(real) : real;
  v.z = sd > 0.0 ? (r - mean) / sd : 0.0;
  return v;
}

std::string Percent(double f) {
  char b[32];
  std::snprintf(b, sizeof b, "%.0f %%", 100.0 * f);
  return b;
}

}  // namespace

std::vector<std::size_t> AllFlights(const LoggedCampaign& campaign) {
  std::vector<std::size_t> all(campaign.flights.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  return all;
}

std::string LoggedCellLabel(const Manifest& manifest, const ManifestFlight& flight) {
  std::string s;
  for (std::size_t k = 0; k < manifest.factors.size(); ++k) {
    s += (k ? ", " : "") + manifest.factors[k].name + "=" +
         manifest.factors[k].labels[static_cast<std::size_t>(flight.level_index[k])];
  }
  return s.empty() ? "all flights" : s;
}

PredictiveCheck RunPredictiveCheck(const Manifest& manifest, const LoggedCampaign& logged,
                                   const std::vector<std::size_t>& which, const Scenario& scenario,
                                   const PredictiveCheckOptions& options) {
  if (which.empty()) throw std::invalid_argument("vodoe check needs at least one logged flight to check");
  if (options.simulations < 10) throw std::invalid_argument("the check needs at least 10 simulations per flight");
  if (!(options.band > 0.0 && options.band < 1.0)) throw std::invalid_argument("the band must lie in (0, 1)");
  if (scenario.simulation.error_model.use_physical) {
    throw std::invalid_argument("The scenario's error model has the physical component, which vodoe check cannot draw "
                                "on logged flights (it needs the flight's yaw, which the ingest does not keep).");
  }
  const Design design = BuildScenarioDesign(scenario);
  const std::size_t flights = which.size();
  const int sims = options.simulations;
  std::vector<sim::VoErrorParameters> params(flights);
  for (std::size_t j = 0; j < flights; ++j) {
    const ManifestFlight& mf = manifest.flights[which[j]];
    const DesignRun& run = MatchingRun(manifest, mf, design);
    params[j] = MakeFlightSpec(scenario, design, run).error;
    params[j].rate = logged.flights[which[j]].rate_hz;
  }

  std::vector<Copy> copies(flights * static_cast<std::size_t>(sims));
  const long long total = static_cast<long long>(copies.size());
  const int threads = options.threads > 0 ? options.threads : 0;
#pragma omp parallel for schedule(dynamic, 4) num_threads(threads > 0 ? threads : omp_get_max_threads())
  for (long long index = 0; index < total; ++index) {
    const std::size_t j = static_cast<std::size_t>(index / sims);
    const int s = static_cast<int>(index % sims);
    const IngestedFlight& real = logged.flights[which[j]];
    sim::StreamKey key;
    key.seed = options.seed;
    key.design_point = static_cast<std::uint32_t>(j);
    key.replicate = static_cast<std::uint32_t>(s);
    try {
      copies[static_cast<std::size_t>(index)] = AnalyseCopy(manifest, real, ErrorAtTimes(params[j], real.t, real.mocap, key));
    } catch (const std::exception&) {
      copies[static_cast<std::size_t>(index)].ok = false;  // counted: CheckedValue::simulated
    }
  }

  PredictiveCheck out;
  out.options = options;
  out.scenario = scenario.name;
  std::array<int, 3> inside{}, term_inside{}, term_points{};
  int ate_inside = 0;
  // Per cell and axis, by the τ's index on the octave grid (the flights' rates, hence τ, differ slightly).
  struct AtTau {
    double tau_sum = 0.0;
    std::vector<std::pair<double, bool>> points;  // z, inside
  };
  std::map<std::pair<std::string, int>, std::map<std::size_t, AtTau>> per_cell;
  for (std::size_t j = 0; j < flights; ++j) {
    const IngestedFlight& real = logged.flights[which[j]];
    const FlightResult& result = logged.results.flights[which[j]];
    CheckedFlight cf;
    cf.name = real.name;
    cf.cell = LoggedCellLabel(manifest, manifest.flights[which[j]]);
    const Copy* first = &copies[j * static_cast<std::size_t>(sims)];
    for (int a = 0; a < 3; ++a) {
      const AxisNoiseResult& r = result.noise[static_cast<std::size_t>(a)];
      for (std::size_t i = 0; i < r.tau.size(); ++i) {
        std::vector<double> values;
        for (int s = 0; s < sims; ++s) {
          const Copy& c = first[s];
          if (c.ok && i < c.adev[static_cast<std::size_t>(a)].size()) values.push_back(c.adev[static_cast<std::size_t>(a)][i]);
        }
        if (values.size() < static_cast<std::size_t>(sims) / 2) continue;  // τ the copies rarely reach
        const CheckedValue v = Compare(r.adev[i], values, options.band);
        cf.tau[static_cast<std::size_t>(a)].push_back(r.tau[i]);
        cf.allan[static_cast<std::size_t>(a)].push_back(v);
        inside[static_cast<std::size_t>(a)] += v.inside ? 1 : 0;
        ++out.points[static_cast<std::size_t>(a)];
        AtTau& at = per_cell[{cf.cell, a}][i];
        at.tau_sum += r.tau[i];
        at.points.push_back({v.z, v.inside});
      }
      for (int k = 0; k < 5; ++k) {
        std::vector<double> values;
        bool any = NoiseCoefficient(r.fit, k) != 0.0;
        for (int s = 0; s < sims; ++s) {
          if (!first[s].ok) continue;
          const double x = first[s].terms[static_cast<std::size_t>(a)][static_cast<std::size_t>(k)];
          values.push_back(x);
          any = any || x != 0.0;
        }
        cf.term_checked[static_cast<std::size_t>(a)][static_cast<std::size_t>(k)] = any;
        if (!any) continue;
        const CheckedValue v = Compare(NoiseCoefficient(r.fit, k), values, options.band);
        cf.terms[static_cast<std::size_t>(a)][static_cast<std::size_t>(k)] = v;
        term_inside[static_cast<std::size_t>(a)] += v.inside ? 1 : 0;
        ++term_points[static_cast<std::size_t>(a)];
      }
    }
    std::vector<double> ates;
    for (int s = 0; s < sims; ++s) {
      if (first[s].ok) ates.push_back(first[s].ate);
    }
    cf.ate = Compare(real.trajectory.ate.rmse, ates, options.band);
    ate_inside += cf.ate.inside ? 1 : 0;
    out.flights.push_back(std::move(cf));
  }
  for (const auto& [key, taus] : per_cell) {
    CheckedCell cell;
    cell.cell = key.first;
    cell.axis = key.second;
    int in = 0;
    for (const auto& [index, at] : taus) {
      const auto& list = at.points;
      double z = 0.0;
      int here = 0;
      for (const auto& [zi, inside_i] : list) {
        z += zi;
        here += inside_i ? 1 : 0;
      }
      cell.tau.push_back(at.tau_sum / static_cast<double>(list.size()));
      cell.mean_z.push_back(z / static_cast<double>(list.size()));
      cell.coverage.push_back(static_cast<double>(here) / static_cast<double>(list.size()));
      in += here;
      cell.points += static_cast<int>(list.size());
    }
    cell.coverage_all = cell.points > 0 ? static_cast<double>(in) / cell.points : 0.0;
    out.cells.push_back(std::move(cell));
  }
  out.passed = true;
  std::string axes, failing;
  for (int a = 0; a < 3; ++a) {
    const std::size_t ai = static_cast<std::size_t>(a);
    out.coverage[ai] = out.points[ai] > 0 ? static_cast<double>(inside[ai]) / out.points[ai] : 0.0;
    out.terms_coverage[ai] = term_points[ai] > 0 ? static_cast<double>(term_inside[ai]) / term_points[ai] : 0.0;
    axes += std::string(a ? ", " : "") + Percent(out.coverage[ai]);
    if (out.points[ai] == 0 || out.coverage[ai] < options.min_coverage) {
      out.passed = false;
      // Where the axis fails: the cell and τ range with the largest mean |z|, and its sign.
      double worst = 0.0;
      std::string where;
      for (const CheckedCell& c : out.cells) {
        if (c.axis != a) continue;
        for (std::size_t i = 0; i < c.tau.size(); ++i) {
          if (std::abs(c.mean_z[i]) > std::abs(worst)) {
            worst = c.mean_z[i];
            char b[160];
            std::snprintf(b, sizeof b, "%s at τ %.3g s", c.cell.c_str(), c.tau[i]);
            where = b;
          }
        }
      }
      char b[256];
      std::snprintf(b, sizeof b, "%s%s: the real flights lie %s the simulated ones (mean z %+.1f, %s)",
                    failing.empty() ? "" : "; ", sim::kAxisNames[ai], worst > 0 ? "above" : "below", worst, where.c_str());
      failing += b;
    }
  }
  out.ate_coverage = flights > 0 ? static_cast<double>(ate_inside) / static_cast<double>(flights) : 0.0;
  char head[256];
  std::snprintf(head, sizeof head, "%s of the real Allan points (x, y, z) inside the simulated %.0f %% band of %d copies per flight (%s needed)",
                axes.c_str(), 100.0 * options.band, sims, Percent(options.min_coverage).c_str());
  out.verdict = (out.passed ? "consistent: " : "inconsistent: ") + std::string(head) + (failing.empty() ? "" : "; " + failing);
  return out;
}

}  // namespace vodoe::doe
