// The heteroscedasticity-consistent Wald statistic of every Type III term and the restricted fit
// of the wild bootstrap: equal to statsmodels' OLS(...).fit(cov_type='HC2' | 'HC3').wald_test and
// to numpy's restricted least squares on five designs, among them a thesis-like 2^4 at r = 1 and
// r = 3 with cell spreads 15-20x apart (tests/peers/hc_wald_statsmodels.py wrote
// tests/fixtures/hc_wald/); a run of leverage 1 is handled, not divided by 0.
#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "estimation/linear_model/anova.h"
#include "estimation/linear_model/hc_wald.h"
#include "estimation/linear_model/wild_bootstrap_anova.h"
#include "peer_csv.h"

namespace vodoe::estimation {
namespace {

constexpr double kRelativeTolerance = 1e-9;

ModelTerms TermsOf(const std::string& model, std::size_t factors) {
  if (model == "main") return ModelTerms::MainEffects(factors);
  if (model == "2way") return ModelTerms::TwoWay(factors);
  return ModelTerms::Full(factors);
}

std::size_t TermIndex(const AnovaModel& model, const std::string& source) {
  std::size_t t = 0;
  while (t < model.TermNames().size() && model.TermNames()[t] != source) ++t;
  return t;
}

TEST(HcWald, Hc2AndHc3StatisticsAndRestrictedFitsEqualStatsmodelsAndNumpy) {
  const peer::CsvTable cases = peer::ReadFixtureCsv("hc_wald/cases.csv");
  ASSERT_EQ(cases.rows.size(), 5u);
  for (const auto& c : cases.rows) {
    const int id = std::stoi(c[0]);
    const std::size_t factors = std::stoul(c[1]);
    char name[64];
    std::snprintf(name, sizeof name, "hc_wald/data_%02d.csv", id);
    const peer::CsvTable data = peer::ReadFixtureCsv(name);
    std::snprintf(name, sizeof name, "hc_wald/statsmodels_%02d.csv", id);
    const peer::CsvTable peer_table = peer::ReadFixtureCsv(name);
    std::snprintf(name, sizeof name, "hc_wald/restricted_%02d.csv", id);
    const peer::CsvTable restricted = peer::ReadFixtureCsv(name);
    const AnovaModel model(peer::FactorsOf(data, factors), TermsOf(c[2], factors));
    const Eigen::VectorXd y = data.Numbers("y");
    const std::vector<double> hc2 = HcWald(model.Design(), HcType::kHC2).Statistics(y);
    const WildBootstrapAnova wild(model.Design(), HcType::kHC3);
    const std::vector<double> hc3 = wild.Wald().Statistics(y);
    const Eigen::VectorXd w2 = peer_table.Numbers("W_hc2"), w3 = peer_table.Numbers("W_hc3");
    ASSERT_EQ(peer_table.rows.size(), model.TermNames().size()) << "case " << id;
    for (std::size_t r = 0; r < peer_table.rows.size(); ++r) {
      const std::string& source = peer_table.rows[r][0];
      const std::size_t t = TermIndex(model, source);
      ASSERT_LT(t, model.TermNames().size()) << "case " << id << " source " << source;
      const auto i = static_cast<Eigen::Index>(r);
      EXPECT_NEAR(hc2[t], w2[i], kRelativeTolerance * w2[i]) << "case " << id << " " << source << " HC2";
      EXPECT_NEAR(hc3[t], w3[i], kRelativeTolerance * w3[i]) << "case " << id << " " << source << " HC3";
    }
    const Eigen::VectorXd u = restricted.Numbers("u"), h = restricted.Numbers("h");
    const double scale = y.cwiseAbs().maxCoeff();
    std::size_t compared = 0;
    for (std::size_t r = 0; r < restricted.rows.size(); ++r) {
      const std::size_t t = TermIndex(model, restricted.rows[r][0]);
      ASSERT_LT(t, model.TermNames().size()) << "case " << id;
      const auto run = static_cast<Eigen::Index>(std::stoi(restricted.rows[r][1]) - 1);
      const auto i = static_cast<Eigen::Index>(r);
      EXPECT_NEAR(wild.RestrictedResiduals(t, y)[run], u[i], kRelativeTolerance * scale) << "case " << id << " run " << run;
      EXPECT_NEAR(wild.RestrictedLeverages(t)[run], h[i], kRelativeTolerance) << "case " << id << " run " << run;
      ++compared;
    }
    EXPECT_EQ(compared, model.TermNames().size() * static_cast<std::size_t>(y.size())) << "case " << id;
  }
}

TEST(HcWald, ARunOfLeverageOneAddsNothingToTheCovariance) {
  // A 2 x 2 full model with one run in cell (1, 1) and three in the others: that run's leverage is
  // 1, its residual 0 whatever its value; HC3 would divide 0 by 0 there.
  FactorialData data;
  data.AddQualitative("A", {"1", "1", "1", "1", "2", "2", "2", "2", "2", "2"});
  data.AddQualitative("B", {"1", "2", "2", "2", "1", "1", "1", "2", "2", "2"});
  const AnovaModel model(data, ModelTerms::Full(2));
  const HcWald wald(model.Design(), HcType::kHC3);
  EXPECT_NEAR(wald.Leverages()[0], 1.0, 1e-12);
  Eigen::VectorXd y(10);
  y << 5.0, 1.0, 1.4, 0.7, 2.0, 2.5, 1.6, 0.2, 0.9, 0.4;
  const std::vector<double> w = wald.Statistics(y);
  for (double v : w) EXPECT_TRUE(std::isfinite(v) && v > 0.0) << v;
  // With ω_0 = 0 the HC covariance depends on the residuals of the other nine runs only, so moving
  // the leverage-1 value moves the coefficients but not their covariance: W of A*B scales as b_AB².
  Eigen::VectorXd moved = y;
  moved[0] = 9.0;
  const std::vector<double> w_moved = wald.Statistics(moved);
  const Eigen::MatrixXd& map = wald.CoefficientMap();
  const Eigen::Index ab = model.Design().term_start[2];
  const double b = map.row(ab).dot(y), b_moved = map.row(ab).dot(moved);
  EXPECT_NEAR(w_moved[2] / w[2], (b_moved * b_moved) / (b * b), 1e-12);
  // The wild bootstrap of A restricts to B + A*B; its p is defined.
  const WildBootstrapAnova wild(model.Design(), HcType::kHC3);
  const WildBootstrapResult r =
      wild.Test(y, [](std::size_t) { return Eigen::MatrixXd(Eigen::MatrixXd::Ones(10, 19)); });
  for (double p : r.p) EXPECT_TRUE(std::isfinite(p));
}

TEST(HcWald, RefusesASaturatedModelAndBadValues) {
  FactorialData data;
  data.AddQualitative("A", {"1", "1", "2", "2"});
  data.AddQualitative("B", {"1", "2", "1", "2"});
  const AnovaModel main(data, ModelTerms::MainEffects(2));
  const HcWald wald(main.Design(), HcType::kHC2);
  EXPECT_THROW(wald.Statistics(Eigen::VectorXd::Ones(3)), std::invalid_argument);
  Eigen::VectorXd bad = Eigen::VectorXd::Ones(4);
  bad[2] = std::nan("");
  try {
    wald.Statistics(bad);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("run 3"), std::string::npos) << e.what();
  }
  DesignMatrix saturated = main.Design();
  saturated.matrix.conservativeResize(4, 4);
  saturated.matrix.col(3) = saturated.matrix.col(1).cwiseProduct(saturated.matrix.col(2));
  EXPECT_THROW(HcWald(saturated, HcType::kHC3), std::invalid_argument);
}

}  // namespace
}  // namespace vodoe::estimation
