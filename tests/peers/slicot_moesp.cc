// Peer program: SLICOT's MOESP (IB01AD with METH = 'M', ALG = 'C', JOBD = 'M', then IB01BD with
// JOB = 'A') called directly, on a CSV data set; writes the basis-independent invariants that
// tests/estimation/subspace_slicot_peer_test.cc compares with vodoe's: the singular values, the
// eigenvalues of A (LAPACK DGEEV) and the Markov parameters D, CB, CAB, ...
//
// Build and run: see tests/fixtures/subspace/README.md. Standalone (no vodoe code).
//   slicot_moesp DATA.csv M L NOBR N MARKOV_COUNT > OUT.txt
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "slicot_api.h"

extern "C" {
void dgeev_(const char* jobvl, const char* jobvr, const int* n, double* a, const int* lda, double* wr, double* wi,
            double* vl, const int* ldvl, double* vr, const int* ldvr, double* work, const int* lwork, int* info,
            std::size_t, std::size_t);
}

int main(int argc, char** argv) {
  if (argc != 7) {
    std::cerr << "usage: slicot_moesp DATA.csv M L NOBR N MARKOV_COUNT\n";
    return 2;
  }
  const int m = std::stoi(argv[2]), l = std::stoi(argv[3]), nobr = std::stoi(argv[4]), n_req = std::stoi(argv[5]);
  const int markov = std::stoi(argv[6]);
  std::ifstream in(argv[1]);
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<double> row;
    std::stringstream ss(line);
    std::string field;
    while (std::getline(ss, field, ',')) row.push_back(std::stod(field));
    if (static_cast<int>(row.size()) != m + l) {
      std::cerr << "bad row\n";
      return 1;
    }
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
  int n = 0, iwarn = 0, info = 0;
  const double rcond = 0.0, tol = -1.0;  // tol < 0: largest logarithmic gap
  ib01ad_("M", "C", "M", "O", "N", "N", &nobr, &m, &l, &nsmp, u.data(), &nsmp, y.data(), &nsmp, &n, r.data(), &ldr,
          sv.data(), &rcond, &tol, iwork.data(), dwork.data(), &ldwork, &iwarn, &info, 1, 1, 1, 1, 1, 1);
  if (info != 0) {
    std::cerr << "IB01AD info " << info << "\n";
    return 1;
  }
  std::printf("# SLICOT IB01AD(METH='M', ALG='C', JOBD='M', BATCH='O') + IB01BD(METH='M', JOB='A', JOBCK='N')\n");
  std::printf("# data %s, nobr %d, IB01AD iwarn %d (2 = Cholesky failed, QR used), order estimate %d\n", argv[1],
              nobr, iwarn, n);
  n = n_req;
  std::printf("order %d\n", n);
  std::printf("sv");
  for (double v : sv) std::printf(" %.17g", v);
  std::printf("\n");
  std::vector<double> a(n * n), c(l * n), b(n * m), d(l * m), q(1), ry(1), s(1), k(1);
  const int one = 1;
  const double tol2 = 0.0;
  std::vector<int> bwork(static_cast<std::size_t>(2 * n + 10));
  ib01bd_("M", "A", "N", &nobr, &n, &m, &l, &nsmp, r.data(), &ldr, a.data(), &n, c.data(), &l, b.data(), &n,
          d.data(), &l, q.data(), &one, ry.data(), &one, s.data(), &one, k.data(), &one, &tol2, iwork.data(),
          dwork.data(), &ldwork, bwork.data(), &iwarn, &info, 1, 1, 1);
  if (info != 0) {
    std::cerr << "IB01BD info " << info << "\n";
    return 1;
  }
  std::printf("# IB01BD iwarn %d\n", iwarn);
  // Eigenvalues of A by LAPACK DGEEV, sorted by decreasing modulus, then increasing imaginary part.
  std::vector<double> acopy = a, wr(n), wi(n), work(10 * n + 100);
  const int lwork = static_cast<int>(work.size());
  int einfo = 0;
  dgeev_("N", "N", &n, acopy.data(), &n, wr.data(), wi.data(), nullptr, &one, nullptr, &one, work.data(), &lwork,
         &einfo, 1, 1);
  std::vector<std::complex<double>> eig;
  for (int i = 0; i < n; ++i) eig.emplace_back(wr[i], wi[i]);
  std::sort(eig.begin(), eig.end(), [](auto x, auto z) {
    if (std::abs(std::abs(x) - std::abs(z)) > 1e-12) return std::abs(x) > std::abs(z);
    return x.imag() < z.imag();
  });
  for (auto e : eig) std::printf("eig %.17g %.17g\n", e.real(), e.imag());
  // Markov parameters h_0 = D, h_k = C A^{k-1} B (column-major arrays).
  std::vector<double> ca = c;  // l x n
  for (int kk = 0; kk < markov; ++kk) {
    for (int i = 0; i < l; ++i) {
      for (int j = 0; j < m; ++j) {
        double h = 0.0;
        if (kk == 0) {
          h = d[i + j * l];
        } else {
          for (int p = 0; p < n; ++p) h += ca[i + p * l] * b[p + j * n];
        }
        std::printf("markov %d %d %d %.17g\n", kk, i, j, h);
      }
    }
    if (kk >= 1) {
      std::vector<double> next(static_cast<std::size_t>(l) * n, 0.0);
      for (int i = 0; i < l; ++i)
        for (int j = 0; j < n; ++j)
          for (int p = 0; p < n; ++p) next[i + j * l] += ca[i + p * l] * a[p + j * n];
      ca = next;
    }
  }
  return 0;
}
