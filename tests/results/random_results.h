// Randomly filled campaign results for the store's round-trip tests, and an exact comparison:
// every double must come back with the same bits (NaN compares equal to NaN), every string,
// size and flag the same.
//
//   std::mt19937_64 rng(7);
//   doe::FlightResult f = RandomFlight(rng, 0, 3, /*order=*/3);
//   ExpectSameFlight(f, FlightResultFromJsonLine(FlightResultToJsonLine(f)));
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "doe/campaign_result.h"

namespace vodoe::results::testing {

// A finite double from random bits: every exponent, subnormals and -0 included, the cases where
// a decimal text form is most likely to lose a bit.
inline double AnyFinite(std::mt19937_64& rng) {
  for (;;) {
    const double v = std::bit_cast<double>(rng());
    if (std::isfinite(v)) return v;
  }
}

// Mostly ordinary magnitudes, sometimes random bits, NaN, ±inf or −0.
inline double AnyDouble(std::mt19937_64& rng) {
  switch (rng() % 16) {
    case 0: return std::numeric_limits<double>::quiet_NaN();
    case 1: return std::numeric_limits<double>::infinity();
    case 2: return -std::numeric_limits<double>::infinity();
    case 3: return -0.0;
    case 4: case 5: case 6: return AnyFinite(rng);
    default: return std::uniform_real_distribution<double>(-1.0, 1.0)(rng) * std::pow(10.0, double(rng() % 20) - 10.0);
  }
}

inline std::string AnyText(std::mt19937_64& rng) {
  static const char* const kWords[] = {"ok", "crashed", "rank deficient", "tab\there", "quote \"q\"", "ünïcode σ_B",
                                       "line\nbreak", "", "back\\slash"};
  return kWords[rng() % (sizeof kWords / sizeof kWords[0])];
}

inline Eigen::MatrixXd AnyMatrix(std::mt19937_64& rng, int rows, int cols) {
  Eigen::MatrixXd m(rows, cols);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) m(r, c) = AnyDouble(rng);
  return m;
}

inline std::vector<double> AnyVector(std::mt19937_64& rng, std::size_t n) {
  std::vector<double> v(n);
  for (double& x : v) x = AnyDouble(rng);
  return v;
}

inline estimation::NoiseTerms AnyTerms(std::mt19937_64& rng) {
  // b and f0 stay 0: neither the generator nor the fit has the bias-instability term, and the
  // HDF5 store keeps only N, K, T_B, Q_B, R.
  return {.n = AnyDouble(rng), .k = AnyDouble(rng), .t_b = AnyDouble(rng), .q_b = AnyDouble(rng), .r = AnyDouble(rng)};
}

