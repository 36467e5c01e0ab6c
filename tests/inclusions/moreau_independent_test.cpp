// Moreau time-stepping with coupled multipliers (l > 1), checked against computations that do not
// use the stepper: the multiplier recomputed from two consecutive samples of the arc lies in
// rho(v); an l = 3 step problem solved by enumerating all 27 phase combinations gives the stepper's
// states; a Newton that is not allowed to converge is reported as a solver failure.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "hysim/core/set_valued/piecewise_linear_maps.hpp"
#include "hysim/solvers/moreau.hpp"

using namespace hysim;

namespace {

// Two masses on a spring, Coulomb friction on each (levels 0.4, 0.3), a sine force on the first;
// G couples the multipliers, so each step needs the l = 2 Newton.
struct TwoMasses {
  LureSystem system;
  DiagonalMap map = DiagonalMap::product(SignMap(-0.4, 0.4), SignMap(-0.3, 0.3));
  double level[2] = {0.4, 0.3};
  TwoMasses() {
    Matrix A(4, 4), B(4, 1), G = Matrix::Zero(4, 2), H = Matrix::Zero(2, 4);
    A << 0, 0, 1, 0,  //
        0, 0, 0, 1,   //
        -2, 2, -0.1, 0,  //
        2, -2, 0, -0.1;
    B << 0, 0, 1, 0;
    G(2, 0) = 1.0;
    G(3, 1) = 1.0;
    G(2, 1) = 0.3;
    H(0, 2) = 1.0;
    H(1, 3) = 1.0;
    system = LureSystem{.A = A, .B = B, .C = Matrix::Identity(4, 4), .G = G, .H = H};
  }
};

double force(double t) { return std::sin(t); }

}  // namespace

TEST_CASE("l = 2: the multiplier recomputed from consecutive arc samples lies in rho(v)", "[moreau][coupled][independent]") {
  const TwoMasses p;
  MoreauOptions options;
  options.h = 1e-3;
  options.t_end = 10.0;
  MoreauState state = make_moreau_state(LureInclusion{p.system, p.map}, Vector::Zero(4), 0.0, [](double t, VectorRef u) { u[0] = force(t); });
  HybridArc arc;
  const MoreauSummary summary = simulate_moreau(LureInclusion{p.system, p.map}, state, options, arc);
  REQUIRE(summary.ok());
  // Backward Euler (theta = 1): x+ = x + h (A x+ + B u(t+) - G lambda), so G lambda is known from
  // the two samples and lambda from G's full column rank.
  const Matrix& G = p.system.G;
  const Eigen::ColPivHouseholderQR<Matrix> qr(G);
  REQUIRE(qr.rank() == 2);
  long checked = 0, stuck = 0, sliding = 0;
  double worst = 0.0;
  for (std::size_t i = 1; i < arc.size(); ++i) {
    const double t0 = arc.time(i - 1), t1 = arc.time(i);
    if (std::abs((t1 - t0) - options.h) > 1e-9) continue;  // the repeated sample at a phase change
    const Vector x0 = arc.state(i - 1), x1 = arc.state(i);
    const Vector Glambda = (x0 - x1) / options.h + p.system.A * x1 + p.system.B.col(0) * force(t1);
    const Vector lambda = qr.solve(Glambda);
    REQUIRE((G * lambda - Glambda).norm() <= 1e-9 * (1.0 + Glambda.norm()));  // G lambda is in G's range
    const Vector v = p.system.H * x1;
    for (int k = 0; k < 2; ++k) {
      double miss = 0.0;
      if (v[k] == 0.0) {
        miss = std::max(0.0, std::abs(lambda[k]) - p.level[k]);  // stick: lambda inside [-F, F]
        ++stuck;
      } else {
        miss = std::abs(lambda[k] - std::copysign(p.level[k], v[k]));  // slip: lambda = F sign(v)
        ++sliding;
      }
      worst = std::max(worst, miss);
    }
    ++checked;
  }
  INFO(checked << " steps checked, " << stuck << " stuck and " << sliding << " sliding components, worst miss " << worst);
  CHECK(checked > 9000);
  CHECK(stuck > 100);
  CHECK(sliding > 100);
  // The Newton's residual (1e-12 in v) divided by h, amplified by M's conditioning.
  CHECK(worst <= 1e-6);
}

