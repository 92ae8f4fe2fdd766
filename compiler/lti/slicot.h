#pragma once
// Fortran entry points of SLICOT and LAPACK used by the LTI core (internal;
// column-major arrays, every argument by pointer, gfortran's hidden
// CHARACTER lengths appended as size_t). Reference: SLICOT 5.0 routine
// documents (SB01BD, SB02MD, SB03MD, TB01ID) and LAPACK 3 (DGEEV).
#include <cstddef>

extern "C" {

// Eigenvalues of a general real matrix (balancing is built in).
void dgeev_(const char* jobvl, const char* jobvr, const int* n, double* a, const int* lda,
            double* wr, double* wi, double* vl, const int* ldvl, double* vr, const int* ldvr,
            double* work, const int* lwork, int* info, std::size_t jobvl_len,
            std::size_t jobvr_len);

// Pole assignment by Varga's Schur method: eig(A + B F) = WR + i WI.
void sb01bd_(const char* dico, const int* n, const int* m, const int* np, const double* alpha,
             double* a, const int* lda, const double* b, const int* ldb, double* wr, double* wi,
             int* nfp, int* nap, int* nup, double* f, const int* ldf, double* z, const int* ldz,
             const double* tol, double* dwork, const int* ldwork, int* iwarn, int* info,
             std::size_t dico_len);

// Algebraic Riccati equation A'X + XA + Q - XGX = 0 by the Schur vectors of
// the Hamiltonian (Laub's method). Q is overwritten by X.
void sb02md_(const char* dico, const char* hinv, const char* uplo, const char* scal,
             const char* sort, const int* n, double* a, const int* lda, double* g, const int* ldg,
             double* q, const int* ldq, double* rcond, double* wr, double* wi, double* s,
             const int* lds, double* u, const int* ldu, int* iwork, double* dwork,
             const int* ldwork, int* bwork, int* info, std::size_t dico_len, std::size_t hinv_len,
             std::size_t uplo_len, std::size_t scal_len, std::size_t sort_len);

// Lyapunov equations op(A)'X + X op(A) = scale C (continuous) or
// op(A)'X op(A) - X = scale C (discrete), Bartels-Stewart. C is overwritten by X.
void sb03md_(const char* dico, const char* job, const char* fact, const char* trana, const int* n,
             double* a, const int* lda, double* u, const int* ldu, double* c, const int* ldc,
             double* scale, double* sep, double* ferr, double* wr, double* wi, int* iwork,
             double* dwork, const int* ldwork, int* info, std::size_t dico_len,
             std::size_t job_len, std::size_t fact_len, std::size_t trana_len);

// Balancing of the system matrix [A B; C 0] by a diagonal similarity of
// powers of the radix: A <- D^-1 A D, B <- D^-1 B, C <- C D.
void tb01id_(const char* job, const int* n, const int* m, const int* p, double* maxred, double* a,
             const int* lda, double* b, const int* ldb, double* c, const int* ldc, double* scale,
             int* info, std::size_t job_len);

}  // extern "C"
