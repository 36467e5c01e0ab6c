// Lemke's method (core/complementarity/lemke.hpp) against solutions found here by enumerating
// every basis: random monotone and P-matrix problems, degenerate integer problems with ties, a
// problem with no solution (a ray), warm starts, the refusals, and the allocation statement.
#include <catch2/catch.hpp>

#include <Eigen/LU>
#include <random>

#include "../support/allocation_counter.hpp"
#include "hysim/core/complementarity/lemke.hpp"
#include "hysim/core/errors.hpp"

using namespace hysim;

namespace {

// Some solution of the LCP by trying every basis alpha (M_aa z_a = -q_a, z_a >= 0, w_rest >= 0),
// or none. Singular blocks are skipped, so a degenerate problem may have solutions it misses.
bool enumerate(const Matrix& M, const Vector& q, Vector& z) {
  const auto k = static_cast<int>(q.size());
  for (unsigned mask = 0; mask < (1u << k); ++mask) {
    std::vector<int> a;
    for (int i = 0; i < k; ++i)
      if (mask & (1u << i)) a.push_back(i);
    Vector za = Vector::Zero(k);
    if (!a.empty()) {
      Matrix Maa(a.size(), a.size());
      Vector qa(a.size());
      for (std::size_t r = 0; r < a.size(); ++r) {
        qa[static_cast<Eigen::Index>(r)] = q[a[r]];
        for (std::size_t c = 0; c < a.size(); ++c) Maa(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = M(a[r], a[c]);
      }
      Eigen::FullPivLU<Matrix> lu(Maa);
      if (!lu.isInvertible()) continue;
      const Vector sol = lu.solve(-qa);
      for (std::size_t r = 0; r < a.size(); ++r) za[a[r]] = sol[static_cast<Eigen::Index>(r)];
    }
    const Vector w = M * za + q;
    if (za.minCoeff() >= -1e-9 && w.minCoeff() >= -1e-9 * std::max(1.0, q.cwiseAbs().maxCoeff())) {
      z = za;
      return true;
    }
  }
  return false;
}

struct Result {
  LcpReport report;
  Vector z, w;
  std::vector<char> basis;
};

Result solve(LemkeSolver& lemke, const Matrix& M, const Vector& q, std::vector<char> basis = {}) {
  Result r;
  const auto k = static_cast<int>(q.size());
  r.z = Vector::Zero(k);
  r.w = Vector::Zero(k);
  r.basis = basis.empty() ? std::vector<char>(static_cast<std::size_t>(k), 0) : basis;
  r.report = lemke.solve(M.data(), M.outerStride(), k, q.data(), r.z.data(), r.w.data(), r.basis.data());
  return r;
}

// max_i max(-z_i, -w_i, |min(z_i, w_i)|) with w recomputed here from M and q.
double violation(const Matrix& M, const Vector& q, const Vector& z) {
  const Vector w = M * z + q;
  double e = 0.0;
  for (Eigen::Index i = 0; i < z.size(); ++i) e = std::max({e, -z[i], -w[i], std::abs(std::min(z[i], w[i]))});
  return e;
}

}  // namespace

TEST_CASE("Lemke: random monotone problems solved exactly when a solution exists, a ray otherwise", "[lemke]") {
  std::mt19937 rng(20261225);
  std::normal_distribution<double> normal;
  LemkeSolver lemke(6);
  int solved = 0, rays = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const int k = 1 + trial % 6;
    // M = G G^T + S, S skew: monotone, not symmetric. In a third of the trials G has rank one
    // and S = 0: M is singular, and many of those problems have no solution.
    const bool singular = trial % 3 == 0;
    const int rank = singular ? 1 : k;
    Matrix G(k, rank), S(k, k);
    for (int i = 0; i < k; ++i)
      for (int j = 0; j < rank; ++j) G(i, j) = normal(rng);
    for (int i = 0; i < k; ++i)
      for (int j = 0; j < k; ++j) S(i, j) = normal(rng);
    const Matrix M = G * G.transpose() + (singular ? Matrix::Zero(k, k) : Matrix(S - S.transpose()));
    Vector q(k);
    for (int i = 0; i < k; ++i) q[i] = normal(rng);
    Vector z_enumerated;
    const bool exists = enumerate(M, q, z_enumerated);
    const Result r = solve(lemke, M, q);
    INFO("trial " << trial << ", k = " << k << ", status " << to_string(r.report.status));
    if (exists) {
      REQUIRE(r.report.status == LcpStatus::solved);
      CHECK(violation(M, q, r.z) <= 1e-10 * std::max(1.0, q.cwiseAbs().maxCoeff()));
      ++solved;
    } else {
      // For a monotone (copositive-plus) M, the ray proves there is no solution.
      CHECK(r.report.status == LcpStatus::ray);
      ++rays;
    }
  }
  CHECK(solved > 300);
  CHECK(rays > 10);  // rank-deficient problems without a solution occur, and are told apart
}

TEST_CASE("Lemke: a P-matrix problem has one solution and Lemke finds it", "[lemke]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  LemkeSolver lemke(8);
  for (int trial = 0; trial < 100; ++trial) {
    const int k = 2 + trial % 7;
    // Strictly diagonally dominant with a positive diagonal: a P-matrix, not symmetric.
    Matrix M(k, k);
    for (int i = 0; i < k; ++i)
      for (int j = 0; j < k; ++j) M(i, j) = uniform(rng);
    for (int i = 0; i < k; ++i) M(i, i) = 1.0 + M.row(i).cwiseAbs().sum();
    Vector q(k);
    for (int i = 0; i < k; ++i) q[i] = uniform(rng);
    Vector z_enumerated;
    REQUIRE(enumerate(M, q, z_enumerated));
    const Result r = solve(lemke, M, q);
    REQUIRE(r.report.status == LcpStatus::solved);
    CHECK((r.z - z_enumerated).cwiseAbs().maxCoeff() < 1e-12);
  }
}

