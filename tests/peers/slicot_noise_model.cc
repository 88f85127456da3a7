// Peer program: SLICOT's MOESP with the noise model — IB01AD (METH = 'M', ALG = 'C', JOBD = 'M',
// BATCH = 'O') then IB01BD (METH = 'M', JOB = 'A', JOBCK = 'K') — on named columns of a CSV flight
// file (as `vodoe simulate --out F.csv` writes it); prints A, B, C, D, the covariances Q, Ry, S
// and the Kalman gain K of IB01BD, and the innovation covariance
//   Σe = C P Cᵀ + Ry,
// P the stabilising solution of the filter Riccati equation with SLICOT's Q, Ry, S,
//   P = A P Aᵀ + Q − (A P Cᵀ + S)(C P Cᵀ + Ry)⁻¹(A P Cᵀ + S)ᵀ,
// computed here by iterating that Riccati difference equation from P = 0 until it stops
// changing (SLICOT returns K but neither P nor Σe). The gain of the converged P,
// (A P Cᵀ + S) Σe⁻¹, is printed beside SLICOT's K as a check that both solved the same equation.
//
// NSMPL (IB01BD's sample count that divides the residual products into covariances) is the number
// of columns of the block-Hankel matrices, nsmp − 2·nobr + 1: IB01AD's R is not normalised
// (RᵀR = HᵀH summed over those columns), so this gives covariances per sample.
//
// Beside it, for comparison with a prediction-error Σe: the sample covariance (divisor N) of the
// one-step residuals ε(t) = y − C x̂ of SLICOT's Kalman predictor x̂(t+1) = A x̂ + B u + K ε with
// A, C, K of IB01BD and, as the thesis' models have no feedthrough, B of IB01CD (JOBX0 = 'X',
// COMUSE = 'C', JOB = 'B': B and x(0) with D = 0, given A, C) over the data, x̂(0) fitted by least
// squares (ε is affine in x̂(0)): `residual_cov`. IB01BD's Σe comes from the residuals of the
// least-squares problem of its state sequence; the predictor's residual covariance is what the
// SLICOT model achieves as a one-step predictor on the same data. (IB01BD's own B, D — D free —
// are printed as B, D; the predictor uses B_d0, D = 0.)
//
// Build and run: see tests/fixtures/ident_noise/README.md. Standalone (no vodoe code).
//   slicot_noise_model DATA.csv INPUT_COLUMNS OUTPUT_COLUMNS NOBR N [REPLICATE] > OUT.txt
//   e.g. slicot_noise_model run1.csv vo_x,vo_y,vo_z err_x,err_y,err_z 10 3
// REPLICATE (1-based, column `replicate`) selects the rows of one replicate; 0 or absent = all.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "slicot_api.h"

extern "C" {
void dgesv_(const int* n, const int* nrhs, double* a, const int* lda, int* ipiv, double* b, const int* ldb, int* info);
void dgeev_(const char* jobvl, const char* jobvr, const int* n, double* a, const int* lda, double* wr, double* wi,
            double* vl, const int* ldvl, double* vr, const int* ldvr, double* work, const int* lwork, int* info,
            std::size_t, std::size_t);
}

