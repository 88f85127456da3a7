// Matrix-entry interpolation in one factor (thesis section 4.3, eq. 4.71–4.74): given the
// matrices identified in each run (A, B, C, K of the state-space models and predictors) and the
// value x of one factor in each run, every entry whose mean differs between the factor's levels
// by more than a stated threshold gets a least-squares line a + b·x over all runs; every other
// entry gets a constant, the mean of all runs.
//
//   MatrixInterpolationOptions options{.mean_difference_threshold = 0.01};
//   MatrixModel c = InterpolateMatrices(c_per_run, tav_per_run, options);
//   c.Format("x");        // "[0.068151 - 0.1236792x, …; …]" as in eq. 4.73
//   c.Evaluate(0.5);      // the matrix at x = 0.5
//
// The thesis chose the entries by eye from two indicators: the difference between the level
// means (given more weight, "more conservative") and the difference between the ranges covered
// at the two levels. Both are computed here for every entry; the mean difference decides,
// optionally together with the range difference (an entry is then linear if either exceeds its
// threshold). With more than two levels "difference" is max - min over the levels.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace vodoe::estimation {

struct MatrixInterpolationOptions {
  // An entry is modelled linearly in x when |difference of its level means| exceeds this, in
  // the entries' own units. Must be >= 0.
  double mean_difference_threshold = 0.0;
  // If > 0, an entry whose level ranges (max - min within a level) differ by more than this is
  // modelled linearly too. 0 disables the range indicator (the thesis weighted it less).
  double range_difference_threshold = 0.0;
  // Significant digits of Format(); the thesis prints 7.
  int digits = 7;
};

struct EntryModel {
  bool linear = false;
  double intercept = 0.0;  // a (the constant when !linear)
  double slope = 0.0;      // b (0 when !linear)
  double mean_difference = 0.0;   // indicator 1: max - min of the level means
  double range_difference = 0.0;  // indicator 2: max - min of the within-level ranges
};

struct MatrixModel {
  Eigen::Index rows = 0, cols = 0;
  std::vector<EntryModel> entries;  // row-major
  int digits = 7;
  const EntryModel& Entry(Eigen::Index i, Eigen::Index j) const { return entries[static_cast<std::size_t>(i * cols + j)]; }
  // The matrix at factor value x.
  Eigen::MatrixXd Evaluate(double x) const;
  // "[a11, a12 + b12x; …]" in the form of eq. 4.71–4.74, `variable` naming the factor.
  std::string Format(const std::string& variable = "x") const;
  // Number of entries modelled linearly.
  int LinearEntries() const;
};

// Throws std::invalid_argument when the matrices differ in size, a value is not finite (naming
// the run and entry), the number of factor values differs from the number of matrices, the factor
// takes fewer than two distinct values, or a threshold is negative.
MatrixModel InterpolateMatrices(const std::vector<Eigen::MatrixXd>& matrices,
                                const Eigen::Ref<const Eigen::VectorXd>& factor_values,
                                const MatrixInterpolationOptions& options = {});

}  // namespace vodoe::estimation
