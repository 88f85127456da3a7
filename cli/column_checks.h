// Checks of the CSV columns that `vodoe anova` and `vodoe regress` compute with, so that data the
// arithmetic cannot carry is refused naming the column and line instead of printing t = inf or
// R² = nan: factor levels that are NaN or infinite, responses without variation, and values
// so large that their sums of squares overflow double precision.
//
//   const Eigen::VectorXd y = CheckedResponse(table, "e_max", rows);   // all rows: {}
//   const std::vector<std::string> levels = CheckedLevels(table, "height");
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "results/csv_table.h"

namespace vodoe::cli {

// The largest magnitude of a value taken into a sum of squares: its square (1e300) summed over
// up to 1e8 rows stays below the largest double (1.8e308).
inline constexpr double kLargestMagnitude = 1e150;

// Throws std::invalid_argument "FILE:LINE: column 'c' …" unless every value in `values` (the
// column `what` at table rows `rows`, or every row when `rows` is empty) is finite and within
// ±kLargestMagnitude. `what` names the column or term ("height*tav") in the message.
void CheckMagnitude(const results::CsvTable& table, const std::string& what, const Eigen::VectorXd& values,
                    const std::vector<std::size_t>& rows = {});

// The response column: finite, within ±kLargestMagnitude, and not constant over `rows` (every
// row when empty) — a constant response has no variation for a model to explain. `group` is
// added to the message (" for yf = no") when the rows are one group of --by.
Eigen::VectorXd CheckedResponse(const results::CsvTable& table, const std::string& name,
                                const std::vector<std::size_t>& rows = {}, const std::string& group = "");

// The residual sum of squares below which a fit is exact to round-off: a residual standard
// deviation under 1e-9 of the response's spread, far below any measured response's resolution
// (a perfect fit in double precision leaves residuals near 1e-16 of it, and F ≈ 1e32).
inline constexpr double kExactFitRelativeSs = 1e-18;

// Throws std::invalid_argument "SOURCE[ for g = v]: residual variance is zero (exact fit): no
// tests; …" when `residual_ss` is at most kExactFitRelativeSs of `total_ss` (the corrected total,
// or the raw one without an intercept): the standard errors would be 0, t and F infinite or
// round-off noise. `vodoe anova` and `vodoe regress` refuse such data rather than print them.
void CheckNotExactFit(const std::string& source, const std::string& group, const std::string& response,
                      double residual_ss, double total_ss);

// A factor column as level labels: none empty, none a NaN or an infinity ("nan", "inf", "-Inf"),
// which would silently become a level of its own.
std::vector<std::string> CheckedLevels(const results::CsvTable& table, const std::string& name);

}  // namespace vodoe::cli
