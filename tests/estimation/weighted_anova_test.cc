// The Type III ANOVA of a weighted least-squares fit against statsmodels' WLS Wald F tests
// (tests/peers/wls_statsmodels.py wrote tests/fixtures/wls/), and equal weights giving the
// ordinary ANOVA.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "estimation/linear_model/anova.h"
#include "estimation/linear_model/weighted_anova.h"
#include "peer_csv.h"

namespace vodoe::estimation {
namespace {

constexpr double kRelativeTolerance = 1e-9;

ModelTerms TermsOf(const std::string& model, std::size_t factors) {
  if (model == "main") return ModelTerms::MainEffects(factors);
  if (model == "2way") return ModelTerms::TwoWay(factors);
  return ModelTerms::Full(factors);
}

TEST(WeightedAnova, TypeIIIFAndPEqualStatsmodelsWls) {
  const peer::CsvTable cases = peer::ReadFixtureCsv("wls/cases.csv");
  ASSERT_EQ(cases.rows.size(), 4u);
  for (const auto& c : cases.rows) {
    const int id = std::stoi(c[0]);
    const std::size_t factors = std::stoul(c[1]);
    char name[64];
    std::snprintf(name, sizeof name, "wls/data_%02d.csv", id);
    const peer::CsvTable data = peer::ReadFixtureCsv(name);
    std::snprintf(name, sizeof name, "wls/statsmodels_%02d.csv", id);
    const peer::CsvTable peer_table = peer::ReadFixtureCsv(name);
    const AnovaModel model(peer::FactorsOf(data, factors), TermsOf(c[2], factors));
    const WeightedAnova a = WeightedTypeIII(model.Design(), data.Numbers("y"), data.Numbers("w"));
    const Eigen::VectorXd f = peer_table.Numbers("F"), p = peer_table.Numbers("p"), df = peer_table.Numbers("df");
    std::size_t compared = 0;
    for (std::size_t r = 0; r < peer_table.rows.size(); ++r) {
      const std::string& source = peer_table.rows[r][0];
      const auto i = static_cast<Eigen::Index>(r);
      if (source == "Error") {
        EXPECT_DOUBLE_EQ(a.error_df, df[i]) << "case " << id;
        EXPECT_NEAR(a.error_ss / a.error_df, f[i], kRelativeTolerance * f[i]) << "case " << id << " scale";
        continue;
      }
      std::size_t t = 0;
      while (t < model.TermNames().size() && model.TermNames()[t] != source) ++t;
      ASSERT_LT(t, model.TermNames().size()) << "case " << id << " source " << source;
      EXPECT_NEAR(a.f[t], f[i], kRelativeTolerance * f[i]) << "case " << id << " " << source;
      EXPECT_NEAR(a.p[t], p[i], kRelativeTolerance * p[i] + 1e-15) << "case " << id << " " << source;
      ++compared;
    }
    EXPECT_EQ(compared, model.TermNames().size()) << "case " << id;
  }
}

TEST(WeightedAnova, EqualWeightsGiveTheOrdinaryAnova) {
  const peer::CsvTable data = peer::ReadFixtureCsv("wls/data_03.csv");
  const AnovaModel model(peer::FactorsOf(data, 2), ModelTerms::Full(2));
  const Eigen::VectorXd y = data.Numbers("y");
  const WeightedAnova a = WeightedTypeIII(model.Design(), y, Eigen::VectorXd::Constant(y.size(), 3.5));
  const AnovaTable table = model.Analyze(y);
  for (std::size_t t = 0; t < table.sources.size(); ++t) {
    EXPECT_NEAR(a.f[t], table.sources[t].f, kRelativeTolerance * table.sources[t].f);
    EXPECT_NEAR(a.ss[t] / 3.5, table.sources[t].ss, kRelativeTolerance * table.sources[t].ss);
  }
}

TEST(WeightedAnova, ANonPositiveWeightNamesTheRun) {
  const peer::CsvTable data = peer::ReadFixtureCsv("wls/data_03.csv");
  const AnovaModel model(peer::FactorsOf(data, 2), ModelTerms::Full(2));
  Eigen::VectorXd w = data.Numbers("w");
  w[4] = 0.0;
  try {
    WeightedTypeIII(model.Design(), data.Numbers("y"), w);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("run 5"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vodoe::estimation
