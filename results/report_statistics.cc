#include "results/report_statistics.h"

#include <algorithm>
#include <optional>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>

#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>

#include "doe/scenario.h"
#include "estimation/allan/noise_fit.h"
#include "estimation/linear_model/anova.h"
#include "estimation/linear_model/diagnostics.h"
#include "estimation/linear_model/factorial_data.h"

namespace vodoe::results {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// A source whose share of the truth's sum of squares is above this is an effect of the truth;
// below it is the rounding of a constant (the sums of squares of exactly equal values).
constexpr double kTruthShareActive = 1e-12;

const doe::DesignRun& RunOf(const doe::CampaignResults& results, const doe::FlightResult& flight) {
  const auto& runs = results.design.runs;
  if (flight.run < 1 || flight.run > static_cast<int>(runs.size())) {
    throw std::out_of_range("Flight (campaign " + std::to_string(flight.campaign) + ", run " +
                            std::to_string(flight.run) + ") names a run outside the run sheet of " +
                            std::to_string(runs.size()) + " runs; the results file does not match its design.");
  }
  return runs[static_cast<std::size_t>(flight.run - 1)];
}

std::string ResponseName(const doe::CampaignResults& results, std::size_t response) {
  const std::vector<std::string> names = doe::ResponseNames(results.noise_model);
  if (response >= names.size()) {
    throw std::out_of_range("Response index " + std::to_string(response) + " is not one of the " +
                            std::to_string(names.size()) + " responses of the " +
                            estimation::NoiseModelName(results.noise_model) + " model.");
  }
  return names[response];
}

std::vector<int> CampaignsOf(const doe::CampaignResults& results) {
  std::set<int> campaigns;
  for (const auto& f : results.flights) campaigns.insert(f.campaign);
  return {campaigns.begin(), campaigns.end()};
}

std::vector<std::string> FactorNames(const doe::Design& design) {
  std::vector<std::string> names;
  for (const auto& f : design.factors) names.push_back(f.name);
  return names;
}

double Median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

// ---- Small helpers -------------------------------------------------------------------------

Moments SummarizeValues(std::vector<double> values) {
  Moments m;
  const double n = static_cast<double>(values.size());
  if (values.empty()) return {kNaN, kNaN, kNaN, kNaN};
  double sum = 0.0, sum_sq = 0.0;
  for (double v : values) {
    sum += v;
    sum_sq += v * v;
  }
  m.mean = sum / n;
  double ss = 0.0;
  for (double v : values) ss += (v - m.mean) * (v - m.mean);
  m.sd = values.size() < 2 ? kNaN : std::sqrt(ss / (n - 1.0));
  m.rms = std::sqrt(sum_sq / n);
  m.median = Median(std::move(values));
  return m;
}

bool FlightCompleted(const doe::FlightResult& flight) { return flight.status == "completed"; }

bool FlightLogged(const doe::FlightResult& flight) { return flight.status == "logged"; }

// ---- Main effects --------------------------------------------------------------------------

MainEffects ComputeMainEffects(const doe::CampaignResults& results, std::size_t response) {
  MainEffects out;
  out.response = ResponseName(results, response);
  out.campaigns = CampaignsOf(results);
  std::map<int, std::size_t> campaign_index;
  for (std::size_t k = 0; k < out.campaigns.size(); ++k) campaign_index[out.campaigns[k]] = k;

  const auto& factors = results.design.factors;
  const std::size_t nc = out.campaigns.size();
  // sums[f][level][k], counts[f][level][k]
  std::vector<std::vector<std::vector<double>>> sums(factors.size()), counts(factors.size());
  for (std::size_t f = 0; f < factors.size(); ++f) {
    sums[f].assign(factors[f].labels.size(), std::vector<double>(nc, 0.0));
    counts[f].assign(factors[f].labels.size(), std::vector<double>(nc, 0.0));
  }
  for (const auto& flight : results.flights) {
    const double y = doe::ResponseValue(flight, results.noise_model, response);
    if (!std::isfinite(y)) continue;
    const doe::DesignRun& run = RunOf(results, flight);
    const std::size_t k = campaign_index.at(flight.campaign);
    for (std::size_t f = 0; f < factors.size() && f < run.levels.size(); ++f) {
      const int level = run.levels[f].level_index;
      if (level < 0 || level >= static_cast<int>(factors[f].labels.size())) continue;  // centre run
      sums[f][static_cast<std::size_t>(level)][k] += y;
      counts[f][static_cast<std::size_t>(level)][k] += 1.0;
    }
  }
  for (std::size_t f = 0; f < factors.size(); ++f) {
    FactorLevelMeans m;
    m.factor = factors[f].name;
    m.unit = factors[f].unit;
    m.levels = factors[f].labels;
    for (std::size_t l = 0; l < m.levels.size(); ++l) {
      std::vector<double> per(nc, kNaN), present;
      for (std::size_t k = 0; k < nc; ++k) {
        if (counts[f][l][k] > 0.0) {
          per[k] = sums[f][l][k] / counts[f][l][k];
          present.push_back(per[k]);
        }
      }
      const Moments s = SummarizeValues(present);
      m.per_campaign.push_back(per);
      m.mean.push_back(s.mean);
      m.sd.push_back(s.sd);
      m.count.push_back(static_cast<int>(present.size()));
    }
    out.factors.push_back(std::move(m));
  }
  return out;
}

// ---- Effects, Lenth, Daniel ----------------------------------------------------------------

estimation::ModelTerms AnovaTerms(const doe::CampaignResults& results) {
  return estimation::ModelTerms::Parse(results.anova_model.empty() ? "2way" : results.anova_model,
                                       FactorNames(results.design));
}

std::vector<double> EffectEstimates::Estimates() const {
  std::vector<double> v;
  for (const auto& e : effects) v.push_back(e.estimate);
  return v;
}

EffectEstimates EstimateEffects(const doe::CampaignResults& results, int campaign, std::size_t response,
                                const estimation::ModelTerms& terms) {
  EffectEstimates out;
  out.response = ResponseName(results, response);
  out.campaign = campaign;
  const std::vector<std::string> names = FactorNames(results.design);
  if (terms.FactorsUsed() > names.size()) {
    throw std::out_of_range("The model terms use " + std::to_string(terms.FactorsUsed()) +
                            " factors but the design has " + std::to_string(names.size()) + ".");
  }
  for (std::size_t t = 0; t < terms.Size(); ++t) {
    for (std::size_t f : terms[t]) {
      if (results.design.factors[f].LevelCount() != 2) {
        out.error = "factor '" + names[f] + "' has " + std::to_string(results.design.factors[f].LevelCount()) +
                    " levels; effect estimates need two-level factors";
        return out;
      }
    }
  }
  std::size_t design_runs = 0;
  for (const auto& run : results.design.runs) design_runs += run.center ? 0 : 1;
  // signs[t] · y over the non-centre runs of this campaign.
  std::vector<double> contrast(terms.Size(), 0.0);
  std::vector<int> balance(terms.Size(), 0);
  std::size_t used = 0;
  for (const auto& flight : results.flights) {
    if (flight.campaign != campaign) continue;
    const doe::DesignRun& run = RunOf(results, flight);
    if (run.center) continue;
    const double y = doe::ResponseValue(flight, results.noise_model, response);
    if (!std::isfinite(y)) {
      const bool noise_term = response < NoiseTermNames(results.noise_model).size() * doe::kAxes;
      const std::string why = noise_term ? "no Allan deviation on that axis"
                                         : "identification failed" +
                                               (flight.ident.error.empty() ? "" : ": " + flight.ident.error);
      out.error = "run " + std::to_string(flight.run) + " has no value of " + out.response + " (status " +
                  flight.status + ", " + why + ")";
      return out;
    }
    for (std::size_t t = 0; t < terms.Size(); ++t) {
      int sign = 1;
      for (std::size_t f : terms[t]) sign *= run.levels.at(f).level_index == 0 ? -1 : 1;
      contrast[t] += sign * y;
      balance[t] += sign;
    }
    ++used;
  }
  if (used != design_runs || used == 0) {
    out.error = "campaign " + std::to_string(campaign) + " has " + std::to_string(used) + " of the " +
                std::to_string(design_runs) + " runs of the design";
    return out;
  }
  for (std::size_t t = 0; t < terms.Size(); ++t) {
    if (balance[t] != 0) {
      out.error = "term " + terms.Name(t, names) + " has " + std::to_string((static_cast<int>(used) + balance[t]) / 2) +
                  " runs at +1 and " + std::to_string((static_cast<int>(used) - balance[t]) / 2) +
                  " at -1 (aliased with the mean or confounded), so its contrast is not an effect";
      out.effects.clear();
      return out;
    }
    out.effects.push_back({terms.Name(t, names), contrast[t] / (static_cast<double>(used) / 2.0)});
  }
  out.ok = true;
  return out;
}

LenthMargins LenthPse(const std::vector<double>& effects, double alpha) {
  if (effects.size() < 2) {
    throw std::invalid_argument("Lenth's pseudo standard error needs at least 2 effects, got " +
                                std::to_string(effects.size()) + ".");
  }
  if (!(alpha > 0.0 && alpha < 1.0)) {
    throw std::invalid_argument("The significance level of Lenth's margins must lie in (0, 1), not " +
                                std::to_string(alpha) + ".");
  }
  std::vector<double> abs_effects;
  for (double c : effects) {
    if (!std::isfinite(c)) throw std::invalid_argument("Lenth's pseudo standard error got a non-finite effect.");
    abs_effects.push_back(std::abs(c));
  }
  LenthMargins l;
  const double m = static_cast<double>(effects.size());
  l.s0 = 1.5 * Median(abs_effects);
  std::vector<double> trimmed;
  for (double a : abs_effects) {
    if (a < 2.5 * l.s0) trimmed.push_back(a);
  }
  l.pse = trimmed.empty() ? 0.0 : 1.5 * Median(trimmed);
  l.d = m / 3.0;
  const boost::math::students_t_distribution<double> t(l.d);
  l.me = boost::math::quantile(t, 1.0 - alpha / 2.0) * l.pse;
  const double gamma = (1.0 + std::pow(1.0 - alpha, 1.0 / m)) / 2.0;
  l.sme = boost::math::quantile(t, gamma) * l.pse;
  return l;
}

std::vector<DanielPoint> DanielPlot(const EffectEstimates& effects) {
  if (!effects.ok || effects.effects.size() < 2) {
    throw std::invalid_argument("A normal probability plot of the effects of " + effects.response +
                                " needs at least 2 estimated effects" +
                                (effects.ok ? std::string(".") : "; they were not estimable: " + effects.error + "."));
  }
  const std::vector<double> v = effects.Estimates();
  const Eigen::Map<const Eigen::VectorXd> values(v.data(), static_cast<Eigen::Index>(v.size()));
  const std::vector<estimation::NormalPlotPoint> points =
      estimation::NormalProbabilityPlot(values, estimation::PlottingPosition::kBlom);
  std::vector<DanielPoint> out;
  for (const auto& p : points) {
    out.push_back({effects.effects[static_cast<std::size_t>(p.row)].term, p.value, p.normal_quantile});
  }
  return out;
}

// ---- Rejection rates -----------------------------------------------------------------------

Proportion BinomialProportion(int successes, int trials, double confidence) {
  if (trials < 0 || successes < 0 || successes > trials) {
    throw std::invalid_argument("A proportion needs 0 <= successes <= trials, got " + std::to_string(successes) +
                                " of " + std::to_string(trials) + ".");
  }
  if (!(confidence > 0.0 && confidence < 1.0)) {
    throw std::invalid_argument("The confidence of a Wilson interval must lie in (0, 1), not " +
                                std::to_string(confidence) + ".");
  }
  Proportion p{successes, trials, kNaN, kNaN, kNaN, kNaN};
  if (trials == 0) return p;
  const double n = trials, phat = successes / n;
  const double z = boost::math::quantile(boost::math::normal_distribution<double>(), 0.5 + confidence / 2.0);
  p.rate = phat;
  p.se = std::sqrt(phat * (1.0 - phat) / n);
  // Wilson score interval: (p̂ + z²/2n ± z sqrt(p̂(1−p̂)/n + z²/4n²)) / (1 + z²/n).
  const double z2 = z * z, denom = 1.0 + z2 / n;
  const double centre = (phat + z2 / (2.0 * n)) / denom;
  const double half = z * std::sqrt(phat * (1.0 - phat) / n + z2 / (4.0 * n * n)) / denom;
  // At k = 0 (k = n) the bound is exactly 0 (1); the formula leaves a rounding residue there.
  p.low = successes == 0 ? 0.0 : std::max(0.0, centre - half);
  p.high = successes == trials ? 1.0 : std::min(1.0, centre + half);
  return p;
}

std::string TruthEffectName(TruthEffect effect) {
  switch (effect) {
    case TruthEffect::kNull: return "null (type-I error)";
    case TruthEffect::kActive: return "active (power)";
    case TruthEffect::kUnknown: break;
  }
  return "unknown";
}

const RejectionRate& RejectionTable::At(std::size_t response, std::size_t source) const {
  if (response >= responses.size() || source >= sources.size()) {
    throw std::out_of_range("Rejection table cell (" + std::to_string(response) + ", " + std::to_string(source) +
                            ") is outside its " + std::to_string(responses.size()) + " x " +
                            std::to_string(sources.size()) + " cells.");
  }
  return cells[response * sources.size() + source];
}

std::vector<TruthEffect> TruthEffects(const doe::CampaignResults& results, std::size_t response,
                                      const std::vector<std::string>& sources) {
  std::vector<TruthEffect> out;
  for (double share : TruthShares(results, response, sources)) {
    out.push_back(std::isnan(share) ? TruthEffect::kUnknown
                                    : (share > kTruthShareActive ? TruthEffect::kActive : TruthEffect::kNull));
  }
  return out;
}

std::vector<double> TruthShares(const doe::CampaignResults& results, std::size_t response,
                                const std::vector<std::string>& sources) {
  std::vector<double> out(sources.size(), kNaN);
  const std::vector<std::string> terms = NoiseTermNames(results.noise_model);
  if (response >= terms.size() * doe::kAxes || results.design.runs.empty()) return out;
  const std::string& term = terms[response / doe::kAxes];
  const std::size_t axis = response % doe::kAxes;
  // The first campaign that has every run of the design.
  std::map<int, std::vector<const doe::FlightResult*>> by_campaign;
  for (const auto& f : results.flights) by_campaign[f.campaign].push_back(&f);
  const std::vector<const doe::FlightResult*>* flights = nullptr;
  for (const auto& [c, fs] : by_campaign) {
    if (fs.size() == results.design.runs.size()) {
      flights = &fs;
      break;
    }
  }
  if (flights == nullptr) return out;
  const auto& factors = results.design.factors;
  std::vector<std::vector<std::string>> labels(factors.size());
  Eigen::VectorXd y(static_cast<Eigen::Index>(flights->size()));
  for (std::size_t i = 0; i < flights->size(); ++i) {
    const doe::FlightResult& f = *(*flights)[i];
    if (!f.noise[axis].truth_known) return out;
    y(static_cast<Eigen::Index>(i)) = NoiseTermValue(f.noise[axis].truth, term);
    const doe::DesignRun& run = RunOf(results, f);
    for (std::size_t j = 0; j < factors.size(); ++j) labels[j].push_back(run.levels.at(j).label);
  }
  try {
    estimation::FactorialData data;
    for (std::size_t j = 0; j < factors.size(); ++j) data.AddQualitative(factors[j].name, labels[j]);
    const estimation::AnovaModel model(data, AnovaTerms(results), {.type = estimation::SumOfSquares::kTypeIII});
    const estimation::AnovaTable table = model.Analyze(y);
    for (std::size_t s = 0; s < sources.size(); ++s) {
      const auto& names = model.TermNames();
      const auto it = std::find(names.begin(), names.end(), sources[s]);
      if (it == names.end()) continue;
      const double ss = table.sources[static_cast<std::size_t>(it - names.begin())].ss;
      out[s] = table.total.ss > 0.0 ? ss / table.total.ss : 0.0;
    }
  } catch (const std::invalid_argument&) {
    // The model cannot be fitted to this design (no error df, inestimable term): the campaign
    // ANOVA could not have been either, so the truth's effect stays unknown.
  }
  return out;
}

RejectionTable RejectionRates(const doe::CampaignResults& results, double alpha, double confidence) {
  if (!(alpha > 0.0 && alpha < 1.0)) {
    throw std::invalid_argument("The significance level of the rejection rates must lie in (0, 1), not " +
                                std::to_string(alpha) + ".");
  }
  RejectionTable table;
  table.alpha = alpha;
  table.responses = doe::ResponseNames(results.noise_model);
  for (const auto& c : results.anova) {
    for (const auto& r : c.responses) {
      if (!r.ok) continue;
      for (const auto& s : r.sources) {
        if (std::find(table.sources.begin(), table.sources.end(), s.name) == table.sources.end()) {
          table.sources.push_back(s.name);
        }
      }
    }
  }
  const std::size_t ns = table.sources.size();
  std::vector<int> successes(table.responses.size() * ns, 0), trials(successes.size(), 0),
      failed(successes.size(), 0);
  for (const auto& c : results.anova) {
    for (const auto& r : c.responses) {
      const auto row = std::find(table.responses.begin(), table.responses.end(), r.response);
      if (row == table.responses.end()) continue;
      const std::size_t i = static_cast<std::size_t>(row - table.responses.begin());
      for (std::size_t s = 0; s < ns; ++s) {
        if (!r.ok) {
          ++failed[i * ns + s];
          continue;
        }
        for (const auto& src : r.sources) {
          if (src.name != table.sources[s]) continue;
          ++trials[i * ns + s];
          if (src.p < alpha) ++successes[i * ns + s];
        }
      }
    }
  }
  for (std::size_t i = 0; i < table.responses.size(); ++i) {
    const std::vector<TruthEffect> truth = TruthEffects(results, i, table.sources);
    const std::vector<double> shares = TruthShares(results, i, table.sources);
    for (std::size_t s = 0; s < ns; ++s) {
      RejectionRate cell;
      cell.response = table.responses[i];
      cell.source = table.sources[s];
      cell.rejected = BinomialProportion(successes[i * ns + s], trials[i * ns + s], confidence);
      cell.not_analysed = failed[i * ns + s];
      cell.truth = truth[s];
      cell.truth_share = shares[s];
      table.cells.push_back(cell);
    }
  }
  return table;
}

void AddNullSourceChecks(const doe::CampaignResults& results, RejectionTable& table, const doe::Scenario* scenario) {
  std::optional<doe::Scenario> own;
  for (std::size_t i = 0; i < table.responses.size(); ++i) {
    std::vector<std::string> sources;
    std::vector<doe::RejectionCount> observed;
    std::vector<std::size_t> columns;
    for (std::size_t s = 0; s < table.sources.size(); ++s) {
      const RejectionRate& c = table.At(i, s);
      if (c.truth != TruthEffect::kNull || c.rejected.trials == 0) continue;
      sources.push_back(c.source);
      observed.push_back({c.rejected.trials, c.rejected.successes});
      columns.push_back(s);
    }
    if (sources.empty()) continue;
    if (scenario == nullptr) {
      if (!own) {
        try {
          own.emplace(doe::LoadScenarioText(results.scenario_text, results.scenario_name));
        } catch (const std::exception&) {
          return;  // a results file whose scenario no longer loads: the rates stand unexplained
        }
      }
      scenario = &*own;
    }
    const std::vector<doe::NullSourceCheck> checks =
        doe::CheckNullSourcesOfRun(*scenario, results.design, results.flights, i, sources, observed, table.alpha);
    for (std::size_t k = 0; k < columns.size(); ++k) table.cells[i * table.sources.size() + columns[k]].null_check = checks[k];
  }
}

// ---- Noise terms against the truth ---------------------------------------------------------

std::vector<std::string> NoiseTermNames(estimation::NoiseModelKind model) {
  switch (model) {
    case estimation::NoiseModelKind::kNK: return {"N", "K"};
    case estimation::NoiseModelKind::kNKGM: return {"N", "K", "T_B", "Q_B"};
    case estimation::NoiseModelKind::kNKGMR:
    case estimation::NoiseModelKind::kAuto: return {"N", "K", "T_B", "Q_B", "R"};
  }
  return {};
}

double NoiseTermValue(const estimation::NoiseTerms& terms, const std::string& name) {
  if (name == "N") return terms.n;
  if (name == "K") return terms.k;
  if (name == "T_B") return terms.t_b;
  if (name == "Q_B") return terms.q_b;
  if (name == "R") return terms.r;
  throw std::invalid_argument("'" + name + "' is not a noise term; expected N, K, T_B, Q_B or R.");
}

std::string NoiseTermUnit(const std::string& name) {
  if (name == "N") return "m·√s";  // √ not ^½: the figures use gnuplot's noenhanced text
  if (name == "K") return "m/√s";
  if (name == "T_B") return "s";
  if (name == "Q_B") return "m²/s";
  if (name == "R") return "m/s";
  throw std::invalid_argument("'" + name + "' is not a noise term; expected N, K, T_B, Q_B or R.");
}

std::vector<BiasSummary> NoiseTermBias(const doe::CampaignResults& results) {
  std::vector<BiasSummary> out;
  for (const std::string& term : NoiseTermNames(results.noise_model)) {
    for (int axis = 0; axis < doe::kAxes; ++axis) {
      BiasSummary b;
      b.term = term;
      b.axis = axis;
      for (const auto& flight : results.flights) {
        const doe::AxisNoiseResult& a = flight.noise[static_cast<std::size_t>(axis)];
        const double truth = NoiseTermValue(a.truth, term), fit = NoiseTermValue(a.fit, term);
        if (FlightCompleted(flight) && !a.tau.empty() && a.truth_known && truth > 0.0 && std::isfinite(truth) && std::isfinite(fit)) {
          b.relative_errors.push_back(fit / truth - 1.0);
        } else {
          ++b.excluded;
        }
      }
      const Moments m = SummarizeValues(b.relative_errors);
      b.mean = m.mean;
      b.sd = m.sd;
      b.median = m.median;
      b.rmse = m.rms;
      out.push_back(std::move(b));
    }
  }
  return out;
}

// ---- Allan components ----------------------------------------------------------------------

AllanComponents AllanFitComponents(const estimation::NoiseTerms& terms, const std::vector<double>& tau) {
  AllanComponents c;
  c.tau = tau;
  for (double t : tau) {
    c.total.push_back(std::sqrt(estimation::ModelAvar(terms, t)));
    c.white.push_back(terms.n > 0.0 ? std::sqrt(estimation::WhiteNoiseAvar(terms.n, t)) : 0.0);
    c.random_walk.push_back(terms.k > 0.0 ? std::sqrt(estimation::RandomWalkAvar(terms.k, t)) : 0.0);
    c.gauss_markov.push_back(terms.q_b > 0.0 && terms.t_b > 0.0
                                 ? std::sqrt(estimation::GaussMarkovAvar(terms.t_b, terms.q_b, t))
                                 : 0.0);
    c.rate_ramp.push_back(terms.r > 0.0 ? std::sqrt(estimation::RateRampAvar(terms.r, t)) : 0.0);
  }
  return c;
}

std::vector<double> LogSpaced(double low, double high, int points) {
  if (!(low > 0.0 && low < high && std::isfinite(high)) || points < 2) {
    throw std::invalid_argument("A log-spaced grid needs 0 < low < high and at least 2 points, got low " +
                                std::to_string(low) + ", high " + std::to_string(high) + ", " +
                                std::to_string(points) + " points.");
  }
  std::vector<double> v(static_cast<std::size_t>(points));
  const double a = std::log(low), b = std::log(high);
  for (int i = 0; i < points; ++i) v[static_cast<std::size_t>(i)] = std::exp(a + (b - a) * i / (points - 1));
  v.front() = low;
  v.back() = high;
  return v;
}

}  // namespace vodoe::results
