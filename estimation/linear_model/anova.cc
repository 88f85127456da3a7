#include "estimation/linear_model/anova.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/QR>
#include <boost/math/distributions/fisher_f.hpp>

namespace vodoe::estimation {

namespace {

// Orthonormal basis (thin Q) of the columns of `a`, assumed of full column rank.
Eigen::MatrixXd ThinQ(const Eigen::MatrixXd& a) {
  if (a.cols() == 0) return Eigen::MatrixXd(a.rows(), 0);
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(a);
  return qr.householderQ() * Eigen::MatrixXd::Identity(a.rows(), a.cols());
}

// The columns of `x` made orthogonal to the orthonormal basis `q` (twice, for accuracy).
Eigen::MatrixXd Orthogonalize(const Eigen::MatrixXd& x, const Eigen::MatrixXd& q) {
  if (q.cols() == 0) return x;
  Eigen::MatrixXd z = x - q * (q.transpose() * x);
  z -= q * (q.transpose() * z);
  return z;
}

}  // namespace

double FUpperTail(double f, double df1, double df2) {
  if (std::isnan(f)) return std::numeric_limits<double>::quiet_NaN();
  if (f <= 0.0) return 1.0;
  if (std::isinf(f)) return 0.0;
  // No promotion to long double inside Boost: double accuracy (~1e-15 relative) at a fraction of
  // the cost, which matters when millions of tables are computed.
  using Policy = boost::math::policies::policy<boost::math::policies::promote_double<false>>;
  const boost::math::fisher_f_distribution<double, Policy> dist(df1, df2);
  return boost::math::cdf(boost::math::complement(dist, f));
}

std::size_t AnovaTable::IndexOf(const std::string& name) const {
  std::string list;
  for (std::size_t i = 0; i < sources.size(); ++i) {
    if (sources[i].name == name) return i;
    list += (list.empty() ? "" : ", ") + sources[i].name;
  }
  throw std::invalid_argument("The ANOVA table has no source '" + name + "'; its sources are: " + list + ".");
}

AnovaModel::AnovaModel(const FactorialData& data, const ModelTerms& terms, AnovaOptions options)
    : options_(options), terms_(terms), design_(BuildDesignMatrix(data, terms, true)) {
  const std::vector<std::string> factor_names = data.Names();
  const Eigen::Index n = design_.matrix.rows();
  const Eigen::Index p = design_.matrix.cols();
  const std::size_t t_count = terms.Size();
  for (std::size_t t = 0; t < t_count; ++t) names_.push_back(terms.Name(t, factor_names));
  term_df_.resize(static_cast<Eigen::Index>(t_count));
  const Eigen::MatrixXd& x = design_.matrix;
  auto block = [&](std::size_t t) { return x.middleCols(design_.term_start[t], design_.term_columns[t]); };

  if (n <= p) {
    throw std::invalid_argument("The model has " + std::to_string(p) + " parameters for " + std::to_string(n) +
                                " runs, so no degrees of freedom are left for the error; use a model "
                                "with fewer terms (main effects, or two-factor interactions only) or replicate runs.");
  }
  // One Householder QR of X = Q R, columns in model order (no pivoting). |R_ii| is the norm of
  // column i once made orthogonal to every column before it, so a term whose columns are not
  // independent of the terms before it (empty cells, aliasing) shows a vanishing R_ii in its block:
  // the first such term is the one named.
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(x);
  const Eigen::MatrixXd r = qr.matrixQR().topRows(p).triangularView<Eigen::Upper>();
  for (std::size_t t = 0; t < t_count; ++t) {
    for (Eigen::Index c = design_.term_start[t]; c < design_.term_start[t] + design_.term_columns[t]; ++c) {
      if (std::abs(r(c, c)) <= options_.rank_tolerance * x.col(c).norm()) {
        throw std::invalid_argument(
            "Term '" + names_[t] + "' cannot be estimated: its " + std::to_string(design_.term_columns[t]) +
            " columns are not independent of the terms before it in this data (empty cells or "
            "aliased factor combinations); drop the term or add runs in the missing cells.");
      }
    }
  }
  model_basis_ = qr.householderQ() * Eigen::MatrixXd::Identity(n, p);
  error_df_ = static_cast<double>(n - p);

  // Per term a df_t × p matrix W_t acting on c = Q'y with SS_t = ||W_t c||².
  Eigen::Index total_columns = 0;
  for (std::size_t t = 0; t < t_count; ++t) total_columns += design_.term_columns[t];
  term_bases_.setZero(total_columns, p);
  Eigen::MatrixXd r_inv;
  if (options_.type == SumOfSquares::kTypeIII) {
    r_inv = r.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(p, p));
  }
  Eigen::Index offset = 0;
  for (std::size_t t = 0; t < t_count; ++t) {
    const Eigen::Index start = design_.term_start[t], df = design_.term_columns[t];
    switch (options_.type) {
      case SumOfSquares::kTypeI:
        // Sequential: the term's own coordinates of Q'y.
        term_bases_.block(offset, start, df, df).setIdentity();
        break;
      case SumOfSquares::kTypeIII: {
        // Marginal: SS_t = b_t' V_tt^{-1} b_t with b = R^{-1} c, V = R^{-1} R^{-T}; with
        // G = rows t of R^{-1}, that is the squared norm of the projection of c on the row space
        // of G, i.e. ||Q_G' c||² for an orthonormal basis Q_G of G'.
        const Eigen::MatrixXd g = r_inv.middleRows(start, df);
        term_bases_.middleRows(offset, df) = ThinQ(g.transpose()).transpose();
        break;
      }
      case SumOfSquares::kTypeII: {
        // Hierarchical: orthogonalize X_t against the terms that do not contain it, then express
        // that basis (which lies in the span of Q) in Q's coordinates.
        std::vector<std::size_t> reference;
        for (std::size_t s = 0; s < t_count; ++s) {
          if (s != t && !ModelTerms::Contains(terms[s], terms[t])) reference.push_back(s);
        }
        Eigen::Index width = 1;
        for (std::size_t s : reference) width += design_.term_columns[s];
        Eigen::MatrixXd a(n, width);
        a.col(0) = x.col(0);
        Eigen::Index c = 1;
        for (std::size_t s : reference) {
          a.middleCols(c, design_.term_columns[s]) = block(s);
          c += design_.term_columns[s];
        }
        const Eigen::MatrixXd z = Orthogonalize(block(t), ThinQ(a));
        term_bases_.middleRows(offset, df) = ThinQ(z).transpose() * model_basis_;
        break;
      }
    }
    term_df_[static_cast<Eigen::Index>(t)] = static_cast<double>(df);
    offset += df;
  }
}

