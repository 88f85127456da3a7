#include "estimation/ingest/time_association.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <queue>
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

// The unused MOCAP rows, as two "next unused" forests over the row indices (path halving):
// Right(j) is the first unused row ≥ j (m if none), Left(j) the last unused row ≤ j (−1 if none).
// Marking a row used links it to its neighbour, so each query costs near-constant time.
class UnusedRows {
 public:
  explicit UnusedRows(Eigen::Index m) : right_(static_cast<std::size_t>(m) + 1), left_(static_cast<std::size_t>(m) + 1) {
    for (std::size_t j = 0; j < right_.size(); ++j) right_[j] = left_[j] = static_cast<Eigen::Index>(j);
  }
  Eigen::Index Right(Eigen::Index j) { return Find(right_, j); }
  // left_ is shifted by one so that "none" (−1) has a slot: left_[j + 1] stands for row j.
  Eigen::Index Left(Eigen::Index j) { return Find(left_, j + 1) - 1; }
  void Use(Eigen::Index j) {
    right_[static_cast<std::size_t>(j)] = j + 1;
    left_[static_cast<std::size_t>(j) + 1] = j;
  }

 private:
  static Eigen::Index Find(std::vector<Eigen::Index>& parent, Eigen::Index j) {
    while (parent[static_cast<std::size_t>(j)] != j) {
      parent[static_cast<std::size_t>(j)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(j)])];
      j = parent[static_cast<std::size_t>(j)];
    }
    return j;
  }
  std::vector<Eigen::Index> right_, left_;
};

Association Nearest(const Eigen::VectorXd& vo_t, const Eigen::VectorXd& mocap_t, const Eigen::MatrixX3d& mocap,
                    const AssociationOptions& o, Association a) {
  // associate.py's rule: every candidate pair (|difference| < max_difference, strict), taken in
  // the order of its tuples (difference, first-file time, second-file time) with MOCAP the first
  // file, as in evaluate_ate.py (ground truth first), each sample used once. Listing every
  // candidate costs memory in proportion to max_difference (2.4 GB at 1e9 s on 13 MB of logs),
  // so the same greedy order is followed with one entry per VO sample instead: a heap of each
  // unmatched VO sample's best candidate among the unused MOCAP rows. An entry whose MOCAP row
  // was taken meanwhile is replaced by that sample's next best when it surfaces; since a
  // sample's best can only get worse as rows are taken, the heap's top, once current, is the
  // smallest candidate left — the pair associate.py takes next.
  const Eigen::Index n = vo_t.size(), m = mocap_t.size();
  const std::vector<double> mocap_times(mocap_t.data(), mocap_t.data() + m);
  // The candidate test of the sliding window the full listing used: monotone in the MOCAP time on
  // either side of t, so the nearest unused row on a side is the only one to try there.
  auto candidate = [&](double t, Eigen::Index j) {
    return !(mocap_t[j] <= t - o.max_difference) && mocap_t[j] < t + o.max_difference &&
           std::abs(mocap_t[j] - t) < o.max_difference;
  };
  UnusedRows unused(m);
  using Entry = std::tuple<double, Eigen::Index, Eigen::Index>;  // (difference, MOCAP row, VO row)
  // The best candidate of VO row i among the unused MOCAP rows: the nearest unused time at or
  // before t (the first row of that time: ties go to the smaller row) against the nearest after.
  auto best = [&](Eigen::Index i, Entry& entry) {
    const double t = vo_t[i] + o.time_offset;
    const auto after = static_cast<Eigen::Index>(std::upper_bound(mocap_times.begin(), mocap_times.end(), t) -
                                                 mocap_times.begin());
    bool found = false;
    Eigen::Index before = unused.Left(after - 1);
    if (before >= 0 && candidate(t, before)) {
      const auto first_of_time = static_cast<Eigen::Index>(
          std::lower_bound(mocap_times.begin(), mocap_times.end(), mocap_t[before]) - mocap_times.begin());
      before = unused.Right(first_of_time);
      entry = {std::abs(mocap_t[before] - t), before, i};
      found = true;
    }
    const Eigen::Index next = unused.Right(after);
    if (next < m && candidate(t, next)) {
      const Entry right{std::abs(mocap_t[next] - t), next, i};
      if (!found || right < entry) entry = right;
      found = true;
    }
    return found;
  };
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> heap;
  for (Eigen::Index i = 0; i < n; ++i) {
    Entry e;
    if (best(i, e)) heap.push(e);
  }
  std::vector<Eigen::Index> partner(static_cast<std::size_t>(n), -1);
  std::vector<bool> mocap_used(static_cast<std::size_t>(m), false);
  while (!heap.empty()) {
    const auto [d, j, i] = heap.top();
    heap.pop();
    if (mocap_used[static_cast<std::size_t>(j)]) {
      Entry e;
      if (best(i, e)) heap.push(e);
      continue;
    }
    partner[static_cast<std::size_t>(i)] = j;
    mocap_used[static_cast<std::size_t>(j)] = true;
    unused.Use(j);
  }
  std::vector<Eigen::Index> kept_mocap;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (partner[static_cast<std::size_t>(i)] < 0) {
      ++a.dropped_unmatched;
      continue;
    }
    a.vo_index.push_back(i);
    kept_mocap.push_back(partner[static_cast<std::size_t>(i)]);
    a.mocap_row.push_back(partner[static_cast<std::size_t>(i)]);
    a.mocap_weight.push_back(0.0);
  }
  const auto kept = static_cast<Eigen::Index>(a.vo_index.size());
  a.t.resize(kept);
  a.mocap.resize(kept, 3);
  for (Eigen::Index k = 0; k < kept; ++k) {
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
