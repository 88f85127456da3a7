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

// A factor column as level labels: none empty, none a NaN or an infinity ("nan", "inf", "-Inf"),
// which would silently become a level of its own.
std::vector<std::string> CheckedLevels(const results::CsvTable& table, const std::string& name);

}  // namespace vodoe::cli
