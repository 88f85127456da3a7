#include "estimation/ingest/time_association.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <tuple>

namespace vodoe::estimation {
namespace {

std::string Number(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

void CheckIncreasing(const Eigen::VectorXd& t, const char* which, bool allow_repeated) {
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i])) {
      throw std::invalid_argument(std::string("The ") + which + " time " + std::to_string(i) + " is not finite.");
    }
    if (allow_repeated && i > 0 && t[i] < t[i - 1]) {
      throw std::invalid_argument(std::string("The ") + which + " times must not decrease; time " +
                                  std::to_string(i) + " (" + Number(t[i]) + " s) follows " + Number(t[i - 1]) +
                                  " s.");
    }
    if (!allow_repeated && i > 0 && !(t[i] > t[i - 1])) {
      throw std::invalid_argument(std::string("The ") + which + " times must increase strictly; time " +
                                  std::to_string(i) + " (" + Number(t[i]) + " s) follows " + Number(t[i - 1]) +
                                  " s.");
    }
  }
}

Association Interpolate(const Eigen::VectorXd& vo_t, const Eigen::VectorXd& mocap_t, const Eigen::MatrixX3d& mocap,
                        const AssociationOptions& o, Association a) {
  std::vector<Eigen::Vector3d> rows;
  std::vector<double> times;
  rows.reserve(static_cast<std::size_t>(vo_t.size()));
  const Eigen::Index m = mocap_t.size();
  Eigen::Index j = 0;  // mocap_t[j] <= t < mocap_t[j + 1] for the current VO time (times increase)
  for (Eigen::Index i = 0; i < vo_t.size(); ++i) {
    const double t = vo_t[i] + o.time_offset;
    if (t < mocap_t[0] || t > mocap_t[m - 1]) {
      ++a.dropped_outside;
      continue;
    }
    while (j + 1 < m && mocap_t[j + 1] <= t) ++j;
    Eigen::Vector3d p;
    double w = 0.0;
    if (t == mocap_t[j]) {
      p = mocap.row(j).transpose();  // on a sample: no interval to judge
    } else {
      const double h = mocap_t[j + 1] - mocap_t[j];
      if (h > o.max_gap) {
        ++a.dropped_in_gap;
        continue;
      }
      w = (t - mocap_t[j]) / h;
      p = ((1.0 - w) * mocap.row(j) + w * mocap.row(j + 1)).transpose();
    }
    a.vo_index.push_back(i);
    a.mocap_row.push_back(j);
    a.mocap_weight.push_back(w);
    times.push_back(t);
    rows.push_back(p);
  }
  a.t = Eigen::Map<const Eigen::VectorXd>(times.data(), static_cast<Eigen::Index>(times.size()));
  a.mocap.resize(static_cast<Eigen::Index>(rows.size()), 3);
  for (std::size_t k = 0; k < rows.size(); ++k) a.mocap.row(static_cast<Eigen::Index>(k)) = rows[k].transpose();
  return a;
}