// A flight with every field random; `order` = 0 makes a failed identification (empty model).
inline doe::FlightResult RandomFlight(std::mt19937_64& rng, int campaign, int run, int order) {
  doe::FlightResult f;
  f.campaign = campaign;
  f.run = run;
  f.design_point = static_cast<int>(rng() % 16);
  f.replicate = static_cast<int>(rng() % 3);
  f.status = AnyText(rng);
  f.duration = AnyDouble(rng);
  f.tracking_rms = AnyDouble(rng);
  f.vo_samples = static_cast<int>(rng() % 100000);
  for (doe::AxisNoiseResult& a : f.noise) {
    a.truth = AnyTerms(rng);
    a.truth_known = rng() % 2 == 0;
    a.fit = AnyTerms(rng);
    a.se.n = AnyDouble(rng);
    a.se.k = AnyDouble(rng);
    a.se.t_b = AnyDouble(rng);
    a.se.q_b = AnyDouble(rng);
    a.se.r = AnyDouble(rng);
    a.reduced_chi2 = AnyDouble(rng);
    const std::size_t taus = rng() % 20;  // ragged: each axis its own length, sometimes none
    a.tau = AnyVector(rng, taus);
    a.adev = AnyVector(rng, taus);
    a.ci_low = AnyVector(rng, taus);
    a.ci_high = AnyVector(rng, taus);
  }
  doe::IdentResult& id = f.ident;
  id.ok = order > 0;
  id.error = id.ok ? "" : AnyText(rng) + " failed";
  id.order = order;
  if (order > 0) {
    id.A = AnyMatrix(rng, order, order);
    id.B = AnyMatrix(rng, order, doe::kAxes);
    id.C = AnyMatrix(rng, doe::kAxes, order);
    id.K = AnyMatrix(rng, order, doe::kAxes);
    id.innovation_cov = AnyMatrix(rng, doe::kAxes, doe::kAxes);
    id.singular_values = AnyMatrix(rng, 2 * order + 1, 1).col(0);
    for (int i = 0; i < order; ++i) id.eig_A.emplace_back(AnyDouble(rng), AnyDouble(rng));
  }
  id.dsigma_B = AnyDouble(rng);
  for (int a = 0; a < doe::kAxes; ++a) {
    id.sigma_G_max[a] = AnyDouble(rng);
    id.predictor_abs_mean[a] = AnyDouble(rng);
    id.predictor_abs_std[a] = AnyDouble(rng);
    id.innovation_cov_ratio[a] = AnyDouble(rng);
    id.ljung_box_p[a] = AnyDouble(rng);
    id.input_correlation_p[a] = AnyDouble(rng);
  }
  id.noise_consistent = rng() % 2 == 0;
  id.e_max = AnyDouble(rng);
  // The state-space truth on some flights, and two identification variants: the primary (the
  // flight's own ident) and one of another order, without the singular values and complex
  // eigenvalues that only the primary keeps.
  doe::StateSpaceTruth& t = f.state_space_truth;
  t.present = rng() % 2 == 0;
  t.alone = t.present && rng() % 2 == 0;
  t.generator_input = t.present ? (rng() % 2 ? "vo_position" : "true_position") : "vo_position";
  if (t.present) {
    t.tav = AnyFinite(rng);
    t.A = AnyMatrix(rng, 3, 3);
    t.B = AnyMatrix(rng, 3, 3);
    t.C = AnyMatrix(rng, 3, 3);
    t.K = AnyMatrix(rng, 3, 3);
    t.innovation_cov = AnyMatrix(rng, 3, 3);
    t.K_min_phase = AnyMatrix(rng, 3, 3);
    t.innovation_cov_min_phase = AnyMatrix(rng, 3, 3);
  }
  for (int k = 0; k < 2; ++k) {
    doe::IdentVariant v;
    v.method = k == 0 ? "po-moesp" : "moesp";
    v.input = k == 0 ? "vo_position" : "true_position";
    if (k == 0) {
      v.ident = id;
    } else {
      const int n = static_cast<int>(rng() % 4);
      v.ident.ok = n > 0;
      v.ident.order = n;
      v.ident.error = v.ident.ok ? "" : "variant failed";
      if (n > 0) {
        v.ident.A = AnyMatrix(rng, n, n);
        v.ident.B = AnyMatrix(rng, n, doe::kAxes);
        v.ident.C = AnyMatrix(rng, doe::kAxes, n);
        v.ident.K = AnyMatrix(rng, n, doe::kAxes);
        v.ident.innovation_cov = AnyMatrix(rng, doe::kAxes, doe::kAxes);
      }
      v.ident.dsigma_B = AnyDouble(rng);
      v.ident.e_max = AnyDouble(rng);
      for (int a = 0; a < doe::kAxes; ++a) {
        v.ident.sigma_G_max[a] = AnyDouble(rng);
        v.ident.predictor_abs_mean[a] = AnyDouble(rng);
        v.ident.predictor_abs_std[a] = AnyDouble(rng);
        v.ident.innovation_cov_ratio[a] = AnyDouble(rng);
        v.ident.ljung_box_p[a] = AnyDouble(rng);
        v.ident.input_correlation_p[a] = AnyDouble(rng);
      }
      v.ident.noise_consistent = rng() % 2 == 0;
    }
    v.truth_known = t.alone && v.ident.ok;
    if (v.truth_known) {
      for (int i = 0; i < v.ident.order; ++i) v.eig_abs.push_back(AnyFinite(rng));
      for (int i = 0; i < 3; ++i) v.eig_abs_true.push_back(AnyFinite(rng));
    }
    v.rel_h2_error = AnyDouble(rng);
    v.rel_h2_noise_error = AnyDouble(rng);
    v.rel_h2_noise_error_generator = AnyDouble(rng);
    v.rel_freq_error = AnyDouble(rng);
    v.dsigma_B_true = AnyDouble(rng);
    v.e_max_true = AnyDouble(rng);
    for (int a = 0; a < doe::kAxes; ++a) v.sigma_G_max_true[a] = AnyDouble(rng);
    f.ident_variants.push_back(std::move(v));
  }
  return f;
}

