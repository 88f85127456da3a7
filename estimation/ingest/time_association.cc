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

void CheckIncreasing(const Eigen::VectorXd& t, const char* which) {
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i])) {
      throw std::invalid_argument(std::string("The ") + which + " time " + std::to_string(i) + " is not finite.");
    }
    if (i > 0 && !(t[i] > t[i - 1])) {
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
  CheckIncreasing(vo_t, "VO");
  CheckIncreasing(mocap_t, "MOCAP");
  Association a;
  for (Eigen::Index j = 1; j < mocap_t.size(); ++j) {
    a.largest_mocap_interval = std::max(a.largest_mocap_interval, mocap_t[j] - mocap_t[j - 1]);
  }
  return options.method == AssociationMethod::kInterpolate ? Interpolate(vo_t, mocap_t, mocap_position, options, a)
                                                           : Nearest(vo_t, mocap_t, mocap_position, options, a);
}

const char* AssociationMethodName(AssociationMethod method) {
  return method == AssociationMethod::kNearest ? "nearest" : "interpolate";
}

AssociationMethod ParseAssociationMethod(const std::string& name) {
  if (name == "interpolate") return AssociationMethod::kInterpolate;
  if (name == "nearest") return AssociationMethod::kNearest;
  throw std::invalid_argument("Unknown association '" + name + "'; expected interpolate or nearest.");
}

}  // namespace vodoe::estimation
