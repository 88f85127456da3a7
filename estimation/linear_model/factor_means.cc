#include "estimation/linear_model/factor_means.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace vodoe::estimation {

namespace {

void CheckResponse(const FactorialData& data, const Eigen::Ref<const Eigen::VectorXd>& y) {
  if (static_cast<std::size_t>(y.size()) != data.Rows()) {
    throw std::invalid_argument("The response has " + std::to_string(y.size()) + " values but the table has " +
                                std::to_string(data.Rows()) + " runs.");
  }
  for (Eigen::Index i = 0; i < y.size(); ++i) {
    if (!std::isfinite(y[i])) {
      throw std::invalid_argument("The response is not finite in row " + std::to_string(i + 1) + ".");
    }
  }
}

const FactorColumn& Categorical(const FactorialData& data, std::size_t f) {
  const FactorColumn& c = data.Column(f);
  if (c.quantitative) {
    throw std::invalid_argument("Factor '" + c.name + "' is a covariate; level means need a categorical factor.");
  }
  return c;
}

}  // namespace

std::vector<LevelMeans> MainEffectMeans(const FactorialData& data, const Eigen::Ref<const Eigen::VectorXd>& y) {
  CheckResponse(data, y);
  std::vector<LevelMeans> out;
  for (const auto& c : data.Columns()) {
    if (c.quantitative) continue;
    LevelMeans m;
    m.factor = c.name;
    m.levels = c.level_names;
    const int levels = c.Levels();
    m.means = Eigen::VectorXd::Zero(levels);
    m.counts = Eigen::VectorXi::Zero(levels);
    for (std::size_t i = 0; i < c.codes.size(); ++i) {
      m.means[c.codes[i]] += y[static_cast<Eigen::Index>(i)];
      m.counts[c.codes[i]] += 1;
    }
    m.means.array() /= m.counts.cast<double>().array();
    m.steps = levels > 1 ? Eigen::VectorXd(m.means.tail(levels - 1) - m.means.head(levels - 1)) : Eigen::VectorXd();
    m.variation = m.means[levels - 1] - m.means[0];
    m.range = m.means.maxCoeff() - m.means.minCoeff();
    out.push_back(std::move(m));
  }
  return out;
}

InteractionMeans TwoFactorMeans(const FactorialData& data, const Eigen::Ref<const Eigen::VectorXd>& y, std::size_t a,
                                std::size_t b) {
  CheckResponse(data, y);
  const FactorColumn& ca = Categorical(data, a);
  const FactorColumn& cb = Categorical(data, b);
  InteractionMeans m;
  m.name = ca.name + "*" + cb.name;
  m.levels_a = ca.level_names;
  m.levels_b = cb.level_names;
  m.means = Eigen::MatrixXd::Zero(ca.Levels(), cb.Levels());
  m.counts = Eigen::MatrixXi::Zero(ca.Levels(), cb.Levels());
  for (std::size_t i = 0; i < ca.codes.size(); ++i) {
    m.means(ca.codes[i], cb.codes[i]) += y[static_cast<Eigen::Index>(i)];
    m.counts(ca.codes[i], cb.codes[i]) += 1;
  }
  for (Eigen::Index i = 0; i < m.means.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.means.cols(); ++j) {
      m.means(i, j) = m.counts(i, j) > 0 ? m.means(i, j) / m.counts(i, j) : std::numeric_limits<double>::quiet_NaN();
    }
  }
  return m;
}

}  // namespace vodoe::estimation
