// Tracking properties of the simulated thesis flights: on every cell of the thesis design the
// true CG follows the reference with RMS 3-D error below 5 cm and peak below 15 cm, with and
// without yaw following; yaw follows the velocity within 5° when YF is on; the vehicle lands
// where it took off.
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <numbers>

#include <gtest/gtest.h>

#include "sim/flight_simulator.h"
#include "sim/vo_error/thesis_models.h"

namespace vodoe::sim {
namespace {

constexpr double kMaxRms = 0.05;           // m (issue 6)
constexpr double kMaxPeak = 0.15;          // m
constexpr double kMaxYawError = 5.0 * std::numbers::pi / 180.0;
constexpr double kMaxLandingOffset = 0.05; // m from the take-off point

FlightSpec ThesisSpec(double height, double tav, bool yf, double light, int cell) {
  FlightSpec s;
  s.height = height;
  s.tav = tav;
  s.yaw_following = yf;
  s.cell = "cell " + std::to_string(cell);
  s.key = {.seed = 1, .design_point = static_cast<std::uint32_t>(cell), .replicate = 0};
  const EvaluatedNoise e = EvaluateNoiseModels(ThesisNoiseModels(), {{"height", height}, {"tav", tav}, {"light", light}},
                                               yf, NonPositivePolicy::kThesis, s.cell);
  s.error.noise = e.coefficients;
  s.error.adjustments = e.adjustments;
  return s;
}

TEST(FlightTracking, EveryThesisCellTracksWithinFiveCentimetresAndLandsAtTakeOff) {
  const FlightOptions options;
  int cell = 0;
  for (double light : {100.0, 250.0}) {
    if (std::getenv("VODOE_TEST_QUICK") && light > 100.0) break;  // light does not change the flight
    for (bool yf : {false, true}) {
      for (double tav : {0.2, 0.6}) {
        for (double height : {1.0, 2.0}) {
          const auto start = std::chrono::steady_clock::now();
          const FlightRecord r = SimulateFlight(ThesisSpec(height, tav, yf, light, cell), options);
          const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          SCOPED_TRACE("height " + std::to_string(height) + " tav " + std::to_string(tav) + " yf " +
                       std::to_string(yf));
          std::cout << "cell " << cell << " h=" << height << " tav=" << tav << " yf=" << yf << ": "
                    << FlightStatusName(r.status) << ", " << r.duration << " s in " << wall << " s, rms "
                    << r.tracking_rms << " m, peak " << r.tracking_peak << " m, yaw "
                    << r.yaw_following_peak_error * 180 / std::numbers::pi << " deg, final "
                    << r.final_position.transpose() << "\n";
          EXPECT_EQ(r.status, FlightStatus::kCompleted) << r.status_message;
          EXPECT_LT(r.tracking_rms, kMaxRms);
          EXPECT_LT(r.tracking_peak, kMaxPeak);
          if (yf) {
            EXPECT_LT(r.yaw_following_peak_error, kMaxYawError);
          }
          EXPECT_LT(r.final_position.norm(), kMaxLandingOffset);
          EXPECT_EQ(r.vo_t.size(), r.vo_error.rows());
          EXPECT_TRUE(r.vo_position.allFinite());
          ++cell;
        }
      }
    }
  }
}

}  // namespace
}  // namespace vodoe::sim
