// A comma-separated fixture read as text rows, and its factor columns as FactorialData: the peer
// tests of the censored, weighted and permutation ANOVAs (tests/peers/*.R, *.py) read their
// fixtures through this.
#pragma once

#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "estimation/linear_model/factorial_data.h"
#include "test_paths.h"

namespace vodoe::estimation::peer {

// Header row first; a name → column map from it.
struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::size_t Column(const std::string& name) const {
    for (std::size_t j = 0; j < header.size(); ++j) {
      if (header[j] == name) return j;
    }
    throw std::runtime_error("the fixture has no column " + name);
  }
  Eigen::VectorXd Numbers(const std::string& name) const {
    const std::size_t j = Column(name);
    Eigen::VectorXd v(static_cast<Eigen::Index>(rows.size()));
    for (std::size_t i = 0; i < rows.size(); ++i) {
      v[static_cast<Eigen::Index>(i)] = rows[i][j] == "nan" || rows[i][j] == "NA" ? std::nan("") : std::stod(rows[i][j]);
    }
    return v;
  }
};

inline CsvTable ReadFixtureCsv(const std::string& relative) {
  const std::string path = vodoe::testing::FixturePath(relative);
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  CsvTable t;
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    std::vector<std::string> fields;
    std::stringstream s(line);
    std::string f;
    while (std::getline(s, f, ',')) fields.push_back(f);
    if (first) {
      t.header = fields;
      first = false;
    } else {
      t.rows.push_back(fields);
    }
  }
  return t;
}

// The first `factors` columns as categorical factors named by the header.
inline FactorialData FactorsOf(const CsvTable& t, std::size_t factors) {
  FactorialData data;
  for (std::size_t j = 0; j < factors; ++j) {
    std::vector<std::string> labels;
    for (const auto& row : t.rows) labels.push_back(row[j]);
    data.AddQualitative(t.header[j], labels);
  }
  return data;
}

}  // namespace vodoe::estimation::peer