// Same bits, except that any NaN equals any NaN.
inline bool SameDouble(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

#define VODOE_EXPECT_SAME_DOUBLE(a, b, what) \
  EXPECT_TRUE(SameDouble((a), (b))) << (what) << ": " << (a) << " vs " << (b)

inline void ExpectSameVector(const std::vector<double>& a, const std::vector<double>& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i) VODOE_EXPECT_SAME_DOUBLE(a[i], b[i], what + "[" + std::to_string(i) + "]");
}

inline void ExpectSameMatrix(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const std::string& what) {
  ASSERT_EQ(a.rows(), b.rows()) << what;
  ASSERT_EQ(a.cols(), b.cols()) << what;
  for (Eigen::Index r = 0; r < a.rows(); ++r)
    for (Eigen::Index c = 0; c < a.cols(); ++c) VODOE_EXPECT_SAME_DOUBLE(a(r, c), b(r, c), what);
}

inline void ExpectSameTerms(const estimation::NoiseTerms& a, const estimation::NoiseTerms& b, const std::string& w) {
  VODOE_EXPECT_SAME_DOUBLE(a.n, b.n, w + ".n");
  VODOE_EXPECT_SAME_DOUBLE(a.k, b.k, w + ".k");
  VODOE_EXPECT_SAME_DOUBLE(a.t_b, b.t_b, w + ".t_b");
  VODOE_EXPECT_SAME_DOUBLE(a.q_b, b.q_b, w + ".q_b");
  VODOE_EXPECT_SAME_DOUBLE(a.r, b.r, w + ".r");
  VODOE_EXPECT_SAME_DOUBLE(a.b, b.b, w + ".b");
  VODOE_EXPECT_SAME_DOUBLE(a.f0, b.f0, w + ".f0");
}

