#include "estimation/linear_model/factorial_data.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

namespace vodoe::estimation {

namespace {

bool ParseNumber(const std::string& s, double& value) {
  if (s.empty()) return false;
  const char* first = s.data();
  const char* last = s.data() + s.size();
  if (*first == '+') ++first;
  const auto result = std::from_chars(first, last, value);
  return result.ec == std::errc() && result.ptr == last;
}

}  // namespace

void FactorialData::CheckNew(const std::string& name, std::size_t rows) const {
  if (name.empty()) throw std::invalid_argument("A factor needs a non-empty name.");
  for (const auto& c : columns_) {
    if (c.name == name) {
      throw std::invalid_argument("Factor '" + name + "' was added twice to the factorial table.");
    }
  }
  if (!columns_.empty() && rows != rows_) {
    throw std::invalid_argument("Factor '" + name + "' has " + std::to_string(rows) +
                                " rows but the factorial table has " + std::to_string(rows_) +
                                "; every column needs one value per run.");
  }
}

void FactorialData::AddQualitative(const std::string& name, const std::vector<std::string>& labels) {
  CheckNew(name, labels.size());
  // Levels: all numeric -> sorted numerically, otherwise sorted as text.
  bool all_numeric = true;
  std::vector<double> numbers(labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i].empty()) {
      throw std::invalid_argument("Factor '" + name + "' has an empty label in row " +
                                  std::to_string(i + 1) + "; every run needs a level.");
    }
    all_numeric = all_numeric && ParseNumber(labels[i], numbers[i]) && std::isfinite(numbers[i]);
  }
  if (all_numeric) {
    AddQualitativeNumeric(name, Eigen::Map<const Eigen::VectorXd>(numbers.data(), numbers.size()));
    // Keep the user's spelling of the labels.
    FactorColumn& c = columns_.back();
    for (std::size_t i = 0; i < labels.size(); ++i) c.level_names[c.codes[i]] = labels[i];
    return;
  }
  FactorColumn c;
  c.name = name;
  std::map<std::string, int> index;
  for (const auto& l : labels) index.emplace(l, 0);
  int k = 0;
  for (auto& [label, code] : index) {
    code = k++;
    c.level_names.push_back(label);
    c.level_values.push_back(std::numeric_limits<double>::quiet_NaN());
  }
  c.codes.reserve(labels.size());
  c.values.resize(static_cast<Eigen::Index>(labels.size()));
  for (std::size_t i = 0; i < labels.size(); ++i) {
    c.codes.push_back(index[labels[i]]);
    c.values[static_cast<Eigen::Index>(i)] = std::numeric_limits<double>::quiet_NaN();
  }
  rows_ = labels.size();
  columns_.push_back(std::move(c));
}

void FactorialData::AddQualitativeNumeric(const std::string& name, const Eigen::VectorXd& values) {
  CheckNew(name, static_cast<std::size_t>(values.size()));
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      throw std::invalid_argument("Factor '" + name + "' has a non-finite value in row " +
                                  std::to_string(i + 1) + "; every run needs a level.");
    }
  }
  FactorColumn c;
  c.name = name;
  c.values = values;
  std::vector<double> levels(values.data(), values.data() + values.size());
  std::sort(levels.begin(), levels.end());
  levels.erase(std::unique(levels.begin(), levels.end()), levels.end());
  c.level_values = levels;
  for (double v : levels) {
    char buffer[32];
    const auto r = std::to_chars(buffer, buffer + sizeof buffer, v);
    c.level_names.emplace_back(buffer, r.ptr);
  }
  c.codes.reserve(static_cast<std::size_t>(values.size()));
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    c.codes.push_back(static_cast<int>(std::lower_bound(levels.begin(), levels.end(), values[i]) -
                                       levels.begin()));
  }
  rows_ = static_cast<std::size_t>(values.size());
  columns_.push_back(std::move(c));
}

void FactorialData::AddCovariate(const std::string& name, const Eigen::VectorXd& values) {
  CheckNew(name, static_cast<std::size_t>(values.size()));
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      throw std::invalid_argument("Covariate '" + name + "' has a non-finite value in row " +
                                  std::to_string(i + 1) + ".");
    }
  }
  FactorColumn c;
  c.name = name;
  c.quantitative = true;
  c.values = values;
  rows_ = static_cast<std::size_t>(values.size());
  columns_.push_back(std::move(c));
}

std::vector<std::string> FactorialData::Names() const {
  std::vector<std::string> names;
  for (const auto& c : columns_) names.push_back(c.name);
  return names;
}

std::size_t FactorialData::IndexOf(const std::string& name) const {
  std::string list;
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    if (columns_[i].name == name) return i;
    list += (list.empty() ? "" : ", ") + columns_[i].name;
  }
  throw std::invalid_argument("There is no factor called '" + name +
                              "' in the table; the factors are: " + list + ".");
}

std::vector<std::size_t> FactorialData::RowsAtLevel(std::size_t factor, int level) const {
  const FactorColumn& c = Column(factor);
  if (c.quantitative) {
    throw std::invalid_argument("Factor '" + c.name +
                                "' is a covariate; only a categorical factor has levels to split by.");
  }
  std::vector<std::size_t> rows;
  for (std::size_t i = 0; i < c.codes.size(); ++i) {
    if (c.codes[i] == level) rows.push_back(i);
  }
  return rows;
}

FactorialData FactorialData::Subset(const std::vector<std::size_t>& rows) const {
  FactorialData out;
  for (const auto& c : columns_) {
    if (c.quantitative) {
      Eigen::VectorXd v(static_cast<Eigen::Index>(rows.size()));
      for (std::size_t i = 0; i < rows.size(); ++i) v[static_cast<Eigen::Index>(i)] = c.values[rows.at(i)];
      out.AddCovariate(c.name, v);
    } else {
      std::vector<std::string> labels;
      for (std::size_t r : rows) labels.push_back(c.level_names.at(c.codes.at(r)));
      out.AddQualitative(c.name, labels);
    }
  }
  return out;
}

}  // namespace vodoe::estimation
