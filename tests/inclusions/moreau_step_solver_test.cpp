// The one-step solver of the Moreau scheme (core/set_valued/moreau_step_problem.hpp).
// A triangular M is solved by substitution, one scalar resolvent per component; the step problem
// v = v_free - M lambda, lambda in rho(v) has a unique solution for a triangular M with a positive
// diagonal and monotone rho, so the semismooth Newton (forced here) must find the same one. A
// coupled M keeps the Newton, which must converge.
#include <catch2/catch.hpp>

#include <random>

#include "hysim/core/input.hpp"
#include "hysim/core/errors.hpp"
#include "hysim/core/set_valued/loop_transformation.hpp"
#include "hysim/core/set_valued/moreau_step_problem.hpp"
#include "hysim/core/set_valued/piecewise_linear_maps.hpp"
#include "hysim/core/set_valued/stribeck_friction.hpp"
#include "hysim/models/paper_rotor.hpp"
#include "hysim/observers/lure_observer.hpp"
#include "hysim/solvers/moreau.hpp"

using namespace hysim;

namespace {

LurePlantAndObserver rotor_plant_and_observer() {
  const models::PaperRotor rotor = models::paper_rotor();
  const LoopTransformation loop = loop_transform(rotor.inclusion());
  return plant_and_observer(LureObserver(loop.inclusion, rotor.paper_L, rotor.paper_K));
}

// Solves the same problem by substitution and by the forced Newton and checks they agree.
void require_same_solution(MoreauStepSolver& solver, const MoreauStepOperator& op, const Vector& v_free,
                           const Vector& lambda_start) {
  const Eigen::Index l = v_free.size();
  Vector v_sub(l), lambda_sub = lambda_start, v_newton(l), lambda_newton = lambda_start;
  const MoreauStepSolverReport sub = solver.solve(op, v_free, v_sub, lambda_sub);
  const MoreauStepSolverReport newton = solver.solve(op, v_free, v_newton, lambda_newton, /*force_newton=*/true);
  INFO("v_free = " << v_free.transpose() << "\nsubstitution v = " << v_sub.transpose() << ", lambda = "
                   << lambda_sub.transpose() << "\nNewton v = " << v_newton.transpose() << ", lambda = "
                   << lambda_newton.transpose() << " (" << newton.iterations << " iterations)");
  REQUIRE(sub.converged);
  REQUIRE(sub.iterations == 1);
  REQUIRE(newton.converged);
  REQUIRE(sub.residual < 1e-12 * (1.0 + v_free.lpNorm<Eigen::Infinity>()));
  const double scale = 1.0 + v_free.lpNorm<Eigen::Infinity>();
  REQUIRE((v_sub - v_newton).lpNorm<Eigen::Infinity>() <= 1e-9 * scale);
  REQUIRE((lambda_sub - lambda_newton).lpNorm<Eigen::Infinity>() <= 1e-9 * scale / op.M.diagonal().minCoeff());
}

}  // namespace

TEST_CASE("detect_structure: triangular up to 1e-14 of the largest entry, else coupled", "[moreau][step_solver]") {
  Matrix M(3, 3);
  M << 2.0, 0.0, 0.0,  //
      0.5, 1.0, 0.0,   //
      -0.3, 0.2, 4.0;
  CHECK(detect_step_structure(M) == MoreauStepStructure::lower_triangular);
  CHECK(detect_step_structure(Matrix(M.transpose())) == MoreauStepStructure::upper_triangular);
  CHECK(detect_step_structure(Matrix(M.diagonal().asDiagonal())) == MoreauStepStructure::lower_triangular);
  M(0, 2) = 1e-15 * 4.0;  // rounding of a structural zero
  CHECK(detect_step_structure(M) == MoreauStepStructure::lower_triangular);
  M(0, 2) = 1e-12 * 4.0;  // a real, if weak, coupling
  CHECK(detect_step_structure(M) == MoreauStepStructure::coupled);
  CHECK(detect_step_structure(Matrix::Constant(1, 1, 0.3)) == MoreauStepStructure::lower_triangular);
}

TEST_CASE("Plant + observer: M is lower triangular and substitution gives Newton's solution", "[moreau][step_solver]") {
  const LurePlantAndObserver joint = rotor_plant_and_observer();
  REQUIRE(joint.inclusion.map.dimension() == 2);
  for (double h : {1e-4, 1e-3, 1e-2}) {
    for (double theta : {1.0, 0.5}) {
      const MoreauStepOperator op = make_moreau_step_operator(joint.inclusion.system, h, theta);
      INFO("h = " << h << ", theta = " << theta << ", M =\n" << op.M);
      REQUIRE(op.structure == MoreauStepStructure::lower_triangular);
      REQUIRE(op.M(1, 0) != 0.0);  // the observer does see the plant's multiplier: a genuine substitution
      MoreauStepSolver solver(joint.inclusion.map, 50, 1e-13);
      std::mt19937 random(7);
      std::uniform_real_distribution<double> velocity(-0.2, 0.2), multiplier(-0.3, 0.3);
      for (int trial = 0; trial < 200; ++trial) {
        // Small v_free (both stuck), large ones (both slipping) and mixed.
        const double spread = trial % 3 == 0 ? 1e-3 : trial % 3 == 1 ? 1.0 : 20.0;
        Vector v_free(2), lambda0(2);
        v_free << spread * velocity(random), spread * velocity(random);
        lambda0 << multiplier(random), multiplier(random);
        require_same_solution(solver, op, v_free, lambda0);
      }
    }
  }
}

