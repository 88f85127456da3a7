// The scenario's simulation sections and the run → flight mapping: the embedded thesis
// scenario maps each of its 16 runs to the factor levels of Table 1.1 and lists the 16
// non-positive coefficient values its policy changes; a scenario without a policy gets an error
// naming the cell; unknown keys and bad values in `flight:`/`error_model:` are errors with
// file:line:column.
#include <string>

#include <gtest/gtest.h>

#include "doe/design.h"
#include "doe/flight_setup.h"
#include "doe/scenario.h"
#include "doe/yaml_reader.h"

namespace vodoe::doe {
namespace {

const char* const kBase =
    "seed: 3\n"
    "factors:\n"
    "  - {name: height, unit: m, levels: [1, 2]}\n"
    "  - {name: tav, unit: rad/s, levels: [0.2, 0.6]}\n"
    "  - {name: yf, levels: [\"no\", \"yes\"]}\n"
    "  - {name: light, unit: lx, levels: [100, 250]}\n"
    "design: {type: full}\n";

std::string ErrorOf(const std::string& text) {
  try {
    LoadScenarioText(text, "user.yaml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(FlightSetup, ThesisRunsMapToTheirLevelsAndKeys) {
  const Scenario s = LoadEmbeddedScenario("thesis");
  const Design d = BuildDesign(s.factors, s.design, s.seed);
  ASSERT_EQ(d.runs.size(), 16u);
  for (const DesignRun& run : d.runs) {
    const sim::FlightSpec spec = MakeFlightSpec(s, d, run);
    EXPECT_EQ(spec.height, run.levels[0].value);
    EXPECT_EQ(spec.tav, run.levels[1].value);
    EXPECT_EQ(spec.yaw_following, run.levels[2].label == "yes");
    EXPECT_EQ(spec.key.design_point, static_cast<std::uint32_t>(run.design_point));
    EXPECT_EQ(spec.key.seed, s.seed);
    EXPECT_TRUE(spec.error.use_noise);
    EXPECT_FALSE(spec.error.use_state_space);
    EXPECT_NE(spec.cell.find("run " + std::to_string(run.run) + " (height="), std::string::npos) << spec.cell;
  }
  EXPECT_EQ(ListPolicyAdjustments(s, d).size(), 16u);
}

TEST(FlightSetup, ScenarioWithoutPolicyNamesTheCellCoefficientAndValue) {
  const Scenario s = LoadScenarioText(kBase, "user.yaml");
  const Design d = BuildDesign(s.factors, s.design, s.seed);
  std::string first_error;
  for (const DesignRun& run : d.runs) {
    try {
      MakeFlightSpec(s, d, run);
    } catch (const std::invalid_argument& e) {
      if (first_error.empty()) first_error = e.what();
    }
  }
  EXPECT_NE(first_error.find("At run "), std::string::npos) << first_error;
  EXPECT_NE(first_error.find("evaluates to -"), std::string::npos) << first_error;
  EXPECT_NE(first_error.find("non_positive_policy"), std::string::npos) << first_error;
}

TEST(FlightSetup, UnknownKeysAndBadValuesAreErrorsWithFileLineColumn) {
  EXPECT_NE(ErrorOf(std::string(kBase) + "flight:\n  trajectory:\n    radius: 2\n")
                .find("user.yaml:10:5: flight.trajectory: unknown key 'radius'"),
            std::string::npos)
      << ErrorOf(std::string(kBase) + "flight:\n  trajectory:\n    radius: 2\n");
  EXPECT_NE(ErrorOf(std::string(kBase) + "flight:\n  vo: {rate: -15}\n").find("user.yaml:9:"), std::string::npos);
  EXPECT_NE(ErrorOf(std::string(kBase) + "error_model:\n  components: [noise, wind]\n").find("unknown component 'wind'"),
            std::string::npos);
  EXPECT_NE(ErrorOf(std::string(kBase) + "error_model:\n  noise: {non_positive_policy: clamp}\n")
                .find("non_positive_policy"),
            std::string::npos);
}

TEST(FlightSetup, WaypointTrajectoryAndVehicleSettingsAreRead) {
  const std::string text = std::string(kBase) +
                           "flight:\n"
                           "  physics_rate: 250\n"
                           "  trajectory: {kind: waypoints, speed: 0.4, waypoints: [[0, 0, 0], [0, 0, 1], [1, 0, 1], [0, 0, 0]]}\n"
                           "  vehicle: {mass: 2.5, linear_drag: [0.2, 0.2, 0.4]}\n"
                           "  vo: {rate: 30, jitter: 0.001}\n"
                           "error_model:\n"
                           "  components: [physical]\n"
                           "  physical: {depth_coefficient: 0.004}\n";
  const Scenario s = LoadScenarioText(text, "user.yaml");
  const sim::FlightOptions& f = s.simulation.flight;
  EXPECT_TRUE(f.use_waypoints);
  ASSERT_EQ(f.waypoints.waypoints.size(), 4u);
  EXPECT_EQ(f.waypoints.waypoints[2], Eigen::Vector3d(1, 0, 1));
  EXPECT_EQ(f.waypoints.speed, 0.4);
  EXPECT_EQ(f.physics_rate, 250.0);
  EXPECT_EQ(f.vehicle.mass, 2.5);
  EXPECT_EQ(f.vehicle.linear_drag.z(), 0.4);
  EXPECT_EQ(f.vo.rate, 30.0);
  const Design d = BuildDesign(s.factors, s.design, s.seed);
  const sim::FlightSpec spec = MakeFlightSpec(s, d, d.runs[0]);  // no noise: no policy needed
  EXPECT_FALSE(spec.error.use_noise);
  EXPECT_TRUE(spec.error.use_physical);
  EXPECT_EQ(spec.error.physical.depth_coefficient, 0.004);
  EXPECT_EQ(spec.error.rate, 30.0);
  EXPECT_NE(ErrorOf(std::string(kBase) + "flight:\n  trajectory: {kind: waypoints}\n").find("at least 2 points"),
            std::string::npos);
}

TEST(FlightSetup, StateSpaceAndPerCellCoefficientsAreRead) {
  const std::string text = std::string(kBase) +
                           "error_model:\n"
                           "  components: [noise, state_space]\n"
                           "  noise:\n"
                           "    source: cells\n"
                           "    cells:\n"
                           "      - {design_point: 0, N: [1e-4, 2e-4, 3e-4], K: [-1e-3, 0, 0]}\n"
                           "    non_positive_policy: thesis\n"
                           "  state_space: {innovation_std: [0.001, 0.002, 0.003]}\n";
  const Scenario s = LoadScenarioText(text, "user.yaml");
  const Design d = BuildDesign(s.factors, s.design, s.seed);
  const DesignRun* first = nullptr;
  for (const auto& r : d.runs) {
    if (r.design_point == 0) first = &r;
  }
  ASSERT_NE(first, nullptr);
  const sim::FlightSpec spec = MakeFlightSpec(s, d, *first);
  EXPECT_EQ(spec.error.noise[1].N, 2e-4);
  EXPECT_EQ(spec.error.noise[0].K, 1e-3);
  ASSERT_EQ(spec.error.adjustments.size(), 1u);
  EXPECT_TRUE(spec.error.use_state_space);
  EXPECT_NEAR(spec.error.state_space.innovation_covariance(2, 2), 9e-6, 1e-18);
  EXPECT_NEAR(spec.error.state_space.A(2, 2), 0.9616464 - 0.0196969 * first->levels[1].value, 1e-12);
  for (const auto& r : d.runs) {
    if (r.design_point != 0) {
      EXPECT_THROW(MakeFlightSpec(s, d, r), std::invalid_argument);
      break;
    }
  }
}

}  // namespace
}  // namespace vodoe::doe
