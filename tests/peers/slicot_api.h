// The two SLICOT 5.0 routines vodoe is compared with, as the Fortran library exports them
// (trailing underscore, hidden string lengths last): IB01AD (the R factor and the singular
// values of MOESP / N4SID), IB01BD (A, B, C, D, and with JOBCK = 'K' the covariances and the
// Kalman gain) and IB01CD (x(0), and B, D given A, C). Shared by the peer programs
// tests/peers/slicot_moesp.cc, tests/peers/slicot_noise_model.cc and bench/subspace_bench.cc;
// argument meanings are those of the SLICOT documentation of each routine.
#pragma once

#include <cstddef>

extern "C" {
void ib01ad_(const char* meth, const char* alg, const char* jobd, const char* batch, const char* conct,
             const char* ctrl, const int* nobr, const int* m, const int* l, const int* nsmp, const double* u,
             const int* ldu, const double* y, const int* ldy, int* n, double* r, const int* ldr, double* sv,
             const double* rcond, const double* tol, int* iwork, double* dwork, const int* ldwork, int* iwarn,
             int* info, std::size_t, std::size_t, std::size_t, std::size_t, std::size_t, std::size_t);
void ib01bd_(const char* meth, const char* job, const char* jobck, const int* nobr, const int* n, const int* m,
             const int* l, const int* nsmpl, double* r, const int* ldr, double* a, const int* lda, double* c,
             const int* ldc, double* b, const int* ldb, double* d, const int* ldd, double* q, const int* ldq,
             double* ry, const int* ldry, double* s, const int* lds, double* k, const int* ldk, const double* tol,
             int* iwork, double* dwork, const int* ldwork, int* bwork, int* iwarn, int* info, std::size_t,
             std::size_t, std::size_t);
void ib01cd_(const char* jobx0, const char* comuse, const char* job, const int* n, const int* m, const int* l,
             const int* nsmp, const double* a, const int* lda, double* b, const int* ldb, const double* c,
             const int* ldc, double* d, const int* ldd, double* u, const int* ldu, const double* y, const int* ldy,
             double* x0, double* v, const int* ldv, const double* tol, int* iwork, double* dwork, const int* ldwork,
             int* iwarn, int* info, std::size_t, std::size_t, std::size_t);
}
