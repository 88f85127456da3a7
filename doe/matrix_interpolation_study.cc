#include "doe/matrix_interpolation_study.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include <Eigen/Dense>

#include "doe/flight_analysis.h"
#include "doe/flight_setup.h"
#include "estimation/subspace/model_invariants.h"

namespace vodoe::doe {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kBases[] = {"identified", "output"};

double Median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::vector<double> EigAbs(const Eigen::MatrixXd& a) {
  const Eigen::VectorXcd eig = estimation::SortedEigenvalues(a);
  std::vector<double> out;
  for (Eigen::Index i = 0; i < eig.size(); ++i) out.push_back(std::abs(eig[i]));
  return out;
}

// Sums over campaigns for one InterpolationLevel.
struct LevelSums {
  int campaigns = 0, predictor_stable = 0, a_stable = 0, eig_n = 0;
  double radius = 0.0, linear = 0.0;
  std::vector<double> eig_sum, eig_sq_error;
  std::vector<double> h2, h2_noise, freq;
};

}  // namespace

estimation::InnovationForm InterpolatedModels::At(double x) const {
  const Eigen::MatrixXd s = innovation_cov.Evaluate(x);
  return estimation::MakeInnovationForm(A.Evaluate(x), B.Evaluate(x), C.Evaluate(x), K.Evaluate(x),
                                        0.5 * (s + s.transpose()));
}