inline void ExpectSameFlight(const doe::FlightResult& a, const doe::FlightResult& b) {
  const std::string w = "flight (" + std::to_string(a.campaign) + ", " + std::to_string(a.run) + ")";
  EXPECT_EQ(a.campaign, b.campaign);
  EXPECT_EQ(a.run, b.run);
  EXPECT_EQ(a.design_point, b.design_point) << w;
  EXPECT_EQ(a.replicate, b.replicate) << w;
  EXPECT_EQ(a.status, b.status) << w;
  VODOE_EXPECT_SAME_DOUBLE(a.duration, b.duration, w + " duration");
  VODOE_EXPECT_SAME_DOUBLE(a.tracking_rms, b.tracking_rms, w + " tracking_rms");
  EXPECT_EQ(a.vo_samples, b.vo_samples) << w;
  for (int axis = 0; axis < doe::kAxes; ++axis) {
    const std::string x = w + " axis " + doe::kAxisNames[axis];
    const doe::AxisNoiseResult &p = a.noise[axis], &q = b.noise[axis];
    ExpectSameTerms(p.truth, q.truth, x + " truth");
    EXPECT_EQ(p.truth_known, q.truth_known) << x;
    ExpectSameTerms(p.fit, q.fit, x + " fit");
    VODOE_EXPECT_SAME_DOUBLE(p.se.n, q.se.n, x + " se.n");
    VODOE_EXPECT_SAME_DOUBLE(p.se.k, q.se.k, x + " se.k");
    VODOE_EXPECT_SAME_DOUBLE(p.se.t_b, q.se.t_b, x + " se.t_b");
    VODOE_EXPECT_SAME_DOUBLE(p.se.q_b, q.se.q_b, x + " se.q_b");
    VODOE_EXPECT_SAME_DOUBLE(p.se.r, q.se.r, x + " se.r");
    VODOE_EXPECT_SAME_DOUBLE(p.reduced_chi2, q.reduced_chi2, x + " reduced_chi2");
    ExpectSameVector(p.tau, q.tau, x + " tau");
    ExpectSameVector(p.adev, q.adev, x + " adev");
    ExpectSameVector(p.ci_low, q.ci_low, x + " ci_low");
    ExpectSameVector(p.ci_high, q.ci_high, x + " ci_high");
  }
  const doe::IdentResult &p = a.ident, &q = b.ident;
  EXPECT_EQ(p.ok, q.ok) << w;
  EXPECT_EQ(p.error, q.error) << w;
  EXPECT_EQ(p.order, q.order) << w;
  ExpectSameMatrix(p.A, q.A, w + " A");
  ExpectSameMatrix(p.B, q.B, w + " B");
  ExpectSameMatrix(p.C, q.C, w + " C");
  ExpectSameMatrix(p.K, q.K, w + " K");
  ExpectSameMatrix(p.innovation_cov, q.innovation_cov, w + " innovation_cov");
  ExpectSameMatrix(p.singular_values, q.singular_values, w + " singular_values");
  ASSERT_EQ(p.eig_A.size(), q.eig_A.size()) << w;
  for (std::size_t i = 0; i < p.eig_A.size(); ++i) {
    VODOE_EXPECT_SAME_DOUBLE(p.eig_A[i].real(), q.eig_A[i].real(), w + " eig_A re");
    VODOE_EXPECT_SAME_DOUBLE(p.eig_A[i].imag(), q.eig_A[i].imag(), w + " eig_A im");
  }
  VODOE_EXPECT_SAME_DOUBLE(p.dsigma_B, q.dsigma_B, w + " dsigma_B");
  VODOE_EXPECT_SAME_DOUBLE(p.e_max, q.e_max, w + " e_max");
  for (int i = 0; i < doe::kAxes; ++i) {
    VODOE_EXPECT_SAME_DOUBLE(p.sigma_G_max[i], q.sigma_G_max[i], w + " sigma_G_max");
    VODOE_EXPECT_SAME_DOUBLE(p.predictor_abs_mean[i], q.predictor_abs_mean[i], w + " predictor_abs_mean");
    VODOE_EXPECT_SAME_DOUBLE(p.predictor_abs_std[i], q.predictor_abs_std[i], w + " predictor_abs_std");
    VODOE_EXPECT_SAME_DOUBLE(p.innovation_cov_ratio[i], q.innovation_cov_ratio[i], w + " innovation_cov_ratio");
    VODOE_EXPECT_SAME_DOUBLE(p.ljung_box_p[i], q.ljung_box_p[i], w + " ljung_box_p");
    VODOE_EXPECT_SAME_DOUBLE(p.input_correlation_p[i], q.input_correlation_p[i], w + " input_correlation_p");
  }
  EXPECT_EQ(p.noise_consistent, q.noise_consistent) << w;
  const doe::StateSpaceTruth &s = a.state_space_truth, &t = b.state_space_truth;
  EXPECT_EQ(s.present, t.present) << w;
  EXPECT_EQ(s.alone, t.alone) << w;
  EXPECT_EQ(s.generator_input, t.generator_input) << w;
  if (s.present) {
    VODOE_EXPECT_SAME_DOUBLE(s.tav, t.tav, w + " tav");
  }
  ExpectSameMatrix(s.A, t.A, w + " truth A");
  ExpectSameMatrix(s.B, t.B, w + " truth B");
  ExpectSameMatrix(s.C, t.C, w + " truth C");
  ExpectSameMatrix(s.K, t.K, w + " truth K");
  ExpectSameMatrix(s.innovation_cov, t.innovation_cov, w + " truth innovation_cov");
  ExpectSameMatrix(s.K_min_phase, t.K_min_phase, w + " truth K_min_phase");
  ExpectSameMatrix(s.innovation_cov_min_phase, t.innovation_cov_min_phase, w + " truth innovation_cov_min_phase");
  ASSERT_EQ(a.ident_variants.size(), b.ident_variants.size()) << w;
  for (std::size_t k = 0; k < a.ident_variants.size(); ++k) {
    const doe::IdentVariant &u = a.ident_variants[k], &v = b.ident_variants[k];
    const std::string x = w + " variant " + std::to_string(k);
    EXPECT_EQ(u.method, v.method) << x;
    EXPECT_EQ(u.input, v.input) << x;
    EXPECT_EQ(u.ident.ok, v.ident.ok) << x;
    EXPECT_EQ(u.ident.error, v.ident.error) << x;
    EXPECT_EQ(u.ident.order, v.ident.order) << x;
    ExpectSameMatrix(u.ident.A, v.ident.A, x + " A");
    ExpectSameMatrix(u.ident.B, v.ident.B, x + " B");
    ExpectSameMatrix(u.ident.C, v.ident.C, x + " C");
    ExpectSameMatrix(u.ident.K, v.ident.K, x + " K");
    ExpectSameMatrix(u.ident.innovation_cov, v.ident.innovation_cov, x + " innovation_cov");
    VODOE_EXPECT_SAME_DOUBLE(u.ident.dsigma_B, v.ident.dsigma_B, x + " dsigma_B");
    VODOE_EXPECT_SAME_DOUBLE(u.ident.e_max, v.ident.e_max, x + " e_max");
    for (int i = 0; i < doe::kAxes; ++i) {
      VODOE_EXPECT_SAME_DOUBLE(u.ident.sigma_G_max[i], v.ident.sigma_G_max[i], x + " sigma_G_max");
      VODOE_EXPECT_SAME_DOUBLE(u.ident.predictor_abs_mean[i], v.ident.predictor_abs_mean[i], x + " predictor_abs_mean");
      VODOE_EXPECT_SAME_DOUBLE(u.sigma_G_max_true[i], v.sigma_G_max_true[i], x + " sigma_G_max_true");
      VODOE_EXPECT_SAME_DOUBLE(u.ident.innovation_cov_ratio[i], v.ident.innovation_cov_ratio[i], x + " ratio");
      VODOE_EXPECT_SAME_DOUBLE(u.ident.ljung_box_p[i], v.ident.ljung_box_p[i], x + " ljung_box_p");
      VODOE_EXPECT_SAME_DOUBLE(u.ident.input_correlation_p[i], v.ident.input_correlation_p[i], x + " input_correlation_p");
    }
    EXPECT_EQ(u.ident.noise_consistent, v.ident.noise_consistent) << x;
    VODOE_EXPECT_SAME_DOUBLE(u.rel_h2_noise_error_generator, v.rel_h2_noise_error_generator, x + " rel_h2_noise_error_generator");
    EXPECT_EQ(u.truth_known, v.truth_known) << x;
    ExpectSameVector(u.eig_abs, v.eig_abs, x + " eig_abs");
    ExpectSameVector(u.eig_abs_true, v.eig_abs_true, x + " eig_abs_true");
    VODOE_EXPECT_SAME_DOUBLE(u.rel_h2_error, v.rel_h2_error, x + " rel_h2_error");
    VODOE_EXPECT_SAME_DOUBLE(u.rel_h2_noise_error, v.rel_h2_noise_error, x + " rel_h2_noise_error");
    VODOE_EXPECT_SAME_DOUBLE(u.rel_freq_error, v.rel_freq_error, x + " rel_freq_error");
    VODOE_EXPECT_SAME_DOUBLE(u.dsigma_B_true, v.dsigma_B_true, x + " dsigma_B_true");
    VODOE_EXPECT_SAME_DOUBLE(u.e_max_true, v.e_max_true, x + " e_max_true");
  }
}

