#include "estimation/linear_model/diagnostics.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include <boost/math/distributions/normal.hpp>

namespace vodoe::estimation {

namespace {

void CheckFinite(const Eigen::Ref<const Eigen::VectorXd>& v, const char* what) {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) {
      throw std::invalid_argument(std::string(what) + ": value " + std::to_string(i + 1) + " is not finite.");
    }
  }
}

// c[0] + c[1] x + c[2] x² + …
template <std::size_t N>
double Poly(const double (&c)[N], double x) {
  double r = 0.0;
  for (std::size_t i = N; i-- > 0;) r = r * x + c[i];
  return r;
}

}  // namespace

std::string PlottingPositionName(PlottingPosition position) {
  switch (position) {
    case PlottingPosition::kBlom: return "Blom (i-3/8)/(n+1/4)";
    case PlottingPosition::kHazen: return "Hazen (i-1/2)/n";
    case PlottingPosition::kWeibull: return "Weibull i/(n+1)";
  }
  return "unknown";
}

std::vector<NormalPlotPoint> NormalProbabilityPlot(const Eigen::Ref<const Eigen::VectorXd>& values,
                                                   PlottingPosition position) {
  const Eigen::Index n = values.size();
  if (n < 2) throw std::invalid_argument("A normal probability plot needs at least 2 values, got " + std::to_string(n) + ".");
  CheckFinite(values, "Normal probability plot");
  std::vector<Eigen::Index> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) { return values[a] < values[b]; });
  const boost::math::normal_distribution<double> normal;
  std::vector<NormalPlotPoint> points;
  const double dn = static_cast<double>(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const double i = static_cast<double>(k + 1);
    NormalPlotPoint p;
    p.row = order[static_cast<std::size_t>(k)];
    p.value = values[p.row];
    switch (position) {
      case PlottingPosition::kBlom: p.probability = (i - 0.375) / (dn + 0.25); break;
      case PlottingPosition::kHazen: p.probability = (i - 0.5) / dn; break;
      case PlottingPosition::kWeibull: p.probability = i / (dn + 1.0); break;
    }
    p.normal_quantile = boost::math::quantile(normal, p.probability);
    points.push_back(p);
  }
  return points;
}

NormalityTest ShapiroWilk(const Eigen::Ref<const Eigen::VectorXd>& values) {
  const Eigen::Index n = values.size();
  if (n < 3 || n > 5000) {
    throw std::invalid_argument("The Shapiro-Wilk test needs between 3 and 5000 values, got " + std::to_string(n) + ".");
  }
  CheckFinite(values, "Shapiro-Wilk test");
  std::vector<double> x(values.data(), values.data() + n);
  std::sort(x.begin(), x.end());
  if (x.back() - x.front() <= 0.0) {
    throw std::invalid_argument("The Shapiro-Wilk test is undefined when all " + std::to_string(n) + " values are equal.");
  }
  const boost::math::normal_distribution<double> normal;
  const double an = static_cast<double>(n);
  const Eigen::Index half = n / 2;
  // Coefficients a_i (Royston 1992, 1995): a polynomial correction of the two largest, the
  // others from the expected normal order statistics m_i = Φ^{-1}((i - 3/8)/(n + 1/4)).
  std::vector<double> a(static_cast<std::size_t>(half) + 1, 0.0);  // 1-based, positive
  if (n == 3) {
    a[1] = std::sqrt(0.5);
  } else {
    static const double c1[] = {0.0, 0.221157, -0.147981, -2.07119, 4.434685, -2.706056};
    static const double c2[] = {0.0, 0.042981, -0.293762, -1.752461, 5.682633, -3.582633};
    std::vector<double> m(static_cast<std::size_t>(half) + 1, 0.0);
    double summ2 = 0.0;
    for (Eigen::Index i = 1; i <= half; ++i) {
      m[i] = boost::math::quantile(normal, (static_cast<double>(i) - 0.375) / (an + 0.25));  // < 0
      summ2 += m[i] * m[i];
    }
    summ2 *= 2.0;
    const double ssumm2 = std::sqrt(summ2);
    const double rsn = 1.0 / std::sqrt(an);
    const double a1 = Poly(c1, rsn) - m[1] / ssumm2;
    Eigen::Index first;
    double fac;
    if (n > 5) {
      first = 3;
      const double a2 = -m[2] / ssumm2 + Poly(c2, rsn);
      fac = std::sqrt((summ2 - 2.0 * m[1] * m[1] - 2.0 * m[2] * m[2]) / (1.0 - 2.0 * a1 * a1 - 2.0 * a2 * a2));
      a[2] = a2;
    } else {
      first = 2;
      fac = std::sqrt((summ2 - 2.0 * m[1] * m[1]) / (1.0 - 2.0 * a1 * a1));
    }
    a[1] = a1;
    for (Eigen::Index i = first; i <= half; ++i) a[i] = -m[i] / fac;
  }
  // W = (Σ a_i (x_(n+1-i) - x_(i)))² / Σ (x - x̄)²
  double numerator = 0.0;
  for (Eigen::Index i = 1; i <= half; ++i) numerator += a[i] * (x[n - i] - x[i - 1]);
  const double mean = std::accumulate(x.begin(), x.end(), 0.0) / an;
  double ssq = 0.0;
  for (double v : x) ssq += (v - mean) * (v - mean);
  double w = numerator * numerator / ssq;
  w = std::min(w, 1.0);

  NormalityTest out;
  out.method = "Shapiro-Wilk (Royston 1995, AS R94)";
  out.statistic = w;
  out.n = n;
  if (n == 3) {
    // Exact distribution for n = 3: p = (6/π)(asin √W - asin √(3/4)).
    out.p = std::max(0.0, 6.0 / M_PI * (std::asin(std::sqrt(w)) - std::asin(std::sqrt(0.75))));
    return out;
  }
  // Normalizing transformations of Royston (1995): log(1 - W) ~ normal.
  static const double g[] = {-2.273, 0.459};
  static const double c3[] = {0.544, -0.39978, 0.025054, -6.714e-4};
  static const double c4[] = {1.3822, -0.77857, 0.062767, -0.0020322};
  static const double c5[] = {-1.5861, -0.31082, -0.083751, 0.0038915};
  static const double c6[] = {-0.4803, -0.082676, 0.0030302};
  double y = std::log(1.0 - w);
  double mu, sigma;
  if (n <= 11) {
    const double gamma = Poly(g, an);
    if (y >= gamma) {
      out.p = 1e-99;  // beyond the range of the approximation (as AS R94)
      return out;
    }
    y = -std::log(gamma - y);
    mu = Poly(c3, an);
    sigma = std::exp(Poly(c4, an));
  } else {
    const double ln = std::log(an);
    mu = Poly(c5, ln);
    sigma = std::exp(Poly(c6, ln));
  }
  out.p = boost::math::cdf(boost::math::complement(boost::math::normal_distribution<double>(mu, sigma), y));
  return out;
}

}  // namespace vodoe::estimation
