#pragma once
// Small dense eigenvalue helpers for certificate checks, written once so that every check
// symmetrises before it asks for eigenvalues (a certificate matrix is symmetric only up to rounding).
//
//   double margin = max_eigenvalue(lyapunov_block);   // < 0 means the LMI holds strictly
//   double alpha = min_generalized_eigenvalue(Q, P);  // largest a with Q - a P >= 0
#include "hysim/core/types.hpp"

namespace hysim::lmi {

/// Eigenvalues of (M + M^T)/2, ascending. Throws ArgumentError if M is not square or not finite.
Vector symmetric_eigenvalues(const Matrix& M);
/// Smallest eigenvalue of (M + M^T)/2 (>= 0: M is positive semidefinite); throws as symmetric_eigenvalues().
double min_eigenvalue(const Matrix& M);
/// Largest eigenvalue of (M + M^T)/2 (< 0: M is negative definite); throws as symmetric_eigenvalues().
double max_eigenvalue(const Matrix& M);
/// Smallest a with Q x = a P x for symmetric Q and positive definite P, i.e. the largest a with
/// Q - a P >= 0. Throws ArgumentError if P is not positive definite.
double min_generalized_eigenvalue(const Matrix& Q, const Matrix& P);
/// Largest real part of the eigenvalues of a square matrix (< 0: Hurwitz).
double spectral_abscissa(const Matrix& A);
/// Largest singular value.
double spectral_norm(const Matrix& M);

}  // namespace hysim::lmi
