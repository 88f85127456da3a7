// NIST StRD linear least-squares data sets (Norris, Pontius, NoInt1, Filip, Longley,
// Wampler1-5): estimates, their standard deviations, the residual SD and R² against the
// certified values of tests/fixtures/nist-regression/certified_values.yaml, to the number of
// significant digits stated per data set below (log relative error, the StRD "LRE").
#include <cmath>
#include <fstream>
#include <map>
#include <cctype>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "estimation/linear_model/regression.h"
#include "test_paths.h"

namespace vodoe::estimation {
namespace {


struct CertifiedSet {
  std::string file;
  bool intercept = true;
  std::vector<std::pair<double, double>> parameters;  // estimate, standard deviation
  double residual_sd = 0.0;
  double r_squared = 0.0;
};

// The quoted strings of a line, in order ("-1.5", "0.2" of `B0: ["-1.5", "0.2"]`).
std::vector<std::string> Quoted(const std::string& line) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while ((i = line.find('"', i)) != std::string::npos) {
    const std::size_t j = line.find('"', i + 1);
    if (j == std::string::npos) break;
    out.push_back(line.substr(i + 1, j - i - 1));
    i = j + 1;
  }
  return out;
}

// A reader for the few shapes used in certified_values.yaml (two-space indented blocks).
std::map<std::string, CertifiedSet> ReadCertified() {
  std::ifstream in = vodoe::testing::OpenForReading(vodoe::testing::Fixture("nist-regression/certified_values.yaml"));
  std::map<std::string, CertifiedSet> sets;
  std::string line, current;
  while (std::getline(in, line)) {
    const std::size_t indent = line.find_first_not_of(' ');
    if (indent == std::string::npos || line[indent] == '#') continue;
    const std::size_t colon = line.find(':');
    if (colon == std::string::npos) continue;
    const std::string key = line.substr(indent, colon - indent);
    std::string value = line.substr(colon + 1);
    value = value.substr(0, value.find('#'));
    value.erase(0, value.find_first_not_of(' '));
    value.erase(value.find_last_not_of(' ') + 1);
    if (indent == 2 && value.empty()) {
      current = key;
    } else if (current.empty()) {
      continue;
    } else if (indent == 6 && key.size() >= 2 && key[0] == 'B' && std::isdigit(static_cast<unsigned char>(key[1]))) {
      const auto q = Quoted(line);
      if (q.size() == 2) sets[current].parameters.emplace_back(std::stod(q[0]), std::stod(q[1]));
    } else if (indent == 4) {
      const auto q = Quoted(value);
      if (key == "file") sets[current].file = value;
      if (key == "intercept") sets[current].intercept = value == "true";
      if (key == "residual_sd" && !q.empty()) sets[current].residual_sd = std::stod(q[0]);
      if (key == "r_squared" && !q.empty()) sets[current].r_squared = std::stod(q[0]);
    }
  }
  return sets;
}

// Columns of a data file: the .dat files have 60 header lines then whitespace-separated columns;
// the .csv files a header line and commas.
std::vector<std::vector<double>> ReadData(const std::string& file) {
  std::ifstream in = vodoe::testing::OpenForReading(vodoe::testing::Fixture("nist-regression/" + file));
  const bool csv = file.size() > 4 && file.substr(file.size() - 4) == ".csv";
  std::vector<std::vector<double>> rows;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if ((csv && number == 1) || (!csv && number <= 60)) continue;
    for (char& c : line) {
      if (c == ',' || c == '\r') c = ' ';
    }
    std::istringstream s(line);
    std::vector<double> row;
    double v;
    while (s >> v) row.push_back(v);
    if (!row.empty()) rows.push_back(row);
  }
  return rows;
}

double Digits(double value, double certified) {
  const double rel = std::abs(value - certified) / std::abs(certified);
  return rel == 0.0 ? 15.0 : std::min(15.0, -std::log10(rel));
}