TEST_CASE("A random triangular M: substitution gives Newton's solution", "[moreau][step_solver]") {
  const models::PaperRotor rotor = models::paper_rotor();
  const LoopTransformation stribeck = loop_transform(rotor.inclusion());
  const DiagonalMap rho = DiagonalMap(std::vector<std::shared_ptr<const ScalarSetValuedMap>>{
      std::make_shared<const SignMap>(-0.4, 0.7), stribeck.inclusion.map.component_ptr(0), std::make_shared<const Saturation>(2.0, 1.0),
      std::make_shared<const DeadZone>(0.3, 2.0), std::make_shared<const SignMap>(-1.0, 1.0)});
  const int l = rho.dimension();
  std::mt19937 random(11);
  std::uniform_real_distribution<double> entry(-1.0, 1.0), diagonal(0.2, 2.0), spread(-3.0, 3.0);
  for (const bool lower : {true, false}) {
    for (int matrix = 0; matrix < 20; ++matrix) {
      MoreauStepOperator op;
      op.M = Matrix::Zero(l, l);
      for (int i = 0; i < l; ++i)
        for (int j = 0; j < l; ++j) {
          if (i == j) op.M(i, j) = diagonal(random);
          // Strictly diagonally dominant by rows, so the forced Newton's Jacobians stay regular.
          if ((lower && j < i) || (!lower && j > i)) op.M(i, j) = 0.15 * entry(random);
        }
      op.structure = detect_step_structure(op.M);
      INFO("M =\n" << op.M);
      REQUIRE(op.structure == (lower ? MoreauStepStructure::lower_triangular : MoreauStepStructure::upper_triangular));
      MoreauStepSolver solver(rho, 100, 1e-13);
      for (int trial = 0; trial < 20; ++trial) {
        Vector v_free(l);
        for (int i = 0; i < l; ++i) v_free[i] = spread(random) * (trial % 2 == 0 ? 0.1 : 1.0);
        require_same_solution(solver, op, v_free, Vector::Zero(l));
      }
    }
  }
}

TEST_CASE("A coupled M (l = 3) keeps the semismooth Newton, which converges", "[moreau][step_solver]") {
  // Three masses on springs, friction on each, G coupling the multipliers both ways.
  Matrix A = Matrix::Zero(6, 6), B = Matrix::Zero(6, 1), G = Matrix::Zero(6, 3), H = Matrix::Zero(3, 6);
  A.topRightCorner(3, 3).setIdentity();
  A.bottomLeftCorner(3, 3) << -2, 1, 0, 1, -2, 1, 0, 1, -2;
  A.bottomRightCorner(3, 3) = -0.1 * Matrix::Identity(3, 3);
  B(3, 0) = 1.0;
  G.bottomRows(3) << 1.0, 0.3, 0.0, 0.2, 1.0, 0.3, 0.0, 0.2, 1.0;
  H.rightCols(3).setIdentity();
  const LureSystem system{.A = A, .B = B, .C = Matrix::Zero(0, 6), .G = G, .H = H};
  const DiagonalMap rho = DiagonalMap::product(SignMap(-0.4, 0.4), SignMap(-0.3, 0.3), SignMap(-0.2, 0.2));
  const MoreauStepOperator op = make_moreau_step_operator(system, 1e-3, 1.0);
  INFO("M =\n" << op.M);
  REQUIRE(op.structure == MoreauStepStructure::coupled);

  MoreauStepSolver solver(rho, 50, 1e-12);
  Vector v_free(3), v(3), lambda = Vector::Zero(3);
  v_free << 0.5, -1e-5, 2e-4;  // one slipping, two held by their multipliers
  const MoreauStepSolverReport result = solver.solve(op, v_free, v, lambda);
  REQUIRE(result.converged);
  REQUIRE(result.iterations >= 1);  // Newton ran (a substitution reports exactly 1 and did not)
  REQUIRE(result.residual < 1e-11);
  REQUIRE((v - v_free + op.M * lambda).lpNorm<Eigen::Infinity>() < 1e-11);

  // Through the stepper: a run reports Newton iterations and small residuals.
  MoreauOptions options;
  options.h = 1e-3;
  options.t_end = 10.0;
  MoreauState state = make_moreau_state(LureInclusion{system, rho}, Vector::Zero(6), 0.0, [](double t, VectorRef u) { u[0] = 1.5 * std::sin(t); });
  HybridArc arc;
  const MoreauSummary summary = simulate_moreau(LureInclusion{system, rho}, state, options, arc);
  REQUIRE(summary.ok());
  // Warm-started from the previous multiplier, a step whose phase did not change often needs no
  // Newton iteration at all, so only some are counted.
  REQUIRE(summary.newton_iterations > 0);
  REQUIRE(summary.max_step_residual < 1e-9);
  REQUIRE(summary.jumps > 0);
}

