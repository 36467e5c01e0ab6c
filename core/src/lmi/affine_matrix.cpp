#include "hysim/core/lmi/affine_matrix.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <utility>
#include <vector>

#include "hysim/core/errors.hpp"

namespace hysim::lmi {
namespace {

void require_same_shape(const AffineMatrix& a, const AffineMatrix& b, const char* op) {
  if (a.rows() != b.rows() || a.cols() != b.cols())
    throw ArgumentError(fmt::format("AffineMatrix {}: shapes {}x{} and {}x{} differ", op, a.rows(), a.cols(), b.rows(), b.cols()));
}

}  // namespace

AffineMatrix::AffineMatrix(Matrix constant) : constant_(std::move(constant)) {}

AffineMatrix AffineMatrix::zero(int rows, int cols) { return AffineMatrix(Matrix::Zero(rows, cols)); }

AffineMatrix AffineMatrix::term(VariableId id, Matrix coefficient) {
  if (id < 0) throw ArgumentError(fmt::format("AffineMatrix::term: variable id {} is negative", id));
  AffineMatrix a(Matrix::Zero(coefficient.rows(), coefficient.cols()));
  a.terms_.emplace(id, std::move(coefficient));
  a.prune();
  return a;
}

void AffineMatrix::prune() {
  for (auto it = terms_.begin(); it != terms_.end();) {
    if ((it->second.array() == 0.0).all())
      it = terms_.erase(it);
    else
      ++it;
  }
}

Matrix AffineMatrix::evaluate(const Vector& y) const {
  Matrix value = constant_;
  for (const auto& [id, coefficient] : terms_) {
    if (id >= y.size())
      throw ArgumentError(fmt::format("AffineMatrix::evaluate: variable {} needs y of size > {}, got {}", id, id, y.size()));
    value += y[id] * coefficient;
  }
  return value;
}

AffineMatrix AffineMatrix::transpose() const {
  AffineMatrix t(Matrix(constant_.transpose()));
  for (const auto& [id, coefficient] : terms_) t.terms_.emplace(id, coefficient.transpose());
  return t;
}

AffineMatrix AffineMatrix::symmetric_part() const {
  if (rows() != cols()) throw ArgumentError(fmt::format("AffineMatrix::symmetric_part: {}x{} is not square", rows(), cols()));
  AffineMatrix s(Matrix(0.5 * (constant_ + constant_.transpose())));
  for (const auto& [id, coefficient] : terms_) s.terms_.emplace(id, 0.5 * (coefficient + coefficient.transpose()));
  s.prune();
  return s;
}

double AffineMatrix::asymmetry() const {
  if (rows() != cols()) return std::numeric_limits<double>::infinity();
  double worst = (constant_ - constant_.transpose()).cwiseAbs().maxCoeff();
  for (const auto& [id, coefficient] : terms_) worst = std::max(worst, (coefficient - coefficient.transpose()).cwiseAbs().maxCoeff());
  return worst;
}

AffineMatrix& AffineMatrix::operator+=(const AffineMatrix& other) {
  require_same_shape(*this, other, "+");
  constant_ += other.constant_;
  for (const auto& [id, coefficient] : other.terms_) {
    auto [it, inserted] = terms_.emplace(id, coefficient);
    if (!inserted) it->second += coefficient;
  }
  prune();
  return *this;
}

AffineMatrix& AffineMatrix::operator-=(const AffineMatrix& other) {
  require_same_shape(*this, other, "-");
  constant_ -= other.constant_;
  for (const auto& [id, coefficient] : other.terms_) {
    auto [it, inserted] = terms_.emplace(id, -coefficient);
    if (!inserted) it->second -= coefficient;
  }
  prune();
  return *this;
}

AffineMatrix& AffineMatrix::operator*=(double factor) {
  constant_ *= factor;
  for (auto& [id, coefficient] : terms_) coefficient *= factor;
  prune();
  return *this;
}

AffineMatrix AffineMatrix::multiply(const Matrix& left, const AffineMatrix& a) {
  if (left.cols() != a.rows()) {
    if (a.rows() == 1 && a.cols() == 1) {  // matrix times a scalar expression
      AffineMatrix p(Matrix(a.constant_(0, 0) * left));
      for (const auto& [id, coefficient] : a.terms_) p.terms_.emplace(id, coefficient(0, 0) * left);
      p.prune();
      return p;
    }
    throw ArgumentError(fmt::format("AffineMatrix product: {}x{} times {}x{}", left.rows(), left.cols(), a.rows(), a.cols()));
  }
  AffineMatrix p(Matrix(left * a.constant_));
  for (const auto& [id, coefficient] : a.terms_) p.terms_.emplace(id, left * coefficient);
  p.prune();
  return p;
}

AffineMatrix AffineMatrix::multiply(const AffineMatrix& a, const Matrix& right) {
  if (a.cols() != right.rows()) {
    if (a.rows() == 1 && a.cols() == 1) return multiply(right, a);  // a scalar expression commutes
    throw ArgumentError(fmt::format("AffineMatrix product: {}x{} times {}x{}", a.rows(), a.cols(), right.rows(), right.cols()));
  }
  AffineMatrix p(Matrix(a.constant_ * right));
  for (const auto& [id, coefficient] : a.terms_) p.terms_.emplace(id, coefficient * right);
  p.prune();
  return p;
}

AffineMatrix AffineMatrix::multiply(const AffineMatrix& a, const AffineMatrix& b) {
  // Affine times affine is quadratic in general; only a constant factor keeps it affine.
  if (a.is_constant()) return multiply(a.constant_, b);
  if (b.is_constant()) return multiply(a, b.constant_);
  throw ArgumentError("AffineMatrix product: both factors depend on variables, the result would not be affine");
}

AffineMatrix AffineMatrix::blocks(std::initializer_list<std::initializer_list<AffineMatrix>> rows) {
  std::vector<int> row_heights, col_widths;
  int r = 0;
  for (const auto& row : rows) {
    int c = 0;
    for (const auto& block : row) {
      if (r == 0) col_widths.push_back(block.cols());
      if (c == 0) row_heights.push_back(block.rows());
      if (c >= static_cast<int>(col_widths.size()) || block.cols() != col_widths[c] || block.rows() != row_heights[r])
        throw ArgumentError(fmt::format("AffineMatrix::blocks: block ({},{}) is {}x{}, which does not line up with its row/column",
                                        r, c, block.rows(), block.cols()));
      ++c;
    }
    if (c != static_cast<int>(col_widths.size()))
      throw ArgumentError(fmt::format("AffineMatrix::blocks: row {} has {} blocks, row 0 has {}", r, c, col_widths.size()));
    ++r;
  }
  int total_rows = 0, total_cols = 0;
  for (int h : row_heights) total_rows += h;
  for (int w : col_widths) total_cols += w;
  AffineMatrix result = zero(total_rows, total_cols);
  int row_offset = 0;
  r = 0;
  for (const auto& row : rows) {
    int col_offset = 0, c = 0;
    for (const auto& block : row) {
      result.constant_.block(row_offset, col_offset, block.rows(), block.cols()) = block.constant_;
      for (const auto& [id, coefficient] : block.terms_) {
        auto [it, inserted] = result.terms_.emplace(id, Matrix::Zero(total_rows, total_cols));
        it->second.block(row_offset, col_offset, block.rows(), block.cols()) += coefficient;
      }
      col_offset += col_widths[c++];
    }
    row_offset += row_heights[r++];
  }
  result.prune();
  return result;
}

}  // namespace hysim::lmi