TEST_CASE("Lemke: degenerate integer problems with ties in the ratio test do not cycle", "[lemke]") {
  // Entries of M and q in {-1, 0, 1, 2}: many equal ratios, zero right-hand sides and singular
  // blocks. M = G G^T + S with integer G and skew S is monotone, so a solution exists whenever
  // the problem is feasible; every answer is checked here from M and q.
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> small(-1, 1);
  LemkeSolver lemke(5);
  int solved = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int k = 2 + trial % 4;
    Matrix G(k, k), S(k, k);
    for (int i = 0; i < k; ++i)
      for (int j = 0; j < k; ++j) G(i, j) = small(rng), S(i, j) = small(rng);
    const Matrix M = G * G.transpose() + (S - S.transpose());
    Vector q(k);
    for (int i = 0; i < k; ++i) q[i] = small(rng);
    Vector z_enumerated;
    const bool found = enumerate(M, q, z_enumerated);
    const Result r = solve(lemke, M, q);
    INFO("trial " << trial);
    REQUIRE(r.report.status != LcpStatus::pivot_limit);
    if (found) CHECK(r.report.status == LcpStatus::solved);
    if (r.report.status == LcpStatus::solved) {
      CHECK(violation(M, q, r.z) <= 1e-12);
      ++solved;
    } else {
      CHECK(r.report.status == LcpStatus::ray);
    }
  }
  CHECK(solved > 200);
}

TEST_CASE("Lemke: a monotone problem without a solution ends on a ray", "[lemke]") {
  // w1 + w2 = -2 whatever z: infeasible.
  Matrix M(2, 2);
  M << 1, -1, -1, 1;
  const Vector q = (Vector(2) << -1.0, -1.0).finished();
  LemkeSolver lemke(2);
  const Result r = solve(lemke, M, q);
  CHECK(r.report.status == LcpStatus::ray);
  CHECK(to_string(r.report.status) == "ray");
}

TEST_CASE("Lemke: the right guess solves without pivoting, a wrong one still converges", "[lemke]") {
  // z = (1, 0, 2), w = (0, 3, 0) by construction.
  Matrix M(3, 3);
  M << 2, 1, -1, -1, 3, 0, 1, 0, 1;
  const Vector z_true = (Vector(3) << 1.0, 0.0, 2.0).finished();
  const Vector w_true = (Vector(3) << 0.0, 3.0, 0.0).finished();
  const Vector q = w_true - M * z_true;
  LemkeSolver lemke(3);
  const Result cold = solve(lemke, M, q);
  REQUIRE(cold.report.status == LcpStatus::solved);
  CHECK(cold.report.pivots > 0);
  CHECK((cold.z - z_true).cwiseAbs().maxCoeff() < 1e-13);
  CHECK(cold.basis == std::vector<char>{1, 0, 1});
  const Result warm = solve(lemke, M, q, {1, 0, 1});
  REQUIRE(warm.report.status == LcpStatus::solved);
  CHECK(warm.report.pivots == 0);
  CHECK((warm.z - z_true).cwiseAbs().maxCoeff() < 1e-13);
  const Result wrong = solve(lemke, M, q, {0, 1, 1});
  REQUIRE(wrong.report.status == LcpStatus::solved);
  CHECK((wrong.z - z_true).cwiseAbs().maxCoeff() < 1e-13);
  // q >= 0: z = 0 at once.
  const Result zero = solve(lemke, M, Vector::Constant(3, 1.0));
  CHECK(zero.report.status == LcpStatus::solved);
  CHECK(zero.z.isZero(0.0));
}

TEST_CASE("Lemke: NaN input, sizes beyond the capacity and bad settings are refused", "[lemke]") {
  LemkeSolver lemke(2);
  Matrix M = Matrix::Identity(2, 2);
  M(0, 1) = std::numeric_limits<double>::quiet_NaN();
  CHECK(solve(lemke, M, Vector::Constant(2, -1.0)).report.status == LcpStatus::not_finite);
  CHECK(solve(lemke, Matrix::Identity(2, 2), Vector::Constant(2, std::numeric_limits<double>::infinity())).report.status ==
        LcpStatus::not_finite);
  CHECK_THROWS_AS(solve(lemke, Matrix::Identity(3, 3), Vector::Constant(3, -1.0)), ArgumentError);
  CHECK_THROWS_AS(LemkeSolver(0), ArgumentError);
  CHECK_THROWS_AS(LemkeSolver(2, 0.0), ArgumentError);
  CHECK_THROWS_AS(LemkeSolver(2, 1e-10, -1), ArgumentError);
}

TEST_CASE("Lemke: a solve allocates nothing", "[lemke][allocation]") {
  HYSIM_SKIP_UNLESS_COUNTING_ALLOCATIONS();
  Matrix M(3, 3);
  M << 2, 1, -1, -1, 3, 0, 1, 0, 1;
  const Vector q = (Vector(3) << -1.0, 2.0, -3.0).finished();
  Vector z(3), w(3);
  std::vector<char> basis(3, 0);
  LemkeSolver lemke(3);
  const long before = test::heap_allocations();
  const LcpReport cold = lemke.solve(M.data(), 3, 3, q.data(), z.data(), w.data(), basis.data());
  const LcpReport warm = lemke.solve(M.data(), 3, 3, q.data(), z.data(), w.data(), basis.data());
  CHECK(test::heap_allocations() == before);
  CHECK(cold.status == LcpStatus::solved);
  CHECK(warm.status == LcpStatus::solved);
}