TEST_CASE("Plant + observer runs by substitution agree with the same runs by Newton", "[moreau][step_solver]") {
  // The whole run: every step's substitution solution, fed to the next step, against Newton's.
  const LurePlantAndObserver joint = rotor_plant_and_observer();
  const models::PaperRotor rotor = models::paper_rotor();
  const MoreauStepOperator op = make_moreau_step_operator(joint.inclusion.system, 1e-3, 1.0);
  REQUIRE(op.structure == MoreauStepStructure::lower_triangular);
  MoreauStepSolver solver(joint.inclusion.map, 50, 1e-13);
  const Vector u = Vector::Constant(1, rotor.input_voltage);
  Vector z_sub = joint.stack(rotor.x0, rotor.xhat0), z_newton = z_sub;
  Vector lambda_sub = Vector::Zero(2), lambda_newton = Vector::Zero(2), v(2), v_free(2);
  long stuck_steps = 0;
  for (int k = 0; k < 5000; ++k) {
    for (const bool newton : {false, true}) {
      Vector& z = newton ? z_newton : z_sub;
      Vector& lambda = newton ? lambda_newton : lambda_sub;
      const Vector x_free = op.propagate * z + op.input_gain * u;
      v_free = joint.inclusion.system.H * x_free;
      REQUIRE(solver.solve(op, v_free, v, lambda, newton).converged);
      z = x_free - op.WG * lambda;
      if (!newton && (v[0] == 0.0 || v[1] == 0.0)) ++stuck_steps;
    }
    REQUIRE((z_sub - z_newton).lpNorm<Eigen::Infinity>() <= 1e-9 * (1.0 + z_sub.lpNorm<Eigen::Infinity>()));
  }
  REQUIRE(stuck_steps > 0);
  REQUIRE(stuck_steps < 5000);
}

TEST_CASE("The step operator's prediction, correction and stuck rows are the step's formulas", "[moreau][step_solver]") {
  // n = 3 takes the one-pass loops, n = 12 Eigen's products; both must be the formulas of
  // moreau_step_problem.hpp (to rounding) with the stuck velocity imposed exactly.
  for (const int n : {3, 12}) {
    INFO("n = " << n);
    std::mt19937 random(5 + n);
    std::uniform_real_distribution<double> entry(-1.0, 1.0);
    LureSystem system;
    system.A = Matrix::NullaryExpr(n, n, [&] { return entry(random); }) - 2.0 * Matrix::Identity(n, n);
    system.B = Matrix::NullaryExpr(n, 2, [&] { return entry(random); });
    system.C = Matrix::Zero(0, n);
    system.G = Matrix::Zero(n, 1);
    system.G(n - 1, 0) = 1.0;
    system.H = Matrix::Zero(1, n);
    system.H(0, n - 1) = 2.0;  // one state entry: its stuck value is imposed
    system.D = Matrix::Constant(1, 2, 0.25);
    const double h = 1e-2, theta = 0.75;
    const MoreauStepOperator op = make_moreau_step_operator(system, h, theta);
    REQUIRE(op.exact_entry == std::vector<Eigen::Index>{n - 1});
    const Matrix W = (Matrix::Identity(n, n) - h * theta * system.A).inverse();
    const Vector x = Vector::NullaryExpr(n, [&] { return entry(random); });
    const Vector u_theta = (Vector(2) << 0.3, -0.7).finished(), u_next = (Vector(2) << 0.5, 0.1).finished();
    Vector x_free(n), v_free(1), x_next(n);
    op.predict(system, x, u_theta, u_next, x_free, v_free);
    const Vector x_free_formula = W * ((Matrix::Identity(n, n) + h * (1.0 - theta) * system.A) * x + h * system.B * u_theta);
    CHECK((x_free - x_free_formula).lpNorm<Eigen::Infinity>() <= 1e-13);
    CHECK(std::abs(v_free[0] - (system.H * x_free_formula + system.D * u_next)[0]) <= 1e-13);

    MoreauStepSolver solver(SignMap(-1.0, 1.0));
    Vector v(1), lambda = Vector::Zero(1);
    const Vector v_stuck = Vector::Constant(1, 0.5 * op.M(0, 0));  // |v_free| < M: held at v = 0
    REQUIRE(solver.solve(op, v_stuck, v, lambda).converged);
    REQUIRE(v[0] == 0.0);
    op.correct(x_free, lambda, x_next);
    CHECK((x_next - (x_free - h * W * system.G * lambda)).lpNorm<Eigen::Infinity>() <= 1e-13);
    std::vector<int> regions(1);
    solver.map().regions(v, regions);
    op.impose_stuck(system, regions, v, u_next, x_next);
    CHECK(x_next[n - 1] == (0.0 - 0.25 * (u_next[0] + u_next[1])) / 2.0);  // v = H x + D u exactly on the point
  }
  CHECK_THROWS_AS(MoreauStepSolver(SignMap(-1.0, 1.0), 0), ArgumentError);
  CHECK(to_string(MoreauStepStructure::coupled) == "coupled");
}
