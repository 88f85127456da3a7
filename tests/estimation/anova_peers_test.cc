// Agreement of the ANOVA engine with two peer tools on random balanced and unbalanced designs
// (2-5 factors, 2-4 levels; tests/peers/anova_car.R and anova_octave.m wrote the fixtures):
// R car::Anova type 3 under contr.sum, car type 2, stats::anova type 1, and Octave statistics
// anovan sstype 3, all to 1e-9 relative. Octave's p is 1 - fcdf, so it is compared only where
// it is large enough to carry 9 digits; small p are compared with R's.
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "estimation/linear_model/anova.h"
#include "test_paths.h"

namespace vodoe::estimation {
namespace {

constexpr double kRelativeTolerance = 1e-9;
// Octave's p = 1 - fcdf(F) has an absolute error of ~1e-16, hence 9 digits only above this.
constexpr double kOctaveSmallestComparableP = 1e-5;
// Absolute floor for quantities that are zero in exact arithmetic (none expected here).
constexpr double kAbsoluteFloor = 1e-300;

const std::string kFixtures = vodoe::testing::FixturePath("anova/");

using Rows = std::vector<std::vector<std::string>>;

Rows ReadCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  Rows rows;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    std::vector<std::string> fields;
    std::stringstream s(line);
    std::string f;
    while (std::getline(s, f, ',')) fields.push_back(f);
    rows.push_back(fields);
  }
  return rows;
}

struct PeerRow {
  double ss, df, f, p;
};
// source -> row, for one SS type.
using PeerTable = std::map<std::string, PeerRow>;

double Number(const std::string& s) { return s == "NA" ? std::nan("") : std::stod(s); }

struct Case {
  int id;
  std::size_t factors;
  std::string model;
  FactorialData data;
  Eigen::VectorXd y;
};

Case LoadCase(const std::vector<std::string>& manifest_row) {
  Case c;
  c.id = std::stoi(manifest_row[0]);
  c.factors = std::stoul(manifest_row[1]);
  c.model = manifest_row[3];
  char name[32];
  std::snprintf(name, sizeof name, "data_%02d.csv", c.id);
  const Rows rows = ReadCsv(kFixtures + name);
  const std::size_t n = rows.size() - 1;
  for (std::size_t j = 0; j < c.factors; ++j) {
    std::vector<std::string> labels;
    for (std::size_t i = 1; i <= n; ++i) labels.push_back(rows[i][j]);
    c.data.AddQualitative(rows[0][j], labels);  // A is text, the others numbers: both categorical
  }
  c.y.resize(static_cast<Eigen::Index>(n));
  for (std::size_t i = 1; i <= n; ++i) c.y[static_cast<Eigen::Index>(i - 1)] = std::stod(rows[i][c.factors]);
  return c;
}

std::map<int, PeerTable> ReadCarFile(const std::string& name) {
  std::map<int, PeerTable> tables;
  const Rows rows = ReadCsv(kFixtures + name);
  for (std::size_t i = 1; i < rows.size(); ++i) {
    tables[std::stoi(rows[i][0])][rows[i][1]] = {Number(rows[i][2]), Number(rows[i][3]), Number(rows[i][4]),
                                                 Number(rows[i][5])};
  }
  return tables;
}

std::map<int, PeerTable> ReadCar(int id) {
  char name[32];
  std::snprintf(name, sizeof name, "car_%02d.csv", id);
  return ReadCarFile(name);
}

PeerTable ReadOctave(int id) {
  char name[32];
  std::snprintf(name, sizeof name, "octave_%02d.csv", id);
  PeerTable table;
  const Rows rows = ReadCsv(kFixtures + name);
  for (std::size_t i = 1; i < rows.size(); ++i) {
    table[rows[i][0]] = {Number(rows[i][1]), Number(rows[i][2]), Number(rows[i][3]), Number(rows[i][4])};
  }
  return table;
}

::testing::AssertionResult Near(double value, double peer, const std::string& what) {
  const double scale = std::max(std::abs(peer), kAbsoluteFloor);
  if (std::abs(value - peer) <= kRelativeTolerance * scale) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << what << ": vodoe " << value << " vs peer " << peer << " (rel. error "
                                       << std::abs(value - peer) / scale << ")";
}

void Compare(const AnovaTable& t, const PeerTable& peer, const std::string& label, bool compare_p,
             double smallest_p) {
  ASSERT_EQ(peer.size(), t.sources.size() + 1) << label << ": the peer lists a different set of sources";
  for (const auto& s : t.sources) {
    ASSERT_TRUE(peer.count(s.name)) << label << ": the peer has no source " << s.name;
    const PeerRow& r = peer.at(s.name);
    EXPECT_EQ(s.df, r.df) << label << " " << s.name;
    EXPECT_TRUE(Near(s.ss, r.ss, label + " SS " + s.name));
    EXPECT_TRUE(Near(s.f, r.f, label + " F " + s.name));
    if (compare_p && r.p > smallest_p) {
      EXPECT_TRUE(Near(s.p, r.p, label + " p " + s.name));
    }
  }
  const PeerRow& e = peer.at("Error");
  EXPECT_EQ(t.error.df, e.df) << label;
  EXPECT_TRUE(Near(t.error.ss, e.ss, label + " error SS"));
}

