#include "cli/column_checks.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace vodoe::cli {
namespace {

std::string Where(const results::CsvTable& table, std::size_t row) {
  return table.SourceName() + ":" + std::to_string(table.LineOfRow(row));
}

std::string Text(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

// "nan", "NaN", "-nan", "inf", "-Infinity", ".nan": a label that strtod reads as non-finite.
bool IsNonFiniteWord(const std::string& label) {
  std::string word = label;
  if (!word.empty() && word.front() == '.') word.erase(0, 1);  // YAML-style .nan / .inf
  if (word.empty()) return false;
  char* end = nullptr;
  const double v = std::strtod(word.c_str(), &end);
  return end == word.c_str() + word.size() && !std::isfinite(v) &&
         word.find_first_of("0123456789") == std::string::npos;  // "1e999" is a number, not a name
}

}  // namespace

void CheckMagnitude(const results::CsvTable& table, const std::string& what, const Eigen::VectorXd& values,
                    const std::vector<std::size_t>& rows) {
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    const double v = values[i];
    if (std::isfinite(v) && std::abs(v) <= kLargestMagnitude) continue;
    const std::size_t row = rows.empty() ? static_cast<std::size_t>(i) : rows[static_cast<std::size_t>(i)];
    if (!std::isfinite(v)) {
      throw std::invalid_argument(Where(table, row) + ": column '" + what + "' is " + (std::isnan(v) ? "NaN" : "infinite") +
                                  " in data row " + std::to_string(row + 1) + "; every row needs a finite value.");
    }
    throw std::invalid_argument(Where(table, row) + ": column '" + what + "' is " + Text(v) + " in data row " +
                                std::to_string(row + 1) +
                                ", beyond ±1e150, where its sums of squares overflow double precision; rescale the "
                                "column (other units).");
  }
}

Eigen::VectorXd CheckedResponse(const results::CsvTable& table, const std::string& name,
                                const std::vector<std::size_t>& rows, const std::string& group) {
  const Eigen::VectorXd all = table.Numeric(name, /*allow_non_finite=*/true);
  Eigen::VectorXd y(rows.empty() ? all.size() : static_cast<Eigen::Index>(rows.size()));
  for (Eigen::Index i = 0; i < y.size(); ++i) y[i] = rows.empty() ? all[i] : all[static_cast<Eigen::Index>(rows[static_cast<std::size_t>(i)])];
  for (Eigen::Index i = 0; i < y.size(); ++i) {
    if (std::isfinite(y[i])) continue;
    const std::size_t row = rows.empty() ? static_cast<std::size_t>(i) : rows[static_cast<std::size_t>(i)];
    throw std::invalid_argument(Where(table, row) + ": the response '" + name + "' is " +
                                (std::isnan(y[i]) ? "NaN" : "infinite") + " in data row " + std::to_string(row + 1) +
                                "; a model needs a finite response for every row.");
  }
  CheckMagnitude(table, name, y, rows);
  if (y.size() > 0) {
    const double lo = y.minCoeff(), hi = y.maxCoeff();
    // Constant up to rounding: a spread of a few ulps is what printing a constant leaves.
    if (hi - lo <= 1e-12 * std::max(std::abs(lo), std::abs(hi))) {
      throw std::invalid_argument(table.SourceName() + ": the response '" + name + "'" + group + " is constant (" +
                                  Text(lo) + " in all " + std::to_string(y.size()) +
                                  " rows); a model has no variation to explain.");
    }
  }
  return y;
}

std::vector<std::string> CheckedLevels(const results::CsvTable& table, const std::string& name) {
  const std::vector<std::string> labels = table.Text(name);
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i].empty()) {
      throw std::invalid_argument(Where(table, i) + ": factor '" + name + "' is empty in data row " +
                                  std::to_string(i + 1) + "; every run needs a level.");
    }
    if (IsNonFiniteWord(labels[i])) {
      throw std::invalid_argument(Where(table, i) + ": factor '" + name + "' is '" + labels[i] + "' in data row " +
                                  std::to_string(i + 1) +
                                  ", not a level; a missing level cannot be analysed (remove the row or give its level).");
    }
  }
  return labels;
}

void CheckNotExactFit(const std::string& source, const std::string& group, const std::string& response,
                      double residual_ss, double total_ss) {
  if (!(total_ss > 0.0) || residual_ss > kExactFitRelativeSs * total_ss) return;
  throw std::invalid_argument(source + group + ": residual variance is zero (exact fit): no tests; the model reproduces '" +
                              response + "' to round-off (residual sum of squares " + Text(residual_ss) + " of " +
                              Text(total_ss) + "), so standard errors, t and F are not defined; add runs or remove terms");
}

}  // namespace vodoe::cli
