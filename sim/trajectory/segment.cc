#include "sim/trajectory/segment.h"

#include <cmath>
#include <utility>

#include "sim/trajectory/min_jerk.h"

namespace vodoe::sim {

Segment Segment::Hold(const Eigen::Vector3d& p, double duration, double yaw_from, double yaw_to,
                      std::string label) {
  Segment s;
  s.kind = Kind::kHold;
  s.label = std::move(label);
  s.duration = duration;
  s.start = p;
  s.end = p;
  s.yaw_start = yaw_from;
  s.yaw_end = yaw_to;
  return s;
}

Segment Segment::Line(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double duration, double yaw,
                      std::string label) {
  Segment s;
  s.kind = Kind::kLine;
  s.label = std::move(label);
  s.duration = duration;
  s.start = a;
  s.end = b;
  s.yaw_start = yaw;
  s.yaw_end = yaw;
  return s;
}

Segment Segment::Arc(const Eigen::Vector3d& center, double radius, double angle_start,
                     double angle_total, double angular_speed, double ramp_time, double yaw,
                     bool yaw_follows, std::string label) {
  Segment s;
  s.kind = Kind::kArc;
  s.label = std::move(label);
  s.center = center;
  s.radius = radius;
  s.angle_start = angle_start;
  s.angle_total = angle_total;
  s.angular_speed = angular_speed;
  s.ramp_time = ramp_time;
  s.duration = std::abs(angle_total) / angular_speed + ramp_time;
  s.yaw_start = yaw;
  s.yaw_follows = yaw_follows;
  s.yaw_end = yaw_follows ? yaw + angle_total : yaw;
  s.start = center + radius * Eigen::Vector3d(std::cos(angle_start), std::sin(angle_start), 0.0);
  const double a1 = angle_start + angle_total;
  s.end = center + radius * Eigen::Vector3d(std::cos(a1), std::sin(a1), 0.0);
  return s;
}

Eigen::Vector3d Segment::EndPosition() const { return end; }
double Segment::EndYaw() const { return yaw_end; }

ReferenceState Segment::Evaluate(double t) const {
  ReferenceState r;
  switch (kind) {
    case Kind::kHold: {
      const MinJerk s = MinJerkBlend(t / duration);
      const double dy = yaw_end - yaw_start;
      r.position = start;
      r.yaw = yaw_start + dy * s.value;
      r.yaw_rate = dy * s.d1 / duration;
      return r;
    }
    case Kind::kLine: {
      const MinJerk s = MinJerkBlend(t / duration);
      const Eigen::Vector3d d = end - start;
      r.position = start + d * s.value;
      r.velocity = d * (s.d1 / duration);
      r.acceleration = d * (s.d2 / (duration * duration));
      r.jerk = d * (s.d3 / (duration * duration * duration));
      r.yaw = yaw_start;
      return r;
    }
    case Kind::kArc: {
      // Angular speed ω(t) = ω·[s(t/T_r) − s((t − (D − T_r))/T_r)]: a minimum-jerk rise over
      // the first T_r seconds and a fall over the last; θ(t) = ω·[F(t) − F(t − D + T_r)] with
      // F(t) = T_r·S(min(t/T_r, 1)) + max(0, t − T_r), S the blend's integral, so θ(D) = ω(D − T_r).
      const double sign = angle_total >= 0.0 ? 1.0 : -1.0;
      const double w = angular_speed * sign;
      const double tr = ramp_time;
      const double t_down = duration - tr;
      double theta, theta_d, theta_dd, theta_ddd;
      if (tr > 0.0) {
        const double u1 = t / tr, u2 = (t - t_down) / tr;
        const MinJerk s1 = MinJerkBlend(u1), s2 = MinJerkBlend(u2);
        const auto f = [tr](double tt) {
          return tt <= 0.0 ? 0.0 : tr * MinJerkIntegral(tt / tr) + (tt > tr ? tt - tr : 0.0);
        };
        theta = w * (f(t) - f(t - t_down));
        theta_d = w * (s1.value - s2.value);
        theta_dd = w * (s1.d1 - s2.d1) / tr;
        theta_ddd = w * (s1.d2 - s2.d2) / (tr * tr);
      } else {
        theta = w * t;
        theta_d = w;
        theta_dd = theta_ddd = 0.0;
      }
      const double th = angle_start + theta;
      const double c = std::cos(th), sn = std::sin(th);
      const Eigen::Vector3d e_r(c, sn, 0.0), e_t(-sn, c, 0.0);
      const double rr = radius;
      r.position = center + rr * e_r;
      r.velocity = rr * theta_d * e_t;
      r.acceleration = rr * (theta_dd * e_t - theta_d * theta_d * e_r);
      r.jerk = rr * ((theta_ddd - theta_d * theta_d * theta_d) * e_t - 3.0 * theta_d * theta_dd * e_r);
      r.yaw = yaw_follows ? yaw_start + theta : yaw_start;
      r.yaw_rate = yaw_follows ? theta_d : 0.0;
      return r;
    }
  }
  return r;
}

}  // namespace vodoe::sim
