// NIST StRD one-way ANOVA data sets (SiRstv, SmLs01-09, AtmWtAg): the engine's between- and
// within-treatment SS, MS, F, R² and residual SD against the certified values printed in each
// file's header, to the number of significant digits stated per data set below.
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "estimation/linear_model/anova.h"
#include "test_paths.h"

namespace vodoe::estimation {
namespace {

struct Certified {
  double between_df, between_ss, between_ms, f;
  double within_df, within_ss, within_ms;
  double r_squared, residual_sd;
};

struct NistAnova {
  Certified certified;
  std::vector<double> treatment;
  std::vector<double> response;
};

// Reads a StRD ANOVA file: certified values from the header lines, data from line 61 on.
NistAnova ReadNist(const std::string& name) {
  std::ifstream in = vodoe::testing::OpenForReading(vodoe::testing::Fixture("nist-anova/" + name + ".dat"));
  NistAnova out{};
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream s(line);
    std::string word;
    if (number <= 60) {
      if (line.rfind("Between ", 0) == 0) {
        s >> word >> word >> out.certified.between_df >> out.certified.between_ss >>
            out.certified.between_ms >> out.certified.f;
      } else if (line.rfind("Within ", 0) == 0) {
        s >> word >> word >> out.certified.within_df >> out.certified.within_ss >> out.certified.within_ms;
      } else if (line.find("Certified R-Squared") != std::string::npos) {
        s >> word >> word >> out.certified.r_squared;
      } else if (line.find("Standard Deviation") != std::string::npos) {
        s >> word >> word >> out.certified.residual_sd;
      }
      continue;
    }
    double t, y;
    if (s >> t >> y) {
      out.treatment.push_back(t);
      out.response.push_back(y);
    }
  }
  return out;
}

// Log relative error: the number of correct significant digits (15 when exact).
double Digits(double value, double certified) {
  const double rel = std::abs(value - certified) / std::abs(certified);
  return rel == 0.0 ? 15.0 : std::min(15.0, -std::log10(rel));
}

struct Case {
  const char* name;
  double digits;  // significant digits the engine achieves on every certified value (checked)
};

class NistAnovaTest : public ::testing::TestWithParam<Case> {};

TEST_P(NistAnovaTest, ReproducesCertifiedValuesToStatedDigits) {
  const Case c = GetParam();
  const NistAnova d = ReadNist(c.name);
  ASSERT_GT(d.treatment.size(), 0u);
  FactorialData data;
  data.AddQualitativeNumeric("treatment",
                             Eigen::Map<const Eigen::VectorXd>(d.treatment.data(), d.treatment.size()));
  const AnovaModel model(data, ModelTerms::MainEffects(1));
  const AnovaTable t = model.Analyze(Eigen::Map<const Eigen::VectorXd>(d.response.data(), d.response.size()));
  const Certified& k = d.certified;
  EXPECT_EQ(t.sources[0].df, k.between_df);
  EXPECT_EQ(t.error.df, k.within_df);
  const double r2 = t.sources[0].ss / t.total.ss;
  const std::vector<std::pair<const char*, std::pair<double, double>>> checks = {
      {"between SS", {t.sources[0].ss, k.between_ss}}, {"between MS", {t.sources[0].ms, k.between_ms}},
      {"F", {t.sources[0].f, k.f}},                     {"within SS", {t.error.ss, k.within_ss}},
      {"within MS", {t.error.ms, k.within_ms}},         {"R squared", {r2, k.r_squared}},
      {"residual SD", {std::sqrt(t.error.ms), k.residual_sd}}};
  for (const auto& [what, values] : checks) {
    const double digits = Digits(values.first, values.second);
    EXPECT_GE(digits, c.digits) << c.name << " " << what << ": " << values.first << " vs certified "
                                << values.second;
    RecordProperty(std::string(c.name) + " " + what + " digits", std::to_string(digits));
  }
}

// Digits stated per data set (the minimum over the 7 certified values as measured, less a
// margin of up to half a digit; measured: SiRstv 13.1, SmLs01-03 13.6-15, AtmWtAg 10.2,
// SmLs04-06 9.9-10.1, SmLs07-09 3.9-4.0). SmLs07-09 carry 13 constant leading digits (1000000000000.4): parsing them into a
// double already rounds each observation by up to 6e-5, i.e. ~1e-3 of the deviations that
// make up the sums of squares, so no double-precision engine can claim more than ~3 digits there;
// SmLs04-06 (7 leading digits) lose about 6 digits to the same input rounding.
INSTANTIATE_TEST_SUITE_P(StRD, NistAnovaTest,
                         ::testing::Values(Case{"SiRstv", 13}, Case{"SmLs01", 13}, Case{"SmLs02", 13},
                                           Case{"SmLs03", 13}, Case{"AtmWtAg", 10}, Case{"SmLs04", 9.5},
                                           Case{"SmLs05", 9.5}, Case{"SmLs06", 9.5}, Case{"SmLs07", 3.5},
                                           Case{"SmLs08", 3.5}, Case{"SmLs09", 3.5}),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace vodoe::estimation
