// solve_sdp on problems whose answers are known in closed form.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "hysim/core/errors.hpp"
#include "hysim/core/lmi/eigen_checks.hpp"
#include "hysim/solvers/sdp.hpp"

using hysim::Matrix;
using hysim::SdpStatus;
using hysim::lmi::AffineMatrix;
using hysim::lmi::LmiProblem;

namespace {
Matrix I(int n) { return Matrix::Identity(n, n); }
}  // namespace

TEST_CASE("the largest t with M - t I >= 0 is the smallest eigenvalue of M", "[lmi][sdp]") {
  Matrix M(3, 3);
  M << 4, 1, 0, 1, 3, 1, 0, 1, 2;
  LmiProblem lmi;
  AffineMatrix t = lmi.scalar("t");
  lmi.require_psd("M - t I", AffineMatrix(M) - t * I(3));
  lmi.maximize(t);
  const auto solution = hysim::solve_sdp(lmi);
  INFO(solution.summary.brief_report());
  REQUIRE(solution.summary.usable());
  CHECK(solution.y[0] == Approx(hysim::lmi::min_eigenvalue(M)).epsilon(1e-6));
  CHECK(solution.summary.solver_log.find("Success") != std::string::npos);
}

TEST_CASE("a Lyapunov LMI with an equality constraint: P fixed in one entry, free elsewhere", "[lmi][sdp]") {
  Matrix A(2, 2);
  A << -1, 2, 0, -3;
  LmiProblem lmi;
  AffineMatrix P = lmi.symmetric("P", 2);
  AffineMatrix t = lmi.scalar("t");
  lmi.require_psd("P >= 0", P);
  lmi.require_psd("-(A'P + PA) >= t I", -(A.transpose() * P + P * A) - t * I(2));
  Matrix e0 = Matrix::Zero(2, 1);
  e0(0, 0) = 1.0;
  lmi.require_zero("P00 = 1", e0.transpose() * P * e0 - AffineMatrix(Matrix::Ones(1, 1)));
  lmi.require_psd("t <= 1", AffineMatrix(Matrix::Ones(1, 1)) - t);
  lmi.maximize(t);
  const auto solution = hysim::solve_sdp(lmi);
  INFO(solution.summary.brief_report());
  REQUIRE(solution.summary.usable());
  const Matrix Pv = P.evaluate(solution.y);
  CHECK(Pv(0, 0) == Approx(1.0).epsilon(1e-9));
  CHECK(solution.summary.equality_residual < 1e-9);
  CHECK(solution.summary.variables_used == 3);  // 4 variables, one equality
  CHECK(hysim::lmi::max_eigenvalue(A.transpose() * Pv + Pv * A) < 0.0);
  // lmi::check sees the same point from the problem's side: every constraint holds to rounding.
  for (const auto& c : hysim::lmi::check(lmi, solution.y)) {
    INFO(c.name);
    CHECK(c.min_eigenvalue >= -1e-8 * std::max(1.0, c.scale));
  }
  CHECK(hysim::lmi::check(lmi, hysim::Vector::Zero(lmi.variable_count())).back().min_eigenvalue == -1.0);  // P00 = 1 fails at 0
}

TEST_CASE("an infeasible LMI is reported as infeasible, without a solution", "[lmi][sdp]") {
  // P >= I and A'P + PA <= 0 for an unstable A: impossible.
  Matrix A(2, 2);
  A << 1, 0, 0, -1;
  LmiProblem lmi;
  AffineMatrix P = lmi.symmetric("P", 2);
  lmi.require_psd("P >= I", P - I(2));
  lmi.require_psd("-(A'P + PA) >= 0", -(A.transpose() * P + P * A));
  const Matrix first = Matrix::Identity(2, 1);
  lmi.minimize(first.transpose() * P * first);
  const auto solution = hysim::solve_sdp(lmi);
  INFO(solution.summary.brief_report());
  CHECK(solution.summary.status == SdpStatus::infeasible);
  CHECK_FALSE(solution.summary.usable());
  CHECK(solution.y.size() == 0);
}