IdentResult ToOutputBasis(const IdentResult& model) {
  if (model.C.rows() != model.C.cols() || model.C.rows() == 0) {
    throw std::invalid_argument("The output basis needs a square C (order = outputs), but C is " +
                                std::to_string(model.C.rows()) + "x" + std::to_string(model.C.cols()) + ".");
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(model.C);
  const Eigen::VectorXd s = svd.singularValues();
  const double condition = s[s.size() - 1] > 0.0 ? s[0] / s[s.size() - 1] : std::numeric_limits<double>::infinity();
  if (!(condition < 1e12)) {
    throw std::invalid_argument("The output basis needs an invertible C, but its condition number is " +
                                std::to_string(condition) + ".");
  }
  // x' = T x with T = C: A' = T A T⁻¹, B' = T B, C' = C T⁻¹ = I, K' = T K.
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(model.C);
  IdentResult out = model;
  out.A = model.C * model.A * lu.inverse();
  out.B = model.C * model.B;
  out.K = model.C * model.K;
  out.C = Eigen::MatrixXd::Identity(model.C.rows(), model.C.cols());
  return out;
}

InterpolatedModels InterpolateModels(const std::vector<IdentResult>& models, const std::vector<double>& tav,
                                     const MatrixInterpolationStudyOptions& options) {
  estimation::MatrixInterpolationOptions o;
  o.mean_difference_threshold = options.mean_difference_threshold;
  o.range_difference_threshold = options.range_difference_threshold;
  const Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(tav.data(), static_cast<Eigen::Index>(tav.size()));
  std::vector<Eigen::MatrixXd> a, b, c, k, s;
  for (const IdentResult& m : models) {
    a.push_back(m.A);
    b.push_back(m.B);
    c.push_back(m.C);
    k.push_back(m.K);
    s.push_back(m.innovation_cov);
  }
  InterpolatedModels out;
  out.A = estimation::InterpolateMatrices(a, x, o);  // eq. 4.71
  out.B = estimation::InterpolateMatrices(b, x, o);  // eq. 4.72
  out.C = estimation::InterpolateMatrices(c, x, o);  // eq. 4.73
  out.K = estimation::InterpolateMatrices(k, x, o);  // eq. 4.74
  out.innovation_cov = estimation::InterpolateMatrices(s, x, o);  // Σe: not in the thesis, for the noise channel
  return out;
}

std::vector<std::vector<const FlightResult*>> CompleteCampaigns(const CampaignResults& results, bool identified,
                                                                int* skipped) {
  const std::size_t runs = results.design.runs.size();
  std::vector<std::vector<const FlightResult*>> complete;
  std::map<int, std::vector<const FlightResult*>> by_campaign;
  for (const FlightResult& f : results.flights) by_campaign[f.campaign].push_back(&f);
  for (int c = 0; c < results.campaigns; ++c) {
    std::vector<const FlightResult*>& flights = by_campaign[c];
    std::sort(flights.begin(), flights.end(), [](const FlightResult* a, const FlightResult* b) { return a->run < b->run; });
    bool ok = runs > 0 && flights.size() == runs;
    for (std::size_t k = 0; ok && k < runs; ++k) {
      ok = flights[k]->run == static_cast<int>(k + 1) && flights[k]->status == "completed" &&
           (!identified || flights[k]->ident.ok);
    }
    if (ok) {
      complete.push_back(flights);
    } else if (skipped != nullptr) {
      ++*skipped;
    }
  }
  return complete;
}

PrimaryIdentification PrimaryIdentificationOf(const FlightResult& flight, const Scenario& scenario) {
  if (!flight.ident_variants.empty()) return {flight.ident_variants.front().method, flight.ident_variants.front().input};
  return {scenario.analysis.ident.methods.front().name, IdentInputName(scenario.analysis.ident.inputs.front())};
}

MatrixInterpolationStudy RunMatrixInterpolationStudy(const CampaignResults& results, const Scenario& scenario,
                                                     const MatrixInterpolationStudyOptions& options) {
  MatrixInterpolationStudy study;
  study.threshold = options.mean_difference_threshold;
  const Design& design = results.design;
  study.tav_factor = scenario.simulation.factors.tav;
  int tav_index = -1;
  for (std::size_t i = 0; i < design.factors.size(); ++i) {
    if (design.factors[i].name == study.tav_factor) tav_index = static_cast<int>(i);
  }
  if (tav_index < 0 || !design.factors[static_cast<std::size_t>(tav_index)].IsQuantitative() ||
      design.factors[static_cast<std::size_t>(tav_index)].LevelCount() < 2) {
    study.notes.push_back("no interpolation: the TAV factor '" + study.tav_factor +
                          "' is not a quantitative design factor with two or more levels");
    return study;
  }
  {
    std::vector<double> values = design.factors[static_cast<std::size_t>(tav_index)].values;
    std::sort(values.begin(), values.end());
    values.erase(std::unique(values.begin(), values.end()), values.end());
    study.tav_levels = values;
  }
  const std::size_t runs = design.runs.size();
  if (runs == 0) return study;
  const auto tav_of = [&](const FlightResult& f) {
    return FactorValues(design, design.runs[static_cast<std::size_t>(f.run - 1)]).at(study.tav_factor);
  };

  // Complete campaigns in run order, every identification ok.
  const std::vector<std::vector<const FlightResult*>> complete = CompleteCampaigns(results, true, &study.skipped_campaigns);
  if (complete.empty()) {
    study.notes.push_back("no interpolation: no campaign is complete with every flight identified");
    return study;
  }
  const PrimaryIdentification primary = PrimaryIdentificationOf(*complete.front().front(), scenario);
  study.method = primary.method;
  study.input = primary.input;
  const IdentInput input = ParseIdentInput(study.input);

  // The truth at each TAV level, seen from the identification input: its minimum-phase form (the
  // generator's own where its A − K C is stable), the model the identified ones can converge to.
  std::map<double, estimation::InnovationForm> truth;
  study.truth_known = true;
  for (const FlightResult* f : complete.front()) {
    if (!f->state_space_truth.alone) study.truth_known = false;
  }
  if (study.truth_known) {
    for (const FlightResult* f : complete.front()) truth[tav_of(*f)] = ReachableModelForInput(f->state_space_truth, input);
    for (double v : study.tav_levels) {
      if (!truth.count(v)) study.truth_known = false;
    }
  }

  const bool hold_out = study.tav_levels.size() >= 3;
  std::map<std::tuple<int, bool, double>, LevelSums> sums;  // (basis, held out, tav)
  int used = 0;
  for (const std::vector<const FlightResult*>& flights : complete) {
    std::vector<double> tav;
    std::vector<IdentResult> identified;
    for (const FlightResult* f : flights) {
      tav.push_back(tav_of(*f));
      identified.push_back(f->ident);
    }
    bool campaign_used = false;
    for (int basis = 0; basis < 2; ++basis) {
      std::vector<IdentResult> models;
      try {
        if (basis == 0) {
          models = identified;
        } else {
          for (const IdentResult& m : identified) models.push_back(ToOutputBasis(m));
        }
      } catch (const std::invalid_argument&) {
        continue;  // no output basis for this campaign (a singular C, an order other than 3)
      }
      for (const bool held_out : {false, true}) {
        if (held_out && !hold_out) continue;
        for (const double level : study.tav_levels) {
          std::vector<IdentResult> fit_models;
          std::vector<double> fit_tav;
          for (std::size_t i = 0; i < models.size(); ++i) {
            if (held_out && tav[i] == level) continue;
            fit_models.push_back(models[i]);
            fit_tav.push_back(tav[i]);
          }
          InterpolatedModels interpolated;
          try {
            interpolated = InterpolateModels(fit_models, fit_tav, options);
          } catch (const std::invalid_argument&) {
            continue;
          }
          campaign_used = true;
          const estimation::InnovationForm m = interpolated.At(level);
          LevelSums& s = sums[{basis, held_out, level}];
          ++s.campaigns;
          const double radius_p = estimation::SpectralRadius(m.model.A - m.K * m.model.C);
          const double radius_a = estimation::SpectralRadius(m.model.A);
          s.radius += radius_p;
          if (radius_p < 1.0) ++s.predictor_stable;
          if (radius_a < 1.0) ++s.a_stable;
          s.linear += interpolated.A.LinearEntries() + interpolated.B.LinearEntries() + interpolated.C.LinearEntries() +
                      interpolated.K.LinearEntries();
          if (study.truth_known) {
            const estimation::InnovationForm& t = truth.at(level);
            const std::vector<double> eig = EigAbs(m.model.A), eig_true = EigAbs(t.model.A);
            if (eig.size() == eig_true.size()) {
              ++s.eig_n;
              s.eig_sum.resize(eig.size(), 0.0);
              s.eig_sq_error.resize(eig.size(), 0.0);
              for (std::size_t i = 0; i < eig.size(); ++i) {
                s.eig_sum[i] += eig[i];
                s.eig_sq_error[i] += (eig[i] - eig_true[i]) * (eig[i] - eig_true[i]);
              }
            }
            if (radius_a < 1.0) {
              try {
                const estimation::ModelComparison c = estimation::CompareInnovationModels(m, t, options.grid_points);
                if (std::isfinite(c.rel_h2_error)) s.h2.push_back(c.rel_h2_error);
                if (std::isfinite(c.rel_h2_noise_error)) s.h2_noise.push_back(c.rel_h2_noise_error);
                if (std::isfinite(c.rel_freq_error)) s.freq.push_back(c.rel_freq_error);
              } catch (const std::exception&) {
                // a comparison that cannot be made (H2 of an unstable model) is left out
              }
            }
          }
        }
      }
    }
    if (campaign_used) ++used;
  }
  study.campaigns = used;
  for (const auto& [key, s] : sums) {
    const auto& [basis, held_out, level] = key;
    InterpolationLevel l;
    l.basis = kBases[basis];
    l.tav = level;
    l.held_out = held_out;
    l.campaigns = s.campaigns;
    l.predictor_stable = s.predictor_stable;
    l.a_stable = s.a_stable;
    l.predictor_stable_rate = s.campaigns ? static_cast<double>(s.predictor_stable) / s.campaigns : kNaN;
    l.a_stable_rate = s.campaigns ? static_cast<double>(s.a_stable) / s.campaigns : kNaN;
    l.mean_predictor_radius = s.campaigns ? s.radius / s.campaigns : kNaN;
    l.mean_linear_entries = s.campaigns ? s.linear / s.campaigns : kNaN;
    l.truth_known = study.truth_known;
    l.true_predictor_radius = kNaN;
    if (study.truth_known) {
      const estimation::InnovationForm& t = truth.at(level);
      l.true_predictor_radius = estimation::SpectralRadius(t.model.A - t.K * t.model.C);
      l.eig_abs_true = EigAbs(t.model.A);
      for (std::size_t i = 0; i < s.eig_sum.size(); ++i) {
        l.eig_abs_mean.push_back(s.eig_sum[i] / s.eig_n);
        l.eig_abs_rmse.push_back(std::sqrt(s.eig_sq_error[i] / s.eig_n));
      }
    }
    l.compared = static_cast<int>(s.h2.size());
    l.median_rel_h2_error = Median(s.h2);
    l.median_rel_h2_noise_error = Median(s.h2_noise);
    l.median_rel_freq_error = Median(s.freq);
    study.levels.push_back(l);
  }
  if (!hold_out) {
    study.notes.push_back("no held-out TAV level: the design has " + std::to_string(study.tav_levels.size()) +
                          " TAV levels, and a line fitted without one needs at least 3");
  }
  return study;
}

}  // namespace vodoe::doe