// Results of `campaigns` campaigns over the runs of `design`, every field random; `stacked`
// = false gives flights models of different orders (the per-flight HDF5 layout).
inline doe::CampaignResults RandomResults(std::mt19937_64& rng, const doe::Design& design, int campaigns, bool stacked) {
  doe::CampaignResults r;
  r.scenario_name = "thesis σ";
  r.scenario_text = "seed: 7\nfactors: []\n# ü\n";
  r.seed = 18446744073709551557ULL;
  r.design = design;
  r.campaigns = campaigns;
  r.noise_model = estimation::NoiseModelKind::kNKGMR;
  r.anova_model = "2way";
  r.vodoe_version = "0.1.0";
  for (int c = 0; c < campaigns; ++c) {
    for (const doe::DesignRun& run : design.runs) {
      // Every fifth identification fails (no model); the rest have order 3, or 1 … 5.
      const int order = rng() % 5 == 0 ? 0 : (stacked ? 3 : 1 + static_cast<int>(rng() % 5));
      doe::FlightResult f = RandomFlight(rng, c, run.run, order);
      f.design_point = run.design_point;
      f.replicate = run.replicate;
      r.flights.push_back(std::move(f));
    }
  }
  const std::vector<std::string> responses = {"N_x", "K_y", "Q_B_z", "dsigma_B", "e_max"};
  const std::vector<std::string> sources = {"height", "tav", "height*tav"};
  for (int c = 0; c < campaigns; ++c) {
    doe::CampaignAnova a;
    a.campaign = c;
    for (const std::string& name : responses) {
      doe::ResponseAnova ra;
      ra.response = name;
      ra.ok = rng() % 4 != 0;
      if (ra.ok) {
        for (const std::string& s : sources) {
          ra.sources.push_back({.name = s, .ss = AnyDouble(rng), .df = 1.0, .ms = AnyDouble(rng), .f = AnyDouble(rng),
                                .p = AnyDouble(rng)});
        }
        ra.residual = {.name = "Error", .ss = AnyDouble(rng), .df = AnyDouble(rng), .ms = AnyDouble(rng)};
      }
      // The store keeps the total's ss and df (ms, F, p are NaN, as estimation::AnovaModel gives them).
      ra.total = {.name = "Total", .ss = AnyDouble(rng), .df = AnyDouble(rng), .ms = std::nan(""), .f = std::nan(""), .p = std::nan("")};
      ra.lambda = AnyDouble(rng);
      if (!ra.ok) {
        ra.error = "the response " + name + " is missing in run 3";
      }
      a.responses.push_back(std::move(ra));
    }
    r.anova.push_back(std::move(a));
  }
  r.anova_transform = "log";
  if (!r.anova.empty()) r.anova_transforms = {{.transform = "none", .anova = r.anova}, {.transform = "log", .anova = r.anova}};
  return r;
}