namespace {

// Column-major dense matrix.
struct Mat {
  int r = 0, c = 0;
  std::vector<double> v;
  Mat(int rows, int cols) : r(rows), c(cols), v(static_cast<std::size_t>(rows) * cols, 0.0) {}
  double& operator()(int i, int j) { return v[i + static_cast<std::size_t>(j) * r]; }
  double operator()(int i, int j) const { return v[i + static_cast<std::size_t>(j) * r]; }
};

Mat Mul(const Mat& a, const Mat& b) {
  Mat out(a.r, b.c);
  for (int j = 0; j < b.c; ++j)
    for (int p = 0; p < a.c; ++p)
      for (int i = 0; i < a.r; ++i) out(i, j) += a(i, p) * b(p, j);
  return out;
}

Mat T(const Mat& a) {
  Mat out(a.c, a.r);
  for (int i = 0; i < a.r; ++i)
    for (int j = 0; j < a.c; ++j) out(j, i) = a(i, j);
  return out;
}

Mat Add(const Mat& a, const Mat& b, double sb = 1.0) {
  Mat out = a;
  for (std::size_t i = 0; i < out.v.size(); ++i) out.v[i] += sb * b.v[i];
  return out;
}

// X = B A⁻¹ for square A (solves Aᵀ Xᵀ = Bᵀ by LAPACK DGESV).
Mat RightDivide(const Mat& b, const Mat& a) {
  Mat at = T(a), x = T(b);
  const int n = a.r, nrhs = b.r;
  std::vector<int> ipiv(n);
  int info = 0;
  dgesv_(&n, &nrhs, at.v.data(), &n, ipiv.data(), x.v.data(), &n, &info);
  if (info != 0) throw std::runtime_error("DGESV info " + std::to_string(info));
  return T(x);
}

double SpectralRadius(const Mat& a) {
  const int n = a.r, one = 1;
  Mat copy = a;
  std::vector<double> wr(n), wi(n), work(10 * n + 100);
  const int lwork = static_cast<int>(work.size());
  int info = 0;
  dgeev_("N", "N", &n, copy.v.data(), &n, wr.data(), wi.data(), nullptr, &one, nullptr, &one, work.data(), &lwork,
         &info, 1, 1);
  double rho = 0.0;
  for (int i = 0; i < n; ++i) rho = std::max(rho, std::hypot(wr[i], wi[i]));
  return rho;
}

void Print(const char* name, const Mat& m) {
  for (int i = 0; i < m.r; ++i)
    for (int j = 0; j < m.c; ++j) std::printf("%s %d %d %.17g\n", name, i, j, m(i, j));
}

std::vector<std::string> Split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string field;
  while (std::getline(ss, field, ',')) out.push_back(field);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 6 && argc != 7) {
    std::cerr << "usage: slicot_noise_model DATA.csv INPUT_COLUMNS OUTPUT_COLUMNS NOBR N [REPLICATE]\n";
    return 2;
  }
  const std::vector<std::string> in_names = Split(argv[2]), out_names = Split(argv[3]);
  const int nobr = std::stoi(argv[4]), n = std::stoi(argv[5]);
  const int replicate = argc == 7 ? std::stoi(argv[6]) : 0;
  const int m = static_cast<int>(in_names.size()), l = static_cast<int>(out_names.size());
  std::ifstream in(argv[1]);
  if (!in) {
    std::cerr << "cannot open " << argv[1] << "\n";
    return 1;
  }
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = Split(line);
  auto column = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) {
      std::cerr << argv[1] << ": no column '" << name << "'\n";
      std::exit(1);
    }
    return static_cast<int>(it - header.begin());
  };
  std::vector<int> cols;
  for (const auto& s : in_names) cols.push_back(column(s));
  for (const auto& s : out_names) cols.push_back(column(s));
  const int rep_col = replicate > 0 ? column("replicate") : -1;
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> f = Split(line);
    if (f.size() != header.size()) {
      std::cerr << "bad row\n";
      return 1;
    }
    if (rep_col >= 0 && std::stoi(f[rep_col]) != replicate) continue;
    std::vector<double> row;
    for (int c : cols) row.push_back(std::stod(f[c]));
    rows.push_back(row);
  }
  const int nsmp = static_cast<int>(rows.size());
  std::vector<double> u(static_cast<std::size_t>(nsmp) * m), y(static_cast<std::size_t>(nsmp) * l);
  for (int t = 0; t < nsmp; ++t) {
    for (int j = 0; j < m; ++j) u[t + static_cast<std::size_t>(j) * nsmp] = rows[t][j];
    for (int j = 0; j < l; ++j) y[t + static_cast<std::size_t>(j) * nsmp] = rows[t][m + j];
  }
  const int nr = 2 * (m + l) * nobr;
  const int ldr = std::max(nr, 3 * m * nobr);
  std::vector<double> r(static_cast<std::size_t>(ldr) * nr), sv(static_cast<std::size_t>(l) * nobr);
  const int ldwork = nsmp * nr + 20 * nr * nr + 100000;
  std::vector<double> dwork(static_cast<std::size_t>(ldwork));
  std::vector<int> iwork(static_cast<std::size_t>(std::max(3, (m + l) * nobr) + 100000));
  int n_est = 0, iwarn_a = 0, info = 0;
  const double rcond = 0.0, tol = -1.0;  // tol < 0: largest logarithmic gap (the order estimate only)
  ib01ad_("M", "C", "M", "O", "N", "N", &nobr, &m, &l, &nsmp, u.data(), &nsmp, y.data(), &nsmp, &n_est, r.data(),
          &ldr, sv.data(), &rcond, &tol, iwork.data(), dwork.data(), &ldwork, &iwarn_a, &info, 1, 1, 1, 1, 1, 1);
  if (info != 0) {
    std::cerr << "IB01AD info " << info << "\n";
    return 1;
  }
  const int nsmpl = nsmp - 2 * nobr + 1;
  Mat a(n, n), c(l, n), b(n, m), d(l, m), q(n, n), ry(l, l), s(n, l), k(n, l);
  const double tol2 = 0.0;
  std::vector<int> bwork(static_cast<std::size_t>(2 * n + 10));
  int iwarn_b = 0;
  ib01bd_("M", "A", "K", &nobr, &n, &m, &l, &nsmpl, r.data(), &ldr, a.v.data(), &n, c.v.data(), &l, b.v.data(), &n,
          d.v.data(), &l, q.v.data(), &n, ry.v.data(), &l, s.v.data(), &n, k.v.data(), &n, &tol2, iwork.data(),
          dwork.data(), &ldwork, bwork.data(), &iwarn_b, &info, 1, 1, 1);
  if (info != 0) {
    std::cerr << "IB01BD info " << info << "\n";
    return 1;
  }
  // The filter Riccati difference equation from P = 0 to its fixed point.
  Mat p(n, n);
  int iterations = 0;
  double change = 0.0;
  const Mat at = T(a), ct = T(c);
  for (iterations = 1; iterations <= 1000000; ++iterations) {
    const Mat re = Add(Mul(Mul(c, p), ct), ry);
    const Mat g = RightDivide(Add(Mul(Mul(a, p), ct), s), re);  // (A P Cᵀ + S) Re⁻¹
    Mat next = Add(Add(Mul(Mul(a, p), at), q), Mul(Mul(g, re), T(g)), -1.0);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < i; ++j) next(i, j) = next(j, i) = 0.5 * (next(i, j) + next(j, i));
    change = 0.0;
    double scale = 0.0;
    for (std::size_t i = 0; i < p.v.size(); ++i) {
      change = std::max(change, std::abs(next.v[i] - p.v[i]));
      scale = std::max(scale, std::abs(next.v[i]));
    }
    p = next;
    if (change <= 1e-15 * scale) break;
  }
  const Mat sigma = Add(Mul(Mul(c, p), ct), ry);
  const Mat k_riccati = RightDivide(Add(Mul(Mul(a, p), ct), s), sigma);
  double k_diff = 0.0, k_scale = 0.0;
  for (std::size_t i = 0; i < k.v.size(); ++i) {
    k_diff = std::max(k_diff, std::abs(k.v[i] - k_riccati.v[i]));
    k_scale = std::max(k_scale, std::abs(k.v[i]));
  }
  // B (and x(0)) with D = 0 by IB01CD, given IB01BD's A and C.
  Mat b_d0(n, m), d_unused(l, m), v_schur(n, n);
  std::vector<double> x0_d0(n);
  {
    const int ldw = nsmp * l * (n * m + n + 1) * 2 + 200000;
    std::vector<double> dw(static_cast<std::size_t>(ldw));
    std::vector<int> iw(static_cast<std::size_t>(n * m + n + m + 10));
    const double tol_cd = 0.0;
    int iwarn_c = 0, info_c = 0;
    std::vector<double> ucopy = u;
    ib01cd_("X", "C", "B", &n, &m, &l, &nsmp, a.v.data(), &n, b_d0.v.data(), &n, c.v.data(), &l, d_unused.v.data(),
            &l, ucopy.data(), &nsmp, y.data(), &nsmp, x0_d0.data(), v_schur.v.data(), &n, &tol_cd, iw.data(),
            dw.data(), &ldw, &iwarn_c, &info_c, 1, 1, 1);
    if (info_c != 0) {
      std::cerr << "IB01CD info " << info_c << "\n";
      return 1;
    }
  }
  // SLICOT's predictor over the data: ε = ε0 − Φ x̂(0), ε0 from x̂(0) = 0, Φ(t) = C F^t, F = A − K C.
  const Mat f = Add(a, Mul(k, c), -1.0);
  const Mat d0(l, m);
  Mat x(n, 1), phi_state(n, n), normal(n, n), rhs(n, 1);
  for (int i = 0; i < n; ++i) phi_state(i, i) = 1.0;
  std::vector<double> eps0(static_cast<std::size_t>(nsmp) * l), phis(static_cast<std::size_t>(nsmp) * l * n);
  for (int t = 0; t < nsmp; ++t) {
    Mat ut(m, 1), yt(l, 1);
    for (int j = 0; j < m; ++j) ut(j, 0) = rows[t][j];
    for (int j = 0; j < l; ++j) yt(j, 0) = rows[t][m + j];
    const Mat e = Add(Add(yt, Mul(c, x), -1.0), Mul(d0, ut), -1.0);
    const Mat phi = Mul(c, phi_state);  // l x n
    for (int i = 0; i < l; ++i) {
      eps0[static_cast<std::size_t>(t) * l + i] = e(i, 0);
      for (int j = 0; j < n; ++j) phis[(static_cast<std::size_t>(t) * l + i) * n + j] = phi(i, j);
    }
    normal = Add(normal, Mul(T(phi), phi));
    rhs = Add(rhs, Mul(T(phi), e));
    x = Add(Add(Mul(a, x), Mul(b_d0, ut)), Mul(k, e));
    phi_state = Mul(f, phi_state);
  }
  const Mat x0 = T(RightDivide(T(rhs), normal));  // normal is symmetric
  Mat residual_cov(l, l);
  for (int t = 0; t < nsmp; ++t) {
    std::vector<double> e(l);
    for (int i = 0; i < l; ++i) {
      e[i] = eps0[static_cast<std::size_t>(t) * l + i];
      for (int j = 0; j < n; ++j) e[i] -= phis[(static_cast<std::size_t>(t) * l + i) * n + j] * x0(j, 0);
    }
    for (int i = 0; i < l; ++i)
      for (int j = 0; j < l; ++j) residual_cov(i, j) += e[i] * e[j] / nsmp;
  }
  std::printf("# SLICOT 5.0 IB01AD(METH='M', ALG='C', JOBD='M', BATCH='O') + IB01BD(METH='M', JOB='A', JOBCK='K')\n");
  std::printf("# data %s, replicate %d, samples %d, nobr %d, NSMPL %d (Hankel columns), IB01AD iwarn %d "
              "(2 = Cholesky failed, QR used), order estimate %d, IB01BD iwarn %d\n",
              argv[1], replicate, nsmp, nobr, nsmpl, iwarn_a, n_est, iwarn_b);
  std::printf("# Σe = C P Cᵀ + Ry, P by the Riccati difference equation from 0: %d iterations, last change %.3g; "
              "max |K_SLICOT − K(P)| = %.3g (max |K| %.3g)\n",
              iterations, change, k_diff, k_scale);
  std::printf("order %d\n", n);
  std::printf("samples %d\n", nsmp);
  std::printf("sv");
  for (double v : sv) std::printf(" %.17g", v);
  std::printf("\n");
  std::printf("predictor_spectral_radius %.17g\n", SpectralRadius(Add(a, Mul(k, c), -1.0)));
  Print("A", a);
  Print("B", b);
  Print("C", c);
  Print("D", d);
  Print("Q", q);
  Print("Ry", ry);
  Print("S", s);
  Print("K", k);
  Print("P", p);
  Print("innovation_cov", sigma);
  Print("B_d0", b_d0);
  Print("predictor_x0", T(x0));
  Print("residual_cov", residual_cov);
  return 0;
}
