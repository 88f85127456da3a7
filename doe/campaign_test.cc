#include "doe/campaign_test.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "doe/bootstrap_draws.h"
#include "doe/wild_bootstrap_draws.h"
#include "estimation/linear_model/censored_regression.h"
#include "estimation/linear_model/weighted_anova.h"

namespace vodoe::doe {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

CampaignTest::CampaignTest(const AnalysisSpec::Anova& spec, const estimation::AnovaModel& model, std::vector<int> strata,
                           std::uint64_t seed)
    : spec_(spec), model_(model), strata_(std::move(strata)), seed_(seed) {
  if (static_cast<Eigen::Index>(strata_.size()) != model.Runs()) {
    throw std::invalid_argument("The campaign test was given strata for " + std::to_string(strata_.size()) +
                                " runs; the model has " + std::to_string(model.Runs()) + ".");
  }
  if (spec_.test == AnovaTest::kPermutation) permutation_.emplace(model_);
  if (spec_.test == AnovaTest::kTobit) scale_design_ = TobitScaleDesign(spec_, model_);
  if (spec_.test == AnovaTest::kWild) wild_.emplace(model_.Design(), spec_.hc);
}

Eigen::MatrixXd TobitScaleDesign(const AnalysisSpec::Anova& spec, const estimation::AnovaModel& model) {
  if (spec.scale == TobitScale::kCommon) return {};
  const estimation::DesignMatrix& dm = model.Design();
  const std::vector<std::string>& names = model.TermNames();
  std::vector<std::size_t> chosen;
  std::string mains;
  for (std::size_t t = 0; t < names.size(); ++t) {
    if (model.Terms().Terms()[t].size() != 1) continue;
    mains += (mains.empty() ? "" : ", ") + names[t];
    if (spec.scale == TobitScale::kMain) chosen.push_back(t);
  }
  for (const std::string& factor : spec.scale == TobitScale::kFactors ? spec.scale_factors : std::vector<std::string>{}) {
    const auto it = std::find(names.begin(), names.end(), factor);
    if (it == names.end() || model.Terms().Terms()[static_cast<std::size_t>(it - names.begin())].size() != 1) {
      throw std::invalid_argument("analysis.anova.scale names '" + factor + "', which is not a main effect of the "
                                  "ANOVA model; its main effects are " + mains + ".");
    }
    chosen.push_back(static_cast<std::size_t>(it - names.begin()));
  }
  Eigen::Index columns = 1;
  for (std::size_t t : chosen) columns += dm.term_columns[t];
  Eigen::MatrixXd z(dm.matrix.rows(), columns);
  z.col(0).setOnes();
  Eigen::Index at = 1;
  for (std::size_t t : chosen) {
    z.middleCols(at, dm.term_columns[t]) = dm.matrix.middleCols(dm.term_start[t], dm.term_columns[t]);
    at += dm.term_columns[t];
  }
  return z;
}

CampaignTestResult CampaignTest::Analyze(const Eigen::VectorXd& y, const Eigen::VectorXd& se,
                                         const Eigen::VectorXd& limits, PermutationKey key) const {
  CampaignTestResult out;
  out.table = model_.Analyze(y);  // checks the length and that every value is finite
  switch (spec_.test) {
    case AnovaTest::kF:
      if (spec_.weights == AnovaWeights::kFitSe) {
        if (se.size() != y.size()) {
          throw std::invalid_argument("The weighted ANOVA was given " + std::to_string(se.size()) +
                                      " standard errors for " + std::to_string(y.size()) + " runs.");
        }
        const Eigen::VectorXd w = FitSeWeights(se);
        const estimation::WeightedAnova a = estimation::WeightedTypeIII(model_.Design(), y, w);
        for (std::size_t t = 0; t < out.table.sources.size(); ++t) {
          estimation::AnovaRow& row = out.table.sources[t];
          row.ss = a.ss[t];
          row.ms = row.ss / row.df;
          row.f = a.f[t];
          row.p = a.p[t];
        }
        out.table.error.ss = a.error_ss;
        out.table.error.ms = a.error_ss / a.error_df;
        const double mean = w.dot(y) / w.sum();
        out.table.total.ss = (w.array() * (y.array() - mean).square()).sum();
      }
      break;
    case AnovaTest::kPermutation: {
      key.seed = seed_;
      key.runs = static_cast<std::uint32_t>(model_.Runs());
      const estimation::PermutationResult r =
          permutation_->Test(y, WithinStratumPermutations(strata_, spec_.permutations, key));
      for (std::size_t t = 0; t < out.table.sources.size(); ++t) out.table.sources[t].p = r.p[t];
      break;
    }
    case AnovaTest::kTobit: {
      const Eigen::VectorXd bound = limits.size() == 0 ? Eigen::VectorXd::Zero(y.size()) : limits;
      key.seed = seed_;
      key.runs = static_cast<std::uint32_t>(model_.Runs());
      estimation::CensoredTestOptions options;
      options.scale_design = scale_design_;
      options.bootstrap = spec_.bootstrap;
      options.normals = [&](std::size_t t) { return BootstrapNormals(t, spec_.bootstrap, key); };
      const estimation::CensoredAnova c = estimation::CensoredTypeIII(model_, y, bound, {}, options);
      if (!c.ok) {
        out.error = c.error;
        return out;
      }
      for (int failed : c.failed_draws) out.failed_draws += failed;
      for (std::size_t t = 0; t < out.table.sources.size(); ++t) {
        out.table.sources[t].f = c.f[t];
        out.table.sources[t].p = c.p[t];
      }
      break;
    }
    case AnovaTest::kWild: {
      key.seed = seed_;
      key.runs = static_cast<std::uint32_t>(model_.Runs());
      const estimation::WildBootstrapResult w = wild_->Test(
          y, [&](std::size_t t) { return WildMultipliers(t, spec_.bootstrap, spec_.auxiliary, key); });
      for (int undefined : w.undefined_draws) out.failed_draws += undefined;
      for (std::size_t t = 0; t < out.table.sources.size(); ++t) {
        out.table.sources[t].f = w.w[t] / out.table.sources[t].df;
        out.table.sources[t].p = w.p[t];
      }
      break;
    }
  }
  out.ok = true;
  return out;
}

std::vector<int> StrataOf(const Design& design) {
  std::vector<int> strata;
  for (const DesignRun& run : design.runs) strata.push_back(run.block);
  return strata;
}

double ResponseStandardError(const FlightResult& flight, estimation::NoiseModelKind model, std::size_t index) {
  const std::size_t noise = ResponseNames(model).size() - 5;  // the last five are model characteristics
  if (index >= noise) return kNaN;
  const AxisNoiseResult& axis = flight.noise[index % kAxes];
  if (axis.tau.empty()) return kNaN;
  // The terms of every noise model are a prefix of N, K, T_B, Q_B, R (ResponseNames' order).
  const estimation::NoiseTermErrors& se = axis.se;
  const double values[] = {se.n, se.k, se.t_b, se.q_b, se.r};
  return values[index / kAxes];
}

Eigen::VectorXd FitSeWeights(const Eigen::VectorXd& se) {
  double largest = 0.0;
  for (Eigen::Index i = 0; i < se.size(); ++i) {
    if (std::isfinite(se[i]) && se[i] > 0.0) largest = std::max(largest, se[i]);
  }
  Eigen::VectorXd w = Eigen::VectorXd::Ones(se.size());
  if (largest == 0.0) return w;
  for (Eigen::Index i = 0; i < se.size(); ++i) {
    const double s = std::isfinite(se[i]) && se[i] > 0.0 ? se[i] : largest;
    w[i] = 1.0 / (s * s);
  }
  return w;
}

}  // namespace vodoe::doe