TEST_CASE("inconsistent equalities are infeasible before CSDP is called", "[lmi][sdp]") {
  LmiProblem lmi;
  AffineMatrix x = lmi.scalar("x");
  lmi.require_psd("x >= 0", x);
  lmi.require_zero("x = 1", x - AffineMatrix(Matrix::Ones(1, 1)));
  lmi.require_zero("x = 2", x - AffineMatrix(Matrix::Constant(1, 1, 2.0)));
  lmi.minimize(x);
  const auto solution = hysim::solve_sdp(lmi);
  CHECK(solution.summary.status == SdpStatus::infeasible);
  CHECK(solution.summary.csdp_return_code == -1);
  CHECK_THAT(solution.summary.message, Catch::Contains("inconsistent"));
}

TEST_CASE("an objective direction that no constraint limits is unbounded, caught before CSDP", "[lmi][sdp]") {
  LmiProblem lmi;
  AffineMatrix x = lmi.scalar("x");
  AffineMatrix free_variable = lmi.scalar("z");
  lmi.require_psd("x >= 0", x);
  lmi.minimize(x + free_variable);
  const auto solution = hysim::solve_sdp(lmi);
  CHECK(solution.summary.status == SdpStatus::unbounded);
  CHECK(solution.summary.csdp_return_code == -1);
}

TEST_CASE("CSDP's unbounded verdict comes back as unbounded", "[lmi][sdp]") {
  LmiProblem lmi;
  AffineMatrix x = lmi.scalar("x");
  lmi.require_psd("x >= 0", x);
  lmi.maximize(x);
  const auto solution = hysim::solve_sdp(lmi);
  INFO(solution.summary.brief_report());
  CHECK(solution.summary.status == SdpStatus::unbounded);
  CHECK_FALSE(solution.summary.usable());
}

TEST_CASE("a param.csdp in the working directory does not change the solve", "[lmi][sdp]") {
  // A hostile parameter file (one iteration) next to the caller: the solver must ignore it.
  const auto here = std::filesystem::current_path();
  const bool existed = std::filesystem::exists(here / "param.csdp");
  if (!existed) {
    std::ofstream("param.csdp") << "maxiter=1\nprintlevel=3\n";
  }
  Matrix M(2, 2);
  M << 2, 1, 1, 2;
  LmiProblem lmi;
  AffineMatrix t = lmi.scalar("t");
  lmi.require_psd("M - t I", AffineMatrix(M) - t * I(2));
  lmi.maximize(t);
  const auto solution = hysim::solve_sdp(lmi);
  if (!existed) std::filesystem::remove(here / "param.csdp");
  CHECK(std::filesystem::current_path() == here);
  REQUIRE(solution.summary.usable());
  CHECK(solution.y[0] == Approx(1.0).epsilon(1e-6));
}

TEST_CASE("invalid options are rejected with the culprit named", "[lmi][sdp]") {
  hysim::SdpOptions options;
  options.axtol = -1.0;
  options.max_iterations = 0;
  CHECK_THAT(options.validate(), Catch::Contains("axtol") && Catch::Contains("max_iterations"));
  CHECK(hysim::SdpOptions{}.validate().empty());
  LmiProblem lmi;
  AffineMatrix x = lmi.scalar("x");
  lmi.require_psd("x >= 0", x);
  CHECK_THROWS_AS(hysim::solve_sdp(lmi, options), hysim::ArgumentError);
}

TEST_CASE("an unsymmetric constraint is refused when it is stated", "[lmi][sdp]") {
  LmiProblem lmi;
  AffineMatrix X = lmi.matrix("X", 2, 2);
  CHECK_THROWS_WITH(lmi.require_psd("X", X), Catch::Contains("not symmetric"));
}