std::vector<std::vector<std::string>> Manifest() {
  Rows rows = ReadCsv(kFixtures + "cases.csv");
  rows.erase(rows.begin());
  return rows;
}

TEST(AnovaPeersTest, TypeIIIMatchesCarAnovaAndOctaveAnovanOnRandomDesigns) {
  const auto manifest = Manifest();
  ASSERT_EQ(manifest.size(), 12u);
  for (const auto& row : manifest) {
    Case c = LoadCase(row);
    const std::string label = "case " + row[0] + " (" + row[2] + ", " + c.model + ")";
    const AnovaModel model(c.data, ModelTerms::Parse(c.model, c.data.Names()), {.type = SumOfSquares::kTypeIII});
    const AnovaTable t = model.Analyze(c.y);
    Compare(t, ReadCar(c.id).at(3), label + " car type 3", true, 0.0);
    Compare(t, ReadOctave(c.id), label + " anovan sstype 3", true, kOctaveSmallestComparableP);
  }
}

TEST(AnovaPeersTest, TypeIAndTypeIIMatchROnRandomDesigns) {
  for (const auto& row : Manifest()) {
    Case c = LoadCase(row);
    const std::string label = "case " + row[0] + " (" + row[2] + ", " + c.model + ")";
    const ModelTerms terms = ModelTerms::Parse(c.model, c.data.Names());
    const auto car = ReadCar(c.id);
    Compare(AnovaModel(c.data, terms, {.type = SumOfSquares::kTypeII}).Analyze(c.y), car.at(2),
            label + " car type 2", true, 0.0);
    Compare(AnovaModel(c.data, terms, {.type = SumOfSquares::kTypeI}).Analyze(c.y), car.at(1),
            label + " anova type 1", true, 0.0);
  }
}

TEST(AnovaPeersTest, CovariateModelMatchesCarForAllThreeTypes) {
  // y ~ A + B + X + A:B + A:X with X a numeric covariate in natural units (not centred).
  const Rows rows = ReadCsv(kFixtures + "data_cov.csv");
  std::vector<std::string> a, b;
  Eigen::VectorXd x(static_cast<Eigen::Index>(rows.size() - 1)), y(x.size());
  for (std::size_t i = 1; i < rows.size(); ++i) {
    a.push_back(rows[i][0]);
    b.push_back(rows[i][1]);
    x[static_cast<Eigen::Index>(i - 1)] = std::stod(rows[i][2]);
    y[static_cast<Eigen::Index>(i - 1)] = std::stod(rows[i][3]);
  }
  FactorialData data;
  data.AddQualitative("A", a);
  data.AddQualitative("B", b);
  data.AddCovariate("X", x);
  const ModelTerms terms = ModelTerms::Parse("A, B, X, A*B, A*X", data.Names());
  const auto car = ReadCarFile("car_cov.csv");
  for (const auto& [type, label] : {std::pair{SumOfSquares::kTypeIII, 3}, std::pair{SumOfSquares::kTypeII, 2},
                                    std::pair{SumOfSquares::kTypeI, 1}}) {
    Compare(AnovaModel(data, terms, {.type = type}).Analyze(y), car.at(label),
            "covariate case type " + std::to_string(label), true, 0.0);
  }
}

TEST(AnovaPeersTest, BatchOfResponsesEqualsOneAtATime) {
  // The many-response path (one projection for all responses) gives the same numbers.
  Case c = LoadCase(Manifest()[9]);
  const AnovaModel model(c.data, ModelTerms::Parse(c.model, c.data.Names()));
  Eigen::MatrixXd y(c.y.size(), 3);
  y << c.y, c.y.array().square(), c.y.array().sqrt();
  AnovaBatch batch;
  model.AnalyzeMany(y, batch);
  for (Eigen::Index j = 0; j < y.cols(); ++j) {
    const AnovaTable t = model.Analyze(y.col(j));
    for (std::size_t s = 0; s < t.sources.size(); ++s) {
      const auto i = static_cast<Eigen::Index>(s);
      EXPECT_TRUE(Near(batch.ss(i, j), t.sources[s].ss, "batch SS"));
      EXPECT_TRUE(Near(batch.p(i, j), t.sources[s].p, "batch p"));
    }
    EXPECT_TRUE(Near(batch.error_ss[j], t.error.ss, "batch error SS"));
  }
}

}  // namespace
}  // namespace vodoe::estimation