inline void ExpectSameRow(const estimation::AnovaRow& a, const estimation::AnovaRow& b, const std::string& w) {
  EXPECT_EQ(a.name, b.name) << w;
  VODOE_EXPECT_SAME_DOUBLE(a.ss, b.ss, w + " ss");
  VODOE_EXPECT_SAME_DOUBLE(a.df, b.df, w + " df");
  VODOE_EXPECT_SAME_DOUBLE(a.ms, b.ms, w + " ms");
  VODOE_EXPECT_SAME_DOUBLE(a.f, b.f, w + " f");
  VODOE_EXPECT_SAME_DOUBLE(a.p, b.p, w + " p");
}

inline void ExpectSameDesign(const doe::Design& a, const doe::Design& b) {
  ASSERT_EQ(a.factors.size(), b.factors.size());
  for (std::size_t i = 0; i < a.factors.size(); ++i) {
    EXPECT_EQ(a.factors[i].name, b.factors[i].name);
    EXPECT_EQ(a.factors[i].unit, b.factors[i].unit);
    EXPECT_EQ(a.factors[i].kind, b.factors[i].kind);
    EXPECT_EQ(a.factors[i].labels, b.factors[i].labels);
    ExpectSameVector(a.factors[i].values, b.factors[i].values, "factor " + a.factors[i].name + " values");
  }
  EXPECT_EQ(a.design_points, b.design_points);
  EXPECT_EQ(a.block_words, b.block_words);
  ASSERT_EQ(a.runs.size(), b.runs.size());
  for (std::size_t i = 0; i < a.runs.size(); ++i) {
    const doe::DesignRun &p = a.runs[i], &q = b.runs[i];
    EXPECT_EQ(p.run, q.run);
    EXPECT_EQ(p.std_order, q.std_order);
    EXPECT_EQ(p.order, q.order);
    EXPECT_EQ(p.block, q.block);
    EXPECT_EQ(p.design_point, q.design_point);
    EXPECT_EQ(p.replicate, q.replicate);
    EXPECT_EQ(p.center, q.center);
    ASSERT_EQ(p.levels.size(), q.levels.size());
    for (std::size_t j = 0; j < p.levels.size(); ++j) {
      EXPECT_EQ(p.levels[j].level_index, q.levels[j].level_index);
      VODOE_EXPECT_SAME_DOUBLE(p.levels[j].value, q.levels[j].value, "run level value");
      EXPECT_EQ(p.levels[j].label, q.levels[j].label);
    }
  }
  ASSERT_EQ(a.fraction.has_value(), b.fraction.has_value());
  if (a.fraction) {
    const doe::FractionStructure &p = *a.fraction, &q = *b.fraction;
    EXPECT_EQ(p.k, q.k);
    EXPECT_EQ(p.p, q.p);
    ASSERT_EQ(p.generators.size(), q.generators.size());
    for (std::size_t i = 0; i < p.generators.size(); ++i) {
      EXPECT_EQ(p.generators[i].factor, q.generators[i].factor);
      EXPECT_EQ(p.generators[i].base, q.generators[i].base);
      EXPECT_EQ(p.generators[i].sign, q.generators[i].sign);
    }
    EXPECT_EQ(p.generator_text, q.generator_text);
    EXPECT_EQ(p.defining_relation, q.defining_relation);
    EXPECT_EQ(p.resolution, q.resolution);
    EXPECT_EQ(p.wordlength_pattern, q.wordlength_pattern);
    EXPECT_EQ(p.aliases, q.aliases);
  }
}