Association Nearest(const Eigen::VectorXd& vo_t, const Eigen::VectorXd& mocap_t, const Eigen::MatrixX3d& mocap,
                    const AssociationOptions& o, Association a) {
  // Every candidate pair, as associate.py builds them (|difference| < max_difference, strict),
  // found with a sliding window since both time lists increase; sorted as its tuples
  // (difference, first-file time, second-file time) with MOCAP the first file, as in
  // evaluate_ate.py (ground truth first).
  std::vector<std::tuple<double, Eigen::Index, Eigen::Index>> candidates;
  const Eigen::Index m = mocap_t.size();
  Eigen::Index first = 0;
  for (Eigen::Index i = 0; i < vo_t.size(); ++i) {
    const double t = vo_t[i] + o.time_offset;
    while (first < m && mocap_t[first] <= t - o.max_difference) ++first;
    for (Eigen::Index j = first; j < m && mocap_t[j] < t + o.max_difference; ++j) {
      const double d = std::abs(mocap_t[j] - t);
      if (d < o.max_difference) candidates.emplace_back(d, j, i);
    }
  }
  std::sort(candidates.begin(), candidates.end());
  std::vector<Eigen::Index> partner(static_cast<std::size_t>(vo_t.size()), -1);
  std::vector<bool> mocap_used(static_cast<std::size_t>(m), false);
  for (const auto& [d, j, i] : candidates) {
    if (partner[static_cast<std::size_t>(i)] >= 0 || mocap_used[static_cast<std::size_t>(j)]) continue;
    partner[static_cast<std::size_t>(i)] = j;
    mocap_used[static_cast<std::size_t>(j)] = true;
  }
  std::vector<Eigen::Index> kept_mocap;
  for (Eigen::Index i = 0; i < vo_t.size(); ++i) {
    if (partner[static_cast<std::size_t>(i)] < 0) {
      ++a.dropped_unmatched;
      continue;
    }
    a.vo_index.push_back(i);
    kept_mocap.push_back(partner[static_cast<std::size_t>(i)]);
    a.mocap_row.push_back(partner[static_cast<std::size_t>(i)]);
    a.mocap_weight.push_back(0.0);
  }
  const auto n = static_cast<Eigen::Index>(a.vo_index.size());
  a.t.resize(n);
  a.mocap.resize(n, 3);
  for (Eigen::Index k = 0; k < n; ++k) {
    a.t[k] = vo_t[a.vo_index[static_cast<std::size_t>(k)]] + o.time_offset;
    a.mocap.row(k) = mocap.row(kept_mocap[static_cast<std::size_t>(k)]);
  }
  return a;
}

// The index numpy's argmin(|y − x|) gives over the non-decreasing y: the first index of the
// smallest difference. |y − x| falls and then rises along y, so the smallest is at the first y ≥ x
// or at the last y below it — the first index of that value, as argmin takes the first of equals.
Eigen::Index NearestIndex(const std::vector<double>& y, double x) {
  const auto above = static_cast<Eigen::Index>(std::lower_bound(y.begin(), y.end(), x) - y.begin());
  const auto n = static_cast<Eigen::Index>(y.size());
  if (above == 0) return 0;
  const auto below = static_cast<Eigen::Index>(
      std::lower_bound(y.begin(), y.begin() + above, y[static_cast<std::size_t>(above - 1)]) - y.begin());
  if (above == n) return below;
  const double d_below = std::abs(y[static_cast<std::size_t>(below)] - x);
  const double d_above = std::abs(y[static_cast<std::size_t>(above)] - x);
  return d_above < d_below ? above : below;
}

Association Evo(const Eigen::VectorXd& vo_t, const Eigen::VectorXd& mocap_t, const Eigen::MatrixX3d& mocap,
                const AssociationOptions& o, Association a) {
  // evo's associate_trajectories(traj_ref = MOCAP, traj_est = VO, max_diff, offset_2 = offset):
  // the estimate is "longer" only when it has strictly more samples.
  const bool vo_longer = vo_t.size() > mocap_t.size();
  const Eigen::VectorXd& short_t = vo_longer ? mocap_t : vo_t;
  const Eigen::VectorXd& long_t = vo_longer ? vo_t : mocap_t;
  // matching_time_indices: stamps_2 = copy(long) + offset_2, with offset_2 = +offset when the
  // estimate is the longer, −offset otherwise; diffs = |stamps_2 − stamp_1|.
  const double offset_2 = vo_longer ? o.time_offset : -o.time_offset;
  std::vector<double> shifted(static_cast<std::size_t>(long_t.size()));
  for (Eigen::Index j = 0; j < long_t.size(); ++j) shifted[static_cast<std::size_t>(j)] = long_t[j] + offset_2;
  std::vector<std::pair<Eigen::Index, Eigen::Index>> pairs;  // (VO row, MOCAP row)
  for (Eigen::Index i = 0; i < short_t.size(); ++i) {
    const Eigen::Index j = NearestIndex(shifted, short_t[i]);
    if (std::abs(shifted[static_cast<std::size_t>(j)] - short_t[i]) <= o.max_difference) {
      pairs.emplace_back(vo_longer ? j : i, vo_longer ? i : j);
    }
  }
  const auto n = static_cast<Eigen::Index>(pairs.size());
  a.t.resize(n);
  a.mocap.resize(n, 3);
  std::vector<bool> vo_used(static_cast<std::size_t>(vo_t.size()), false);
  for (Eigen::Index k = 0; k < n; ++k) {
    const auto [i, j] = pairs[static_cast<std::size_t>(k)];
    vo_used[static_cast<std::size_t>(i)] = true;
    a.vo_index.push_back(i);
    a.mocap_row.push_back(j);
    a.mocap_weight.push_back(0.0);
    a.t[k] = vo_t[i] + o.time_offset;
    a.mocap.row(k) = mocap.row(j);
  }
  a.dropped_unmatched = static_cast<Eigen::Index>(std::count(vo_used.begin(), vo_used.end(), false));
  return a;
}

}  // namespace

