// The contact step's LCP solver (core/complementarity/lcp.hpp) against solutions computed here
// independently: a 3 x 3 problem with a known answer, the tridiagonal chain of 64 checked by its
// complementarity conditions, warm starts, and the refusals (a singular block, NaN).
#include <catch2/catch.hpp>

#include <random>

#include "../support/allocation_counter.hpp"
#include "hysim/core/errors.hpp"
#include "hysim/core/complementarity/lcp.hpp"

using namespace hysim;

namespace {

// max_i max(-z_i, -w_i, |min(z_i, w_i)|) with w = D z + b recomputed here.
double complementarity_error(const Matrix& D, const Vector& b, const Vector& z) {
  const Vector w = D * z + b;
  double e = 0.0;
  for (Eigen::Index i = 0; i < z.size(); ++i) e = std::max({e, -z[i], -w[i], std::abs(std::min(z[i], w[i]))});
  return e;
}

struct Solved {
  LcpReport report;
  Vector z, w;
  std::vector<char> basis;
};

Solved solve(LcpSolver& lcp, const Matrix& D, const Vector& b, std::vector<char> basis = {}) {
  Solved s;
  s.z = Vector::Zero(b.size());
  s.w = Vector::Zero(b.size());
  s.basis = basis.empty() ? std::vector<char>(static_cast<std::size_t>(b.size()), 0) : basis;
  s.report = lcp.solve(D.data(), D.outerStride(), static_cast<int>(b.size()), b.data(), s.z.data(), s.w.data(), s.basis.data());
  return s;
}

Matrix chain(int n) {
  Matrix D = Matrix::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    D(i, i) = 2.0;
    if (i + 1 < n) D(i, i + 1) = D(i + 1, i) = -1.0;
  }
  return D;
}

}  // namespace

TEST_CASE("LCP: a 3 x 3 problem with a known solution", "[lcp]") {
  // z = (1, 0, 0.5) and w = (0, 1.5, 0): choose D SPD and b = w - D z.
  Matrix D(3, 3);
  D << 4, 1, 0, 1, 3, 1, 0, 1, 2;
  const Vector z_true = (Vector(3) << 1.0, 0.0, 0.5).finished();
  const Vector w_true = (Vector(3) << 0.0, 1.5, 0.0).finished();
  const Vector b = w_true - D * z_true;
  LcpSolver lcp(3);
  const Solved s = solve(lcp, D, b);
  REQUIRE(s.report.status == LcpStatus::solved);
  CHECK((s.z - z_true).cwiseAbs().maxCoeff() < 1e-14);
  CHECK((s.w - w_true).cwiseAbs().maxCoeff() < 1e-14);
  CHECK(s.basis == std::vector<char>{1, 0, 1});
  // From the solution's basis: no pivot.
  CHECK(solve(lcp, D, b, s.basis).report.pivots == 0);
}

TEST_CASE("LCP: the tridiagonal chain of 64, from cold and warm starts", "[lcp]") {
  const int n = 64;
  const Matrix D = chain(n);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Vector b(n);
  for (int i = 0; i < n; ++i) b[i] = u(rng);
  LcpSolver lcp(n);
  const Solved cold = solve(lcp, D, b);
  REQUIRE(cold.report.status == LcpStatus::solved);
  CHECK(complementarity_error(D, b, cold.z) < 1e-12);
  CHECK(cold.report.residual < 1e-12);
  // Every starting basis leads to the same (unique) solution.
  std::vector<char> all(static_cast<std::size_t>(n), 1);
  const Solved from_all = solve(lcp, D, b, all);
  REQUIRE(from_all.report.status == LcpStatus::solved);
  CHECK((from_all.z - cold.z).cwiseAbs().maxCoeff() < 1e-12);
  // A slightly perturbed problem from the previous basis (the next step of a run) takes few pivots.
  const Vector b2 = b + 1e-6 * Vector::Ones(n);
  const Solved warm = solve(lcp, D, b2, cold.basis);
  REQUIRE(warm.report.status == LcpStatus::solved);
  CHECK(warm.report.pivots <= 2);
  CHECK(complementarity_error(D, b2, warm.z) < 1e-12);
}

TEST_CASE("LCP: b >= 0 gives z = 0, and a solve allocates nothing", "[lcp]") {
  const Matrix D = chain(8);
  LcpSolver lcp(8);
  const Vector b = Vector::LinSpaced(8, 0.0, 1.0);
  const Solved s = solve(lcp, D, b);
  CHECK(s.report.status == LcpStatus::solved);
  CHECK(s.z.isZero(0.0));
  CHECK(s.w == b);
  HYSIM_SKIP_UNLESS_COUNTING_ALLOCATIONS();
  Vector z(8), w(8);
  std::vector<char> basis(8, 0);
  const Vector b_neg = -Vector::LinSpaced(8, 0.1, 1.0);
  const long before = test::heap_allocations();
  const LcpReport r = lcp.solve(D.data(), D.outerStride(), 8, b_neg.data(), z.data(), w.data(), basis.data());
  CHECK(test::heap_allocations() == before);
  CHECK(r.status == LcpStatus::solved);
}

TEST_CASE("LCP: dependent rows are solved where a solution exists, refused where none does", "[lcp]") {
  LcpSolver lcp(2);
  // Two copies of one contact: D = [[1, 1], [1, 1]] is only semidefinite; z0 + z1 = 1 solves it.
  Matrix D(2, 2);
  D << 1, 1, 1, 1;
  const Vector b = Vector::Constant(2, -1.0);
  for (const std::vector<char>& start : {std::vector<char>{0, 0}, std::vector<char>{1, 1}}) {
    const Solved s = solve(lcp, D, b, start);
    INFO("starting basis " << int(start[0]) << int(start[1]));
    REQUIRE(s.report.status == LcpStatus::solved);
    CHECK(complementarity_error(D, b, s.z) < 1e-15);
    CHECK(s.z.sum() == Approx(1.0).epsilon(1e-15));
  }
  // D = 0 with b < 0, and [[1, -1], [-1, 1]] with b = (-1, -1), have no solution.
  const Solved zero = solve(lcp, Matrix::Zero(1, 1), Vector::Constant(1, -1.0));
  CHECK(zero.report.status == LcpStatus::singular);
  CHECK(zero.report.failed_index == 0);
  Matrix opposed(2, 2);
  opposed << 1, -1, -1, 1;
  CHECK(solve(lcp, opposed, b).report.status != LcpStatus::solved);
  Matrix bad = Matrix::Identity(2, 2);
  bad(1, 0) = std::nan("");
  CHECK(solve(lcp, bad, Vector::Constant(2, -1.0)).report.status == LcpStatus::not_finite);
  CHECK(solve(lcp, Matrix::Identity(2, 2), Vector::Constant(2, INFINITY)).report.status == LcpStatus::not_finite);
  CHECK_THROWS_AS(LcpSolver(0), ArgumentError);
  CHECK_THROWS_AS(LcpSolver(2, 0.0), ArgumentError);
  Vector z(3), w(3);
  std::vector<char> basis(3, 0);
  const Vector b3 = -Vector::Ones(3);
  const Matrix I3 = Matrix::Identity(3, 3);
  CHECK_THROWS_AS(lcp.solve(I3.data(), 3, 3, b3.data(), z.data(), w.data(), basis.data()), ArgumentError);
}
