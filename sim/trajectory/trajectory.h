// A reference trajectory: a sequence of segments (sim/trajectory/segment.h) that meet at rest,
// evaluated at any time; before 0 it is the first point, after the end the last one.
//
//   Trajectory traj = BuildThesisTrajectory({.height = 1, .tav = 0.2, .yaw_following = true});
//   ReferenceState r = traj.Evaluate(12.3);
//   traj.CheckInside(arena, 0.3);   // throws naming the segment that leaves the arena
#pragma once

#include <string>
#include <vector>

#include "sim/trajectory/reference_state.h"
#include "sim/trajectory/segment.h"
#include "sim/vehicle/arena.h"

namespace vodoe::sim {

class Trajectory {
 public:
  Trajectory() = default;
  explicit Trajectory(std::vector<Segment> segments);

  // Appends a segment; throws std::invalid_argument if it does not start where the last one
  // ended (position within 1 µm) or its duration is not positive.
  void Append(Segment segment);

  ReferenceState Evaluate(double t) const;
  double Duration() const { return end_times_.empty() ? 0.0 : end_times_.back(); }
  const std::vector<Segment>& Segments() const { return segments_; }
  // The label of the segment active at t ("climb", "circles", …).
  const std::string& LabelAt(double t) const;

  // Throws std::invalid_argument naming the segment, time and point if the reference comes
  // closer than `margin` (m) to a wall or the ceiling (sampled every 10 ms, plus arc extremes).
  void CheckInside(const ArenaOptions& arena, double margin) const;
  // The largest horizontal acceleration of the reference (sampled every 10 ms), m/s².
  double MaxHorizontalAcceleration() const;

 private:
  std::size_t SegmentIndex(double t) const;
  std::vector<Segment> segments_;
  std::vector<double> end_times_;
};

}  // namespace vodoe::sim