void AssociationOptions::Validate() const {
  if (!std::isfinite(time_offset)) throw std::invalid_argument("The time offset must be a finite number of seconds.");
  if (!(max_gap > 0.0) || !std::isfinite(max_gap)) {
    throw std::invalid_argument("max_gap must be a positive number of seconds, not " + Number(max_gap) + ".");
  }
  if (!(max_difference > 0.0) || !std::isfinite(max_difference)) {
    throw std::invalid_argument("max_difference must be a positive number of seconds, not " + Number(max_difference) +
                                ".");
  }
}

Association AssociateTimes(const Eigen::VectorXd& vo_t, const Eigen::VectorXd& mocap_t,
                           const Eigen::MatrixX3d& mocap_position, const AssociationOptions& options) {
  options.Validate();
  if (vo_t.size() == 0) throw std::invalid_argument("The VO log has no samples to associate.");
  if (mocap_t.size() == 0) throw std::invalid_argument("The MOCAP log has no samples to associate with.");
  if (mocap_position.rows() != mocap_t.size()) {
    throw std::invalid_argument("The MOCAP log has " + std::to_string(mocap_t.size()) + " times but " +
                                std::to_string(mocap_position.rows()) + " positions.");
  }
  CheckIncreasing(vo_t, "VO", options.allow_repeated_times);
  CheckIncreasing(mocap_t, "MOCAP", options.allow_repeated_times);
  Association a;
  for (Eigen::Index j = 1; j < mocap_t.size(); ++j) {
    a.largest_mocap_interval = std::max(a.largest_mocap_interval, mocap_t[j] - mocap_t[j - 1]);
  }
  switch (options.method) {
    case AssociationMethod::kInterpolate: return Interpolate(vo_t, mocap_t, mocap_position, options, a);
    case AssociationMethod::kNearest: return Nearest(vo_t, mocap_t, mocap_position, options, a);
    case AssociationMethod::kEvo: return Evo(vo_t, mocap_t, mocap_position, options, a);
  }
  return a;
}

const char* AssociationMethodName(AssociationMethod method) {
  switch (method) {
    case AssociationMethod::kInterpolate: return "interpolate";
    case AssociationMethod::kNearest: return "nearest";
    case AssociationMethod::kEvo: return "evo";
  }
  return "interpolate";
}

AssociationMethod ParseAssociationMethod(const std::string& name) {
  if (name == "interpolate") return AssociationMethod::kInterpolate;
  if (name == "nearest") return AssociationMethod::kNearest;
  if (name == "evo") return AssociationMethod::kEvo;
  throw std::invalid_argument("Unknown association '" + name + "'; expected interpolate, nearest or evo.");
}

}  // namespace vodoe::estimation
