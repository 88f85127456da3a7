// Residual diagnostics of a fitted linear model: normal-probability-plot points with a named
// plotting position, and the Shapiro–Wilk normality test with its p-value (Royston 1995,
// Applied Statistics algorithm AS R94 — the algorithm of R's shapiro.test).
//
//   std::vector<NormalPlotPoint> pts = NormalProbabilityPlot(table.residuals);   // Blom
//   NormalityTest sw = ShapiroWilk(table.residuals);  // sw.statistic = W, sw.p
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace vodoe::estimation {

// Plotting positions p_i of the i-th smallest of n values (i = 1..n).
enum class PlottingPosition {
  kBlom,     // (i - 3/8) / (n + 1/4): nearly unbiased normal order statistics (R's qqnorm, n <= 10)
  kHazen,    // (i - 1/2) / n: MATLAB normplot, R's qqnorm for n > 10
  kWeibull,  // i / (n + 1)
};

// The name of a plotting position, e.g. "Blom (i-3/8)/(n+1/4)".
std::string PlottingPositionName(PlottingPosition position);

struct NormalPlotPoint {
  double value = 0.0;        // the i-th smallest value
  double probability = 0.0;  // its plotting position p_i
  double normal_quantile = 0.0;  // Φ^{-1}(p_i), the abscissa of a normal probability plot
  Eigen::Index row = 0;      // where the value stands in the input (0-based)
};

// Points sorted by value. Throws std::invalid_argument on fewer than 2 values or a non-finite one.
std::vector<NormalPlotPoint> NormalProbabilityPlot(const Eigen::Ref<const Eigen::VectorXd>& values,
                                                   PlottingPosition position = PlottingPosition::kBlom);

struct NormalityTest {
  std::string method;
  double statistic = 0.0;  // W
  double p = 1.0;          // P(W <= observed) under normality (small p: not normal)
  Eigen::Index n = 0;
};

// Shapiro–Wilk W and its p-value by Royston's (1995) approximations, for 3 <= n <= 5000.
// Throws std::invalid_argument outside that range, on a non-finite value, or when all values are
// equal (W is undefined).
NormalityTest ShapiroWilk(const Eigen::Ref<const Eigen::VectorXd>& values);

}  // namespace vodoe::estimation