struct Case {
  const char* name;
  int degree;          // polynomial degree in x, or 0 for "all columns are regressors"
  double digits;       // significant digits achieved on estimates, SDs, residual SD and R²
};

class NistRegressionTest : public ::testing::TestWithParam<Case> {};

TEST_P(NistRegressionTest, ReproducesCertifiedValuesToStatedDigits) {
  const Case c = GetParam();
  const auto certified = ReadCertified();
  ASSERT_TRUE(certified.count(c.name)) << c.name;
  const CertifiedSet& k = certified.at(c.name);
  const auto rows = ReadData(k.file);
  ASSERT_GT(rows.size(), 0u);
  const auto n = static_cast<Eigen::Index>(rows.size());
  const auto columns = static_cast<Eigen::Index>(c.degree > 0 ? c.degree : rows[0].size() - 1);
  Eigen::MatrixXd x(n, columns);
  Eigen::VectorXd y(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    y[i] = rows[i][0];
    for (Eigen::Index j = 0; j < columns; ++j) {
      x(i, j) = c.degree > 0 ? std::pow(rows[i][1], static_cast<double>(j + 1)) : rows[i][j + 1];
    }
  }
  RegressionOptions options;
  options.intercept = k.intercept;
  const RegressionFit fit = FitRegression(x, y, {}, options);
  ASSERT_EQ(fit.coefficients.size(), k.parameters.size());
  // The certified value is 0 (exact fits, Wampler1/2): then the computed one must be tiny on the
  // scale of the data instead.
  const double zero_scale = 1e-8 * y.cwiseAbs().maxCoeff();
  double worst = 15.0;
  auto check = [&](const std::string& what, double value, double reference, double scale) {
    if (reference == 0.0) {
      EXPECT_LE(std::abs(value), scale) << c.name << " " << what;
      return;
    }
    const double d = Digits(value, reference);
    worst = std::min(worst, d);
    EXPECT_GE(d, c.digits) << c.name << " " << what << ": " << value << " vs certified " << reference;
  };
  for (std::size_t j = 0; j < k.parameters.size(); ++j) {
    std::string name = "B";  // (not "B" + to_string: GCC 12 -Wrestrict false positive)
    name += std::to_string(j);
    check(name + " estimate", fit.coefficients[j].estimate, k.parameters[j].first, zero_scale);
    check(name + " SD", fit.coefficients[j].std_error, k.parameters[j].second, zero_scale);
  }
  check("residual SD", fit.residual_sd, k.residual_sd, zero_scale);
  check("R squared", fit.r_squared, k.r_squared, 0.0);
  RecordProperty("digits", std::to_string(worst));
  std::printf("%s: worst %.2f digits\n", c.name, worst);
}

// Digits stated per data set: the measured minimum over all certified values (estimates, SDs,
// residual SD, R²), rounded down (measured: Norris 13.9, Pontius 13.5, NoInt1 14.7, Filip 7.6,
// Longley 14.6, Wampler1 13.7, Wampler2 13.2, Wampler3 13.2, Wampler4 11.3, Wampler5 9.3).
// Filip is limited by its input, not by the solver: the decimal x and its powers up to x^10 are
// rounded to double before the fit, and at Filip's extreme conditioning that
// perturbation alone moves the solution in the 8th digit. Wampler1/2 are exact fits: their
// certified SDs and residual SD are 0, checked as below 1e-8 of the data's magnitude.
INSTANTIATE_TEST_SUITE_P(StRD, NistRegressionTest,
                         ::testing::Values(Case{"Norris", 1, 13}, Case{"Pontius", 2, 13}, Case{"NoInt1", 1, 14},
                                           Case{"Filip", 10, 7}, Case{"Longley", 0, 14},
                                           Case{"Wampler1", 5, 13}, Case{"Wampler2", 5, 13},
                                           Case{"Wampler3", 5, 13}, Case{"Wampler4", 5, 11},
                                           Case{"Wampler5", 5, 9}),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace vodoe::estimation
