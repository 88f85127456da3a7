// Checks the noise-model exports: the simulator block and the Kalibr-style summary carry every
// fitted term per axis, the numbers read back as the same doubles, and bad names are refused.
#include "estimation/allan/noise_model_export.h"

#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

namespace vodoe::estimation {
namespace {

NoiseFit FitWith(double n, double k, double t_b, double q_b, double r) {
  NoiseFit f;
  f.model = NoiseModelKind::kNKGMR;
  f.terms.n = n;
  f.terms.k = k;
  f.terms.t_b = t_b;
  f.terms.q_b = q_b;
  f.terms.r = r;
  return f;
}

// The number after `key` on the first line of `text` that contains `line_marker`.
double Field(const std::string& text, const std::string& line_marker, const std::string& key) {
  const std::size_t line = text.find(line_marker);
  EXPECT_NE(line, std::string::npos) << line_marker << "\n" << text;
  if (line == std::string::npos) return 0.0;
  const std::size_t end = text.find('\n', line);
  const std::size_t at = text.find(key, line);
  EXPECT_TRUE(at != std::string::npos && at < end) << key << " on the line of " << line_marker << "\n" << text;
  if (at == std::string::npos || at >= end) return 0.0;
  return std::strtod(text.c_str() + at + key.size(), nullptr);
}

TEST(AllanExportTest, SimulatorBlockCarriesEveryTermPerAxisExactly) {
  const std::vector<AxisNoiseModel> axes = {{"x", FitWith(0.1 / 3.0, 1e-4, 20.5, 1.0 / 7.0 * 1e-6, 0.0)},
                                            {"y", FitWith(2e-4, 3e-3, 51.25, 2e-6, 1e-7)}};
  const std::string yaml = NoiseModelYaml(axes, 15.0);
  EXPECT_EQ(Field(yaml, "rate_hz:", "rate_hz: "), 15.0);
  EXPECT_NE(yaml.find("model: nkgmr"), std::string::npos);
  EXPECT_EQ(Field(yaml, "    x: {", "{N: "), 0.1 / 3.0);  // 17 digits: the same double
  EXPECT_EQ(Field(yaml, "    x: {", "Q_B: "), 1.0 / 7.0 * 1e-6);
  EXPECT_EQ(Field(yaml, "    y: {", "T_B: "), 51.25);
  EXPECT_EQ(Field(yaml, "    y: {", " R: "), 1e-7);
}

TEST(AllanExportTest, KalibrSummaryMapsNoiseDensityToNAndRandomWalkToK) {
  const std::vector<AxisNoiseModel> axes = {{"x", FitWith(1e-3, 2e-5, 10, 1e-6, 0)},
                                            {"z", FitWith(4e-3, 5e-5, 10, 1e-6, 0)}};
  const std::string yaml = KalibrImuYaml(axes, 200.0);
  EXPECT_EQ(Field(yaml, "update_rate:", "update_rate: "), 200.0);
  EXPECT_EQ(Field(yaml, "noise_density:", "noise_density: ["), 1e-3);
  EXPECT_EQ(Field(yaml, "noise_density:", ", "), 4e-3);
  EXPECT_EQ(Field(yaml, "random_walk:", "random_walk: ["), 2e-5);
  EXPECT_NE(yaml.find("axes: [x, z]"), std::string::npos);
}

TEST(AllanExportTest, RejectsEmptyListBadAxisNameAndRate) {
  EXPECT_THROW(NoiseModelYaml({}, 15.0), std::invalid_argument);
  EXPECT_THROW(NoiseModelYaml({{"x: y", NoiseFit{}}}, 15.0), std::invalid_argument);
  EXPECT_THROW(KalibrImuYaml({{"x", NoiseFit{}}}, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace vodoe::estimation
