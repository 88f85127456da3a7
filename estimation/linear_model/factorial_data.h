// A table of factor columns for a linear model: qualitative factors (levels coded 0..L-1) and
// quantitative covariates (numeric values), one row per run; the responses are kept apart so
// that one design can be analysed for many responses (the thesis' 16 responses per campaign).
//
//   FactorialData data;
//   data.AddQualitative("height", {"1", "2", "1", "2"});       // text labels, levels sorted
//   data.AddQualitativeNumeric("tav", tav_values);            // numbers used as categories
//   data.AddCovariate("light", light_lux);                     // numbers used as numbers
//
// Level order: numeric labels are sorted numerically, text labels lexicographically (as R's
// factor() does in the C locale). Sums of squares do not depend on the order; coefficients do.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace vodoe::estimation {

// One column of a factorial table.
struct FactorColumn {
  std::string name;
  bool quantitative = false;             // true: a numeric covariate; false: a categorical factor
  std::vector<std::string> level_names;  // categorical only: the levels in coding order
  std::vector<double> level_values;      // categorical only: numeric value of each level (NaN if text)
  std::vector<int> codes;                // categorical only: level index of each row
  Eigen::VectorXd values;                // covariate values; for a numeric factor its values too

  int Levels() const { return static_cast<int>(level_names.size()); }
};

class FactorialData {
 public:
  // A categorical factor from text labels. Throws std::invalid_argument when the number of rows
  // differs from the columns already added, a label is empty, or the name is already taken.
  void AddQualitative(const std::string& name, const std::vector<std::string>& labels);
  // A categorical factor from numbers (each distinct value is a level, sorted ascending).
  // Throws on a non-finite value, naming the row.
  void AddQualitativeNumeric(const std::string& name, const Eigen::VectorXd& values);
  // A quantitative covariate. Throws on a non-finite value, naming the row.
  void AddCovariate(const std::string& name, const Eigen::VectorXd& values);

  std::size_t Rows() const { return rows_; }
  std::size_t Factors() const { return columns_.size(); }
  const FactorColumn& Column(std::size_t i) const { return columns_.at(i); }
  const std::vector<FactorColumn>& Columns() const { return columns_; }
  std::vector<std::string> Names() const;
  // Index of the column called `name`; throws naming the columns that exist.
  std::size_t IndexOf(const std::string& name) const;

  // The rows whose factor `factor` is at level `level` (for split analyses, e.g. by YF).
  std::vector<std::size_t> RowsAtLevel(std::size_t factor, int level) const;
  // The sub-table made of `rows` (levels that no longer occur are dropped).
  FactorialData Subset(const std::vector<std::size_t>& rows) const;

 private:
  void CheckNew(const std::string& name, std::size_t rows) const;
  std::vector<FactorColumn> columns_;
  std::size_t rows_ = 0;
};

}  // namespace vodoe::estimation
