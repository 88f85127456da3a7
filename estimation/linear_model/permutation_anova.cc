#include "estimation/linear_model/permutation_anova.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "estimation/linear_model/reduced_model_basis.h"

namespace vodoe::estimation {

namespace {

// A permuted statistic counts as "at least as large" within this relative round-off of the
// observed one: F*_b of the identity permutation is F itself computed along another path, and
// ties of exactly equal statistics (symmetric designs) must count as ties.
constexpr double kTieTolerance = 1e-10;

}  // namespace

PermutationAnova::PermutationAnova(const AnovaModel& model) : model_(model) {
  if (model.Type() != SumOfSquares::kTypeIII) {
    throw std::invalid_argument(
        "The permutation test is the Type III one (each term against every other term); the model has Type " +
        std::to_string(static_cast<int>(model.Type())) + " sums of squares.");
  }
  reduced_basis_ = TypeIIIReducedBases(model.Design());
}

PermutationResult PermutationAnova::Test(const Eigen::Ref<const Eigen::VectorXd>& y,
                                         const Eigen::MatrixXi& permutations) const {
  const Eigen::Index n = model_.Runs();
  if (y.size() != n || permutations.rows() != n) {
    throw std::invalid_argument("The permutation test was given " + std::to_string(y.size()) + " values and permutations of " +
                                std::to_string(permutations.rows()) + " runs for a design of " + std::to_string(n) +
                                " runs.");
  }
  for (Eigen::Index b = 0; b < permutations.cols(); ++b) {
    std::vector<bool> seen(static_cast<std::size_t>(n), false);
    for (Eigen::Index i = 0; i < n; ++i) {
      const int k = permutations(i, b);
      if (k < 0 || k >= n || seen[static_cast<std::size_t>(k)]) {
        throw std::invalid_argument("Column " + std::to_string(b + 1) + " of the permutations is not a permutation of the " +
                                    std::to_string(n) + " runs (entry " + std::to_string(i + 1) + " is " +
                                    std::to_string(k) + ").");
      }
      seen[static_cast<std::size_t>(k)] = true;
    }
  }
  AnovaBatch batch;
  model_.AnalyzeMany(y, batch, /*p_values=*/false);  // checks y is finite
  const std::size_t terms = reduced_basis_.size();
  PermutationResult result;
  result.permutations = static_cast<int>(permutations.cols());
  result.f.assign(terms, std::numeric_limits<double>::quiet_NaN());
  result.p.assign(terms, std::numeric_limits<double>::quiet_NaN());
  const Eigen::Index b_count = permutations.cols();
  Eigen::MatrixXd permuted(n, b_count + 1);
  AnovaBatch null;
  for (std::size_t t = 0; t < terms; ++t) {
    const auto row = static_cast<Eigen::Index>(t);
    result.f[t] = batch.f(row, 0);
    // Step 1: the reduced model's residuals e_t = (I − P_A) y.
    const Eigen::MatrixXd& q = reduced_basis_[t];
    const Eigen::VectorXd e = ResidualOn(q, y);
    // Step 2: column 0 is e_t itself (the observed F along the permuted path), then π_b e_t.
    permuted.col(0) = e;
    for (Eigen::Index b = 0; b < b_count; ++b) {
      for (Eigen::Index i = 0; i < n; ++i) permuted(i, b + 1) = e[permutations(i, b)];
    }
    model_.AnalyzeMany(permuted, null, /*p_values=*/false);
    const double observed = null.f(row, 0);
    if (!std::isfinite(observed)) continue;  // y lies in the reduced model: no error to permute
    // Step 3: the +1 correction counts the observed arrangement among the B + 1.
    int at_least = 0;
    for (Eigen::Index b = 1; b <= b_count; ++b) {
      if (null.f(row, b) >= observed * (1.0 - kTieTolerance)) ++at_least;
    }
    result.p[t] = (1.0 + at_least) / (1.0 + static_cast<double>(b_count));
  }
  return result;
}

}  // namespace vodoe::estimation
