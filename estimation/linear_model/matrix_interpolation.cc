#include "estimation/linear_model/matrix_interpolation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <stdexcept>

namespace vodoe::estimation {

Eigen::MatrixXd MatrixModel::Evaluate(double x) const {
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < rows; ++i) {
    for (Eigen::Index j = 0; j < cols; ++j) m(i, j) = Entry(i, j).intercept + Entry(i, j).slope * x;
  }
  return m;
}

int MatrixModel::LinearEntries() const {
  return static_cast<int>(std::count_if(entries.begin(), entries.end(), [](const EntryModel& e) { return e.linear; }));
}

std::string MatrixModel::Format(const std::string& variable) const {
  auto number = [&](double v) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.*g", digits, v);
    return std::string(buffer);
  };
  std::string out = "[";
  for (Eigen::Index i = 0; i < rows; ++i) {
    for (Eigen::Index j = 0; j < cols; ++j) {
      const EntryModel& e = Entry(i, j);
      out += number(e.intercept);
      if (e.linear) out += (e.slope < 0 ? " - " : " + ") + number(std::abs(e.slope)) + variable;
      if (j + 1 < cols) out += ", ";
    }
    if (i + 1 < rows) out += "; ";
  }
  return out + "]";
}

MatrixModel InterpolateMatrices(const std::vector<Eigen::MatrixXd>& matrices,
                                const Eigen::Ref<const Eigen::VectorXd>& factor_values,
                                const MatrixInterpolationOptions& options) {
  if (matrices.empty()) throw std::invalid_argument("Matrix interpolation needs at least one matrix per run, got none.");
  if (static_cast<Eigen::Index>(matrices.size()) != factor_values.size()) {
    throw std::invalid_argument("There are " + std::to_string(matrices.size()) + " matrices but " +
                                std::to_string(factor_values.size()) + " factor values; give one value per run.");
  }
  if (!(options.mean_difference_threshold >= 0.0) || !(options.range_difference_threshold >= 0.0)) {
    throw std::invalid_argument("MatrixInterpolationOptions thresholds must be >= 0 (mean: " +
                                std::to_string(options.mean_difference_threshold) +
                                ", range: " + std::to_string(options.range_difference_threshold) + ").");
  }
  const Eigen::Index rows = matrices[0].rows(), cols = matrices[0].cols();
  const auto runs = static_cast<Eigen::Index>(matrices.size());
  for (Eigen::Index r = 0; r < runs; ++r) {
    const Eigen::MatrixXd& m = matrices[static_cast<std::size_t>(r)];
    if (m.rows() != rows || m.cols() != cols) {
      throw std::invalid_argument("The matrix of run " + std::to_string(r + 1) + " is " + std::to_string(m.rows()) + "x" +
                                  std::to_string(m.cols()) + " but the first is " + std::to_string(rows) + "x" +
                                  std::to_string(cols) + "; all runs need matrices of the same size.");
    }
    if (!std::isfinite(factor_values[r])) {
      throw std::invalid_argument("The factor value of run " + std::to_string(r + 1) + " is not finite.");
    }
    for (Eigen::Index i = 0; i < rows; ++i) {
      for (Eigen::Index j = 0; j < cols; ++j) {
        if (!std::isfinite(m(i, j))) {
          throw std::invalid_argument("Entry (" + std::to_string(i + 1) + "," + std::to_string(j + 1) + ") of the matrix of run " +
                                      std::to_string(r + 1) + " is not finite.");
        }
      }
    }
  }
  // Runs grouped by level (distinct factor values).
  std::map<double, std::vector<Eigen::Index>> levels;
  for (Eigen::Index r = 0; r < runs; ++r) levels[factor_values[r]].push_back(r);
  if (levels.size() < 2) {
    throw std::invalid_argument("The factor takes a single value (" + std::to_string(factor_values[0]) +
                                ") over all runs, so no entry can be modelled in it.");
  }
  const double x_mean = factor_values.mean();
  const Eigen::VectorXd xc = factor_values.array() - x_mean;
  const double sxx = xc.squaredNorm();

  MatrixModel model;
  model.rows = rows;
  model.cols = cols;
  model.digits = options.digits;
  for (Eigen::Index i = 0; i < rows; ++i) {
    for (Eigen::Index j = 0; j < cols; ++j) {
      Eigen::VectorXd v(runs);
      for (Eigen::Index r = 0; r < runs; ++r) v[r] = matrices[static_cast<std::size_t>(r)](i, j);
      double mean_min = std::numeric_limits<double>::infinity(), mean_max = -mean_min;
      double range_min = mean_min, range_max = -mean_min;
      for (const auto& [value, members] : levels) {
        double sum = 0.0, lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (Eigen::Index r : members) {
          sum += v[r];
          lo = std::min(lo, v[r]);
          hi = std::max(hi, v[r]);
        }
        const double mean = sum / static_cast<double>(members.size());
        mean_min = std::min(mean_min, mean);
        mean_max = std::max(mean_max, mean);
        range_min = std::min(range_min, hi - lo);
        range_max = std::max(range_max, hi - lo);
      }
      EntryModel e;
      e.mean_difference = mean_max - mean_min;
      e.range_difference = range_max - range_min;
      e.linear = e.mean_difference > options.mean_difference_threshold ||
                 (options.range_difference_threshold > 0.0 && e.range_difference > options.range_difference_threshold);
      const double v_mean = v.mean();
      if (e.linear) {
        // Least squares v = a + b x (eq. 4.71–4.74 entries with x).
        e.slope = xc.dot(v.array().matrix() - Eigen::VectorXd::Constant(runs, v_mean)) / sxx;
        e.intercept = v_mean - e.slope * x_mean;
      } else {
        e.intercept = v_mean;
      }
      model.entries.push_back(e);
    }
  }
  return model;
}

}  // namespace vodoe::estimation