namespace {

// One implicit step of x' in b - G Sign(x) (A = 0, H = I, x in R^3): x+ = x + h b - h G lambda,
// lambda_i in Sign(x+_i). With M = h G positive definite the solution is unique; enumerate the
// 27 sign patterns of x+ (+, -, 0) and keep the consistent ones.
std::vector<Vector> enumerate_step(const Matrix& G, const Vector& b, const Vector& x, double h) {
  const Vector v_free = x + h * b;
  const Matrix M = h * G;
  std::vector<Vector> solutions;
  for (int code = 0; code < 27; ++code) {
    int pattern[3];
    for (int i = 0, c = code; i < 3; ++i, c /= 3) pattern[i] = c % 3 - 1;  // -1, 0, +1
    std::vector<int> zero, nonzero;
    Vector lambda = Vector::Zero(3);
    for (int i = 0; i < 3; ++i) {
      if (pattern[i] == 0) zero.push_back(i);
      else {
        nonzero.push_back(i);
        lambda[i] = pattern[i];
      }
    }
    if (!zero.empty()) {  // v_Z = 0: M_ZZ lambda_Z = v_free_Z - M_ZN lambda_N
      const int nz = static_cast<int>(zero.size());
      Matrix Mzz(nz, nz);
      Vector rhs(nz);
      for (int a = 0; a < nz; ++a) {
        rhs[a] = v_free[zero[a]];
        for (int j : nonzero) rhs[a] -= M(zero[a], j) * lambda[j];
        for (int c = 0; c < nz; ++c) Mzz(a, c) = M(zero[a], zero[c]);
      }
      const Vector lz = Mzz.lu().solve(rhs);
      for (int a = 0; a < nz; ++a) lambda[zero[a]] = lz[a];
    }
    Vector v = v_free - M * lambda;
    bool consistent = true;
    for (int i : zero) {
      consistent = consistent && std::abs(lambda[i]) <= 1.0 + 1e-12;
      v[i] = 0.0;
    }
    for (int i : nonzero) consistent = consistent && v[i] * pattern[i] > 0.0;
    if (consistent) solutions.push_back(v);
  }
  return solutions;
}

}  // namespace

TEST_CASE("l = 3: every step equals the step problem solved by enumerating its 27 phase patterns", "[moreau][coupled][independent]") {
  Matrix G(3, 3);
  G << 2.0, 0.5, 0.2,  //
      0.5, 1.5, 0.3,   //
      0.2, 0.3, 1.0;   // symmetric positive definite: M = h G couples all three multipliers
  Vector b(3);
  b << 0.3, -2.5, 1.2;  // below, above and near the friction levels the coupling leaves
  const LureInclusion inclusion{.system = {.A = Matrix::Zero(3, 3), .B = Matrix::Identity(3, 3), .C = Matrix::Identity(3, 3),
                                           .G = G, .H = Matrix::Identity(3, 3)},
                                .map = DiagonalMap::product(SignMap(), SignMap(), SignMap())};
  Vector x0(3);
  x0 << 1.0, -0.4, -0.8;
  MoreauOptions options;
  options.h = 0.05;
  options.t_end = 3.0;
  MoreauState state = make_moreau_state(inclusion, x0, 0.0, constant_input(b));
  HybridArc arc;
  const MoreauSummary summary = simulate_moreau(inclusion, state, options, arc);
  REQUIRE(summary.ok());
  long checked = 0, with_zero = 0;
  for (std::size_t i = 1; i < arc.size(); ++i) {
    if (std::abs((arc.time(i) - arc.time(i - 1)) - options.h) > 1e-9) continue;
    const std::vector<Vector> solutions = enumerate_step(G, b, arc.state(i - 1), options.h);
    REQUIRE(solutions.size() == 1);  // uniqueness, as monotonicity promises
    const Vector x1 = arc.state(i);
    CHECK((x1 - solutions[0]).cwiseAbs().maxCoeff() <= 1e-10);
    if ((solutions[0].array() == 0.0).any()) ++with_zero;
    ++checked;
  }
  INFO(checked << " steps, " << with_zero << " with a stuck component");
  CHECK(checked == 60);
  CHECK(with_zero > 10);                         // sticking is exercised...
  CHECK(with_zero < checked);                    // ...and so is sliding
  CHECK(summary.jumps >= 2);
}

TEST_CASE("l = 2: a Newton that may not converge stops the run as a solver failure, saying so", "[moreau][coupled][errors]") {
  const TwoMasses p;
  MoreauOptions options;
  options.h = 1e-3;
  options.t_end = 1.0;
  options.newton_max_iterations = 1;
  options.newton_tolerance = 1e-300;  // unreachable: only an exact first iterate would pass
  MoreauState state = make_moreau_state(LureInclusion{p.system, p.map}, Vector::Zero(4), 0.0, [](double t, VectorRef u) { u[0] = force(t); });
  HybridArc arc;
  const MoreauSummary summary = simulate_moreau(LureInclusion{p.system, p.map}, state, options, arc);
  CHECK_FALSE(summary.ok());
  CHECK(summary.termination == Termination::solver_failure);
  CHECK_THAT(summary.message, Catch::Contains("did not converge"));
  CHECK(summary.t_final < options.t_end);
  CHECK(state.x.allFinite());
}