void AnovaModel::CheckResponse(const Eigen::Ref<const Eigen::MatrixXd>& y) const {
  if (y.rows() != Runs()) {
    throw std::invalid_argument("The response has " + std::to_string(y.rows()) +
                                " values but the design has " + std::to_string(Runs()) + " runs.");
  }
  for (Eigen::Index j = 0; j < y.cols(); ++j) {
    for (Eigen::Index i = 0; i < y.rows(); ++i) {
      if (!std::isfinite(y(i, j))) {
        throw std::invalid_argument("The response" +
                                    (y.cols() > 1 ? " in column " + std::to_string(j + 1) : std::string()) +
                                    " is " + (std::isnan(y(i, j)) ? "NaN" : "infinite") + " in row " +
                                    std::to_string(i + 1) +
                                    "; ANOVA needs a finite value for every run (drop the run or "
                                    "fill it in).");
      }
    }
  }
}

void AnovaModel::AnalyzeMany(const Eigen::Ref<const Eigen::MatrixXd>& y, AnovaBatch& batch,
                             bool p_values) const {
  CheckResponse(y);
  const Eigen::Index n = y.rows();
  const Eigen::Index r = y.cols();
  const auto t_count = static_cast<Eigen::Index>(names_.size());
  // Centre each response (two-pass mean) so that large constant leading digits (NIST SmLs07-09)
  // do not enter the squares; the intercept absorbs the shift, no sum of squares changes.
  batch.centred.resize(n, r);
  for (Eigen::Index j = 0; j < r; ++j) {
    const double m0 = y.col(j).mean();
    const double m1 = (y.col(j).array() - m0).mean();
    batch.centred.col(j) = y.col(j).array() - (m0 + m1);
  }
  batch.total_ss = batch.centred.colwise().squaredNorm();
  // c = Q'y, the model's coordinates; SS_t = ||W_t c||²; residuals y - Q c.
  batch.coefficients.resize(model_basis_.cols(), r);
  batch.coefficients.noalias() = model_basis_.transpose() * batch.centred;
  batch.projections.resize(term_bases_.rows(), r);
  batch.projections.noalias() = term_bases_ * batch.coefficients;
  batch.ss.resize(t_count, r);
  Eigen::Index offset = 0;
  for (Eigen::Index t = 0; t < t_count; ++t) {
    const auto df = static_cast<Eigen::Index>(term_df_[t]);
    batch.ss.row(t) = batch.projections.middleRows(offset, df).colwise().squaredNorm();
    offset += df;
  }
  batch.centred.noalias() -= model_basis_ * batch.coefficients;
  batch.error_ss = batch.centred.colwise().squaredNorm();
  batch.f.resize(t_count, r);
  for (Eigen::Index j = 0; j < r; ++j) {
    const double ms_error = batch.error_ss[j] / error_df_;
    for (Eigen::Index t = 0; t < t_count; ++t) batch.f(t, j) = batch.ss(t, j) / term_df_[t] / ms_error;
  }
  if (!p_values) return;
  batch.p.resize(t_count, r);
  for (Eigen::Index j = 0; j < r; ++j) {
    for (Eigen::Index t = 0; t < t_count; ++t) batch.p(t, j) = FUpperTail(batch.f(t, j), term_df_[t], error_df_);
  }
}

AnovaTable AnovaModel::Analyze(const Eigen::Ref<const Eigen::VectorXd>& y) const {
  AnovaBatch batch;
  AnalyzeMany(y, batch, true);
  AnovaTable table;
  for (std::size_t t = 0; t < names_.size(); ++t) {
    const auto i = static_cast<Eigen::Index>(t);
    AnovaRow row;
    row.name = names_[t];
    row.ss = batch.ss(i, 0);
    row.df = term_df_[i];
    row.ms = row.ss / row.df;
    row.f = batch.f(i, 0);
    row.p = batch.p(i, 0);
    table.sources.push_back(row);
  }
  table.error.name = "Error";
  table.error.ss = batch.error_ss[0];
  table.error.df = error_df_;
  table.error.ms = table.error.ss / error_df_;
  table.error.f = std::numeric_limits<double>::quiet_NaN();
  table.error.p = std::numeric_limits<double>::quiet_NaN();
  table.total.name = "Total";
  table.total.ss = batch.total_ss[0];
  table.total.df = static_cast<double>(Runs() - 1);
  table.total.ms = table.total.f = table.total.p = std::numeric_limits<double>::quiet_NaN();
  table.residuals = batch.centred.col(0);
  table.fitted = y - table.residuals;
  return table;
}

}  // namespace vodoe::estimation
