// Quantities of a state-space model that do not depend on its state basis, for comparing an
// identified model with the truth or with a peer tool: eigenvalues of A, Markov parameters,
// the frequency response and its error, and the H2 norm of the difference of two models.
//
//   Eigen::VectorXcd eig = SortedEigenvalues(model.A);
//   double err = MaxFrequencyResponseError(identified, truth, 512);
//   double h2 = H2NormOfDifference(identified, truth);
#pragma once

#include <complex>
#include <vector>

#include <Eigen/Core>

#include "estimation/subspace/state_space.h"

namespace vodoe::estimation {

// Eigenvalues of A sorted by decreasing modulus, ties (conjugate pairs) by increasing imaginary part.
Eigen::VectorXcd SortedEigenvalues(const Eigen::MatrixXd& A);

// The largest distance between the eigenvalues of A1 and A2 after pairing each eigenvalue of
// A1 with its nearest unpaired eigenvalue of A2 (same order required).
double EigenvalueMatchError(const Eigen::MatrixXd& A1, const Eigen::MatrixXd& A2);

// The Markov parameters h_0 = D, h_k = C A^{k-1} B for k = 1 .. count-1 (the blocks of eq. 3.2).
std::vector<Eigen::MatrixXd> MarkovParameters(const StateSpaceModel& model, int count);

// G(e^{j omega}) = C (e^{j omega} I - A)^{-1} B + D, omega in rad/sample.
Eigen::MatrixXcd FrequencyResponse(const StateSpaceModel& model, double omega);

// max over `grid_points` frequencies evenly spaced on [0, pi] of sigma_max(G1 - G2).
double MaxFrequencyResponseError(const StateSpaceModel& m1, const StateSpaceModel& m2, int grid_points);

// The spectral radius of A (largest eigenvalue modulus).
double SpectralRadius(const Eigen::MatrixXd& A);

// ||G||_2 = sqrt(trace(C W C^T + D D^T)) with W = A W A^T + B B^T (the controllability
// Gramian, solved by Smith's doubling iteration). Throws std::domain_error when A is not stable.
double H2Norm(const StateSpaceModel& model);

// ||G1 - G2||_2 via the parallel connection [A1 0; 0 A2], [B1; B2], [C1 -C2], D1 - D2.
double H2NormOfDifference(const StateSpaceModel& m1, const StateSpaceModel& m2);

}  // namespace vodoe::estimation
