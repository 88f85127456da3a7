// The minimum-jerk (quintic) blend s(u) = 10u³ − 15u⁴ + 6u⁵ on u ∈ [0, 1] and its derivatives:
// rest-to-rest with zero velocity and acceleration at both ends, so trajectories built from it
// are C2 where segments meet at rest (the jerk, ±60/T³ at the ends, jumps there).
//
//   MinJerk s = MinJerkBlend(t / duration);   // s.value, s.d1, s.d2, s.d3 are d^k s / du^k
//
// Its peak slope is 15/8 at u = ½: a segment of length L and duration T peaks at 1.875 L/T.
#pragma once

namespace vodoe::sim {

struct MinJerk {
  double value = 0.0;  // s(u)
  double d1 = 0.0;     // ds/du
  double d2 = 0.0;     // d²s/du²
  double d3 = 0.0;     // d³s/du³
};

// u is clamped to [0, 1].
MinJerk MinJerkBlend(double u);

// The integral ∫₀ᵘ s(v) dv = 2.5u⁴ − 3u⁵ + u⁶ (used for angular-velocity ramps); u clamped.
double MinJerkIntegral(double u);

// Peak of ds/du, so that a segment of length L at peak speed v lasts kMinJerkPeakSlope·L/v.
inline constexpr double kMinJerkPeakSlope = 1.875;

}  // namespace vodoe::sim
