#include "estimation/linear_model/design_matrix.h"

#include <stdexcept>
#include <string>

namespace vodoe::estimation {

Eigen::MatrixXd CodeFactor(const FactorColumn& factor) {
  const Eigen::Index n = factor.values.size();
  if (factor.quantitative) return factor.values;
  const int levels = factor.Levels();
  if (levels < 2) {
    throw std::invalid_argument("Factor '" + factor.name + "' has only one level (" +
                                (levels == 1 ? factor.level_names[0] : std::string("none")) +
                                ") in the data; a factor needs at least two levels to have an effect.");
  }
  Eigen::MatrixXd coded = Eigen::MatrixXd::Zero(n, levels - 1);
  for (Eigen::Index i = 0; i < n; ++i) {
    const int code = factor.codes[static_cast<std::size_t>(i)];
    if (code == levels - 1) {
      coded.row(i).setConstant(-1.0);
    } else {
      coded(i, code) = 1.0;
    }
  }
  return coded;
}

DesignMatrix BuildDesignMatrix(const FactorialData& data, const ModelTerms& terms, bool intercept) {
  const auto n = static_cast<Eigen::Index>(data.Rows());
  if (terms.FactorsUsed() > data.Factors()) {
    throw std::invalid_argument("The model uses factor number " + std::to_string(terms.FactorsUsed()) +
                                " but the table has only " + std::to_string(data.Factors()) + " factors.");
  }
  std::vector<Eigen::MatrixXd> coded(data.Factors());
  std::vector<bool> used(data.Factors(), false);
  for (const auto& t : terms.Terms()) {
    for (std::size_t f : t) used[f] = true;
  }
  for (std::size_t f = 0; f < data.Factors(); ++f) {
    if (used[f]) coded[f] = CodeFactor(data.Column(f));
  }
  DesignMatrix dm;
  dm.intercept = intercept;
  std::vector<Eigen::MatrixXd> blocks;
  Eigen::Index columns = intercept ? 1 : 0;
  for (const auto& t : terms.Terms()) {
    Eigen::MatrixXd block = coded[t[0]];
    for (std::size_t k = 1; k < t.size(); ++k) {
      const Eigen::MatrixXd& next = coded[t[k]];
      Eigen::MatrixXd product(n, block.cols() * next.cols());
      for (Eigen::Index a = 0; a < block.cols(); ++a) {
        for (Eigen::Index b = 0; b < next.cols(); ++b) {
          product.col(a * next.cols() + b) = block.col(a).cwiseProduct(next.col(b));
        }
      }
      block = std::move(product);
    }
    dm.term_start.push_back(columns);
    dm.term_columns.push_back(block.cols());
    columns += block.cols();
    blocks.push_back(std::move(block));
  }
  dm.matrix.resize(n, columns);
  if (intercept) dm.matrix.col(0).setOnes();
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    dm.matrix.middleCols(dm.term_start[i], dm.term_columns[i]) = blocks[i];
  }
  return dm;
}

}  // namespace vodoe::estimation
