#include "sim/trajectory/trajectory.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace vodoe::sim {

Trajectory::Trajectory(std::vector<Segment> segments) {
  for (auto& s : segments) Append(std::move(s));
}

void Trajectory::Append(Segment segment) {
  if (!(segment.duration > 0.0)) {
    std::ostringstream msg;
    msg << "The trajectory segment '" << segment.label << "' has duration " << segment.duration
        << " s; it must be positive.";
    throw std::invalid_argument(msg.str());
  }
  if (!segments_.empty()) {
    const Segment& last = segments_.back();
    if ((last.EndPosition() - segment.start).norm() > 1e-6) {
      std::ostringstream msg;
      msg << "The trajectory segment '" << segment.label << "' starts at (" << segment.start.transpose()
          << ") but the previous segment '" << last.label << "' ends at (" << last.EndPosition().transpose()
          << "); segments must meet.";
      throw std::invalid_argument(msg.str());
    }
  }
  end_times_.push_back(Duration() + segment.duration);
  segments_.push_back(std::move(segment));
}

std::size_t Trajectory::SegmentIndex(double t) const {
  const auto it = std::upper_bound(end_times_.begin(), end_times_.end(), t);
  return std::min<std::size_t>(it - end_times_.begin(), segments_.size() - 1);
}

ReferenceState Trajectory::Evaluate(double t) const {
  if (segments_.empty()) return {};
  const std::size_t i = SegmentIndex(t);
  const double t0 = end_times_[i] - segments_[i].duration;
  return segments_[i].Evaluate(std::clamp(t - t0, 0.0, segments_[i].duration));
}

const std::string& Trajectory::LabelAt(double t) const {
  static const std::string kNone;
  return segments_.empty() ? kNone : segments_[SegmentIndex(t)].label;
}

void Trajectory::CheckInside(const ArenaOptions& arena, double margin) const {
  constexpr double kStep = 0.01;
  double t0 = 0.0;
  for (const Segment& s : segments_) {
    for (double u = 0.0; u <= s.duration + 1e-12; u += kStep) {
      const Eigen::Vector3d p = s.Evaluate(std::min(u, s.duration)).position;
      if (!arena.Contains(p, margin)) {
        std::ostringstream msg;
        msg << "The reference trajectory leaves the arena: segment '" << s.label << "' reaches ("
            << p.transpose() << ") m at t = " << t0 + u << " s, closer than " << margin
            << " m to the walls of the arena [" << arena.min_corner.transpose() << "] .. ["
            << arena.max_corner.transpose() << "]; move or shrink the trajectory.";
        throw std::invalid_argument(msg.str());
      }
    }
    t0 += s.duration;
  }
}

double Trajectory::MaxHorizontalAcceleration() const {
  double best = 0.0;
  for (double t = 0.0; t <= Duration(); t += 0.01) {
    best = std::max(best, Evaluate(t).acceleration.head<2>().norm());
  }
  return best;
}

}  // namespace vodoe::sim