inline void ExpectSameAnova(const std::vector<doe::CampaignAnova>& aa, const std::vector<doe::CampaignAnova>& bb) {
  ASSERT_EQ(aa.size(), bb.size());
  for (std::size_t c = 0; c < aa.size(); ++c) {
    EXPECT_EQ(aa[c].campaign, bb[c].campaign);
    ASSERT_EQ(aa[c].responses.size(), bb[c].responses.size());
    for (std::size_t j = 0; j < aa[c].responses.size(); ++j) {
      const doe::ResponseAnova &p = aa[c].responses[j], &q = bb[c].responses[j];
      const std::string w = "campaign " + std::to_string(c) + " " + p.response;
      EXPECT_EQ(p.response, q.response);
      EXPECT_EQ(p.ok, q.ok) << w;
      EXPECT_EQ(p.error, q.error) << w;
      ASSERT_EQ(p.sources.size(), q.sources.size()) << w;
      for (std::size_t k = 0; k < p.sources.size(); ++k) ExpectSameRow(p.sources[k], q.sources[k], w);
      ExpectSameRow(p.residual, q.residual, w + " residual");
      ExpectSameRow(p.total, q.total, w + " total");
      VODOE_EXPECT_SAME_DOUBLE(p.lambda, q.lambda, w + " lambda");
    }
  }
}

inline void ExpectSameResults(const doe::CampaignResults& a, const doe::CampaignResults& b) {
  EXPECT_EQ(a.scenario_name, b.scenario_name);
  EXPECT_EQ(a.scenario_text, b.scenario_text);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.campaigns, b.campaigns);
  EXPECT_EQ(a.noise_model, b.noise_model);
  EXPECT_EQ(a.anova_model, b.anova_model);
  EXPECT_EQ(a.shard_index, b.shard_index);
  EXPECT_EQ(a.shard_count, b.shard_count);
  EXPECT_EQ(a.vodoe_version, b.vodoe_version);
  ExpectSameDesign(a.design, b.design);
  ASSERT_EQ(a.flights.size(), b.flights.size());
  for (std::size_t i = 0; i < a.flights.size(); ++i) ExpectSameFlight(a.flights[i], b.flights[i]);
  ExpectSameAnova(a.anova, b.anova);
  EXPECT_EQ(a.anova_transform, b.anova_transform);
  ASSERT_EQ(a.anova_transforms.size(), b.anova_transforms.size());
  for (std::size_t t = 0; t < a.anova_transforms.size(); ++t) {
    EXPECT_EQ(a.anova_transforms[t].transform, b.anova_transforms[t].transform);
    ExpectSameAnova(a.anova_transforms[t].anova, b.anova_transforms[t].anova);
  }
}

}  // namespace vodoe::results::testing
