#pragma once
// A matrix-valued affine function of the decision variables y of an LMI problem,
//
//   M(y) = M0 + sum_k y_k M_k,
//
// written with the matrix algebra it stands for, so that an LMI reads like the paper:
//
//   LmiProblem lmi;
//   AffineMatrix P = lmi.symmetric("P", 3);
//   AffineMatrix Y = lmi.matrix("Y", 3, 1);                       // Y = P L
//   AffineMatrix lyap = A.transpose() * P + P * A - C.transpose() * Y.transpose() - Y * C;
//   lmi.require_psd("decay", -lyap - nu * Matrix::Identity(3, 3));
//
// Only products with constant matrices exist: the result stays affine in y.
#include <initializer_list>
#include <map>

#include "hysim/core/types.hpp"

namespace hysim::lmi {

/// Index of one scalar decision variable inside its LmiProblem.
using VariableId = int;

/// M(y) = M0 + sum_k y_k M_k: a matrix affine in the decision variables, with the matrix algebra that keeps it affine.
class AffineMatrix {
 public:
  /// The empty 0 x 0 constant.
  AffineMatrix() = default;
  /// A constant (no variable): implicit, so constants mix freely with affine terms.
  AffineMatrix(Matrix constant);  // NOLINT(google-explicit-constructor)
  /// The constant rows x cols zero matrix (no variable).
  static AffineMatrix zero(int rows, int cols);
  /// y_id * coefficient.
  static AffineMatrix term(VariableId id, Matrix coefficient);
  /// Block matrix from rows of blocks; throws ArgumentError if the block sizes do not line up.
  static AffineMatrix blocks(std::initializer_list<std::initializer_list<AffineMatrix>> rows);

  /// Number of rows of M(y) (every coefficient has the constant's shape).
  int rows() const { return static_cast<int>(constant_.rows()); }
  /// Number of columns of M(y).
  int cols() const { return static_cast<int>(constant_.cols()); }
  /// The constant part M0 = M(0).
  const Matrix& constant() const { return constant_; }
  /// Coefficient matrix of each variable that appears (exactly zero coefficients are dropped).
  const std::map<VariableId, Matrix>& terms() const { return terms_; }
  /// True when no variable appears (M(y) = M0 for every y).
  bool is_constant() const { return terms_.empty(); }

  /// M(y); throws ArgumentError if y is too short for a variable that appears.
  Matrix evaluate(const Vector& y) const;
  /// M(y)^T, term by term.
  AffineMatrix transpose() const;
  /// (M + M^T) / 2, term by term.
  AffineMatrix symmetric_part() const;
  /// Largest |entry| of M - M^T over the constant and all coefficients.
  double asymmetry() const;

  /// Adds constant and coefficients; throws ArgumentError if the shapes differ.
  AffineMatrix& operator+=(const AffineMatrix& other);
  /// Subtracts constant and coefficients; throws ArgumentError if the shapes differ.
  AffineMatrix& operator-=(const AffineMatrix& other);
  /// Scales the constant and every coefficient (coefficients that become zero are dropped).
  AffineMatrix& operator*=(double factor);

  /// a + b; throws ArgumentError if the shapes differ.
  friend AffineMatrix operator+(AffineMatrix a, const AffineMatrix& b) { return a += b; }
  /// a - b; throws ArgumentError if the shapes differ.
  friend AffineMatrix operator-(AffineMatrix a, const AffineMatrix& b) { return a -= b; }
  /// -a: the constant and every coefficient negated.
  friend AffineMatrix operator-(AffineMatrix a) { return a *= -1.0; }
  /// factor a: scalar times matrix.
  friend AffineMatrix operator*(double factor, AffineMatrix a) { return a *= factor; }
  /// a factor: matrix times scalar.
  friend AffineMatrix operator*(AffineMatrix a, double factor) { return a *= factor; }
  /// Hidden friends (found only through an AffineMatrix argument), so that Matrix * Matrix never
  /// sees them. A 1x1 factor times an m x n one (m, n != 1) means scalar times matrix, as in t * I.
  friend AffineMatrix operator*(const Matrix& left, const AffineMatrix& a) { return multiply(left, a); }
  /// M(y) right, the constant factor on the right; throws ArgumentError if the shapes do not multiply.
  friend AffineMatrix operator*(const AffineMatrix& a, const Matrix& right) { return multiply(a, right); }
  /// At least one factor must be constant, else the product would not be affine.
  friend AffineMatrix operator*(const AffineMatrix& a, const AffineMatrix& b) { return multiply(a, b); }

 private:
  static AffineMatrix multiply(const Matrix& left, const AffineMatrix& a);
  static AffineMatrix multiply(const AffineMatrix& a, const Matrix& right);
  static AffineMatrix multiply(const AffineMatrix& a, const AffineMatrix& b);
  void prune();
  Matrix constant_ = Matrix(0, 0);
  std::map<VariableId, Matrix> terms_;
};

}  // namespace hysim::lmi
