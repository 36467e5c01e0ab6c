#pragma once
// Hamiltonian matrices and the algebraic Riccati equation, the O(n^3) route to the certificates a
// KYP-type LMI would otherwise need an SDP for: for
//
//   F^T X + X F + X R X + Q = 0   (R, Q symmetric),   Ham = [F  R; -Q  -F^T],
//
// the stabilizing solution X (F + R X Hurwitz) is read off the stable invariant subspace of Ham,
// which exists exactly when Ham has no eigenvalue on the imaginary axis (and, for R >= 0 or
// R <= 0 with (F, R) stabilizable, is then always a graph [I; X]). The imaginary-axis test is an
// eigenvalue computation, not a frequency sweep; the subspace comes from the matrix sign function
// (Newton's iteration with determinant scaling), in real arithmetic and without eigenvectors.
//
//   const Matrix Ham = hamiltonian(F, R, Q);
//   if (!has_imaginary_axis_eigenvalue(Ham)) {
//     RiccatiSolution s = stabilizing_riccati_solution(F, R, Q);
//     if (s.ok()) use(s.X);   // s.residual: relative residual of the equation at s.X
//   }
#include <complex>
#include <string>

#include "hysim/core/types.hpp"

namespace hysim::lmi {

/// [F R; -Q -F^T]. Throws ArgumentError unless F, R, Q are finite and n x n.
Matrix hamiltonian(const Matrix& F, const Matrix& R, const Matrix& Q);

/// The eigenvalue of a square matrix with the smallest |real part| (for a Hamiltonian, the one
/// closest to the imaginary axis; its imaginary part is then the frequency where the underlying
/// frequency inequality is tightest). NaN if the eigenvalue iteration fails. Throws
/// ArgumentError for a non-square, empty or non-finite matrix.
std::complex<double> eigenvalue_nearest_imaginary_axis(const Matrix& M);

/// The eigenvalue of the (2n x 2n) Hamiltonian closest to the imaginary axis, as |Re lambda|
/// divided by max(1, the matrix's largest absolute entry): 0 means an eigenvalue on the axis.
/// Eigenvalues of a Hamiltonian come in pairs (lambda, -conj(lambda)), so an eigenvalue near the
/// axis is the mark of a frequency where the underlying frequency inequality is tight.
double imaginary_axis_distance(const Matrix& hamiltonian);

/// True when some eigenvalue lies within `tolerance` of the imaginary axis in the relative sense
/// of imaginary_axis_distance(). The default, about sqrt(machine epsilon), allows for the
/// splitting of the double eigenvalues that sit on the axis where a KYP condition is tight; it
/// errs towards "on the axis", i.e. towards declaring a condition violated.
bool has_imaginary_axis_eigenvalue(const Matrix& hamiltonian, double tolerance = 1e-8);

/// The outcome of stabilizing_riccati_solution().
struct RiccatiSolution {
  Matrix X;                    ///< the symmetric stabilizing solution (empty when none was found)
  double residual = 0.0;       ///< ||F^T X + X F + X R X + Q|| / (||Q|| + 2 ||F|| ||X|| + ||R|| ||X||^2), Frobenius norms
  double closed_loop_abscissa = 0.0;  ///< max Re eig(F + R X): < 0 for a stabilizing solution
  int sign_iterations = 0;     ///< Newton steps of the matrix sign function
  std::string failure;         ///< why no solution was returned (empty on success)
  /// True when a stabilizing solution was found.
  bool ok() const { return failure.empty() && X.size() > 0; }
};

/// The stabilizing solution of F^T X + X F + X R X + Q = 0 from the sign function of the
/// Hamiltonian. Fails (with `failure` saying why, never throwing for numerical reasons) when the
/// sign iteration does not converge (an eigenvalue on or near the imaginary axis), when the stable
/// subspace is not a graph over the first block, or when F + R X is not Hurwitz. Throws
/// ArgumentError for non-square, mismatched or non-finite data.
RiccatiSolution stabilizing_riccati_solution(const Matrix& F, const Matrix& R, const Matrix& Q);

}  // namespace hysim::lmi
