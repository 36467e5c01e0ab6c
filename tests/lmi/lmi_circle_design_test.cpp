// The circle-criterion route to PWL observer certificates (pwl_circle_design.hpp) and the
// Riccati machinery under it (core/lmi/riccati.hpp), against closed forms, against CSDP on the
// same gain, and on systems where no certificate exists.
#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <vector>

#include "hysim/core/errors.hpp"
#include "hysim/core/lmi/eigen_checks.hpp"
#include "hysim/core/lmi/riccati.hpp"
#include "hysim/models/fe_beam.hpp"
#include "hysim/models/random_systems.hpp"
#include "hysim/observers/pwl_circle_design.hpp"
#include "hysim/observers/pwl_observer_design.hpp"

using namespace hysim;

namespace {

Matrix scalar(double v) { return Matrix::Constant(1, 1, v); }

// A continuous bimodal system: A1 = A2 + d H^T on H^T x <= 0, one output.
PwlSystem rank_one_system(const Matrix& A2, const Vector& d, const Vector& H, const Matrix& C) {
  PwlSystem s;
  s.A = {A2 + d * H.transpose(), A2};
  s.B = Matrix::Zero(A2.rows(), 0);
  s.C = C;
  s.boundaries = {PwlBoundary{0, 1, H}};
  return s;
}

}  // namespace

TEST_CASE("stabilizing_riccati_solution matches the scalar closed form and refuses an imaginary-axis Hamiltonian", "[lmi][riccati]") {
  // -2 a x + r x^2 + q = 0 with a = 2, r = 1, q = 3: x = a - sqrt(a^2 - r q) = 1, F + R x = -1.
  const lmi::RiccatiSolution s = lmi::stabilizing_riccati_solution(scalar(-2.0), scalar(1.0), scalar(3.0));
  REQUIRE(s.ok());
  CHECK(s.X(0, 0) == Approx(1.0).epsilon(1e-12));
  CHECK(s.closed_loop_abscissa == Approx(-1.0).epsilon(1e-10));
  CHECK_FALSE(lmi::has_imaginary_axis_eigenvalue(lmi::hamiltonian(scalar(-2.0), scalar(1.0), scalar(3.0))));
  // q = 5 > a^2 / r: the Hamiltonian's eigenvalues are +-i, and there is no real solution.
  CHECK(lmi::has_imaginary_axis_eigenvalue(lmi::hamiltonian(scalar(-2.0), scalar(1.0), scalar(5.0))));
  const lmi::RiccatiSolution none = lmi::stabilizing_riccati_solution(scalar(-2.0), scalar(1.0), scalar(5.0));
  CHECK_FALSE(none.ok());
  CHECK_FALSE(none.failure.empty());
  CHECK_THROWS_AS(lmi::hamiltonian(Matrix::Zero(2, 2), Matrix::Zero(3, 3), Matrix::Zero(2, 2)), ArgumentError);
  CHECK_THROWS_AS(lmi::hamiltonian(scalar(std::nan("")), scalar(1.0), scalar(1.0)), ArgumentError);
}

TEST_CASE("stabilizing_riccati_solution solves a 30-state equation to rounding", "[lmi][riccati]") {
  const PwlSystem s = models::random_rank_one_pwl(30, 7);
  const Matrix& F = s.A[1];
  const Vector b = s.boundaries.front().H;
  const Matrix R = 0.1 * b * b.transpose();
  const Matrix Q = s.C.transpose() * s.C + Matrix::Identity(30, 30);
  const lmi::RiccatiSolution r = lmi::stabilizing_riccati_solution(F, R, Q);
  REQUIRE(r.ok());
  const Matrix residual = F.transpose() * r.X + r.X * F + r.X * R * r.X + Q;
  CHECK(residual.norm() <= 1e-10 * (Q.norm() + 2.0 * F.norm() * r.X.norm() + R.norm() * r.X.squaredNorm()));
  CHECK((r.X - r.X.transpose()).norm() == 0.0);
  CHECK(lmi::spectral_abscissa(F + R * r.X) < 0.0);
  CHECK(lmi::min_eigenvalue(r.X) > 0.0);  // F Hurwitz and Q > 0
}

TEST_CASE("the circle design of the FE beam's 6-mode reduction is re-checked and agrees with CSDP on its gain", "[lmi][circle]") {
  const models::FeBeam beam = models::fe_beam();
  const PwlSystem plant = PwlSystem::from(beam.modal_reduction(6));
  const CircleObserverDesign d = design_pwl_observer_circle(plant);
  INFO(d.brief_report());
  REQUIRE(d.ok());
  REQUIRE(d.design.L.size() == 2);
  CHECK((d.design.L[0] - d.design.L[1]).norm() == 0.0);
  CHECK(d.design.certificate.alpha >= 0.99 * d.search.alpha_feasible);
  CHECK(d.search.alpha_feasible < d.search.alpha_infeasible);
  CHECK(d.search.alpha_infeasible <= d.search.alpha_feasible * (1.0 + 2e-3));
  // The re-check again, from the design's certificate alone and without the congruence scaling.
  const PwlCertificate again = check_pwl_certificate(plant, d.design);
  INFO(again.failure);
  CHECK(again.passed);
  CHECK(again.alpha == Approx(d.design.certificate.alpha).epsilon(1e-6));
  // CSDP's largest alpha for the same gain, by its own bisection.
  const PwlObserverDesign v = verify_pwl_gains_rate(plant, d.design.L);
  INFO(v.brief_report());
  REQUIRE(v.ok());
  CHECK(std::abs(v.certificate.alpha - d.design.certificate.alpha) <= 0.01 * v.certificate.alpha);
}

TEST_CASE("random rank-one PWL systems: the circle certificate agrees with CSDP at n = 8 and certifies n = 50", "[lmi][circle]") {
  for (unsigned seed : {1u, 2u}) {
    const PwlSystem plant = models::random_rank_one_pwl(8, seed);
    const CircleObserverDesign d = design_pwl_observer_circle(plant);
    INFO("seed " << seed << ": " << d.brief_report());
    REQUIRE(d.ok());
    // CSDP's P is normalised by I <= T'PT <= kappa I; the default kappa = 1e4 cuts off the
    // certificates near the largest alpha (seed 1: 3.31 against 3.57), so it is opened up here.
    PwlDesignOptions wide;
    wide.conditioning_bound = 1e8;
    const PwlObserverDesign v = verify_pwl_gains_rate(plant, d.design.L, wide);
    INFO(v.brief_report());
    REQUIRE(v.ok());
    CHECK(std::abs(v.certificate.alpha - d.design.certificate.alpha) <= 0.01 * v.certificate.alpha);
  }
  const PwlSystem large = models::random_rank_one_pwl(50, 3);
  const CircleObserverDesign d = design_pwl_observer_circle(large);
  INFO(d.brief_report());
  REQUIRE(d.ok());
  const PwlCertificate again = check_pwl_certificate(large, d.design);
  CHECK(again.passed);
  for (const PwlLmiCheck& block : again.lmis) CHECK(block.max_eigenvalue <= 1e-9 * block.scale);
}

TEST_CASE("no common Lyapunov matrix: the circle test and CSDP both say infeasible", "[lmi][circle]") {
  // A damped oscillator whose spring the second mode softens: both frozen modes are stable, but
  // G(s) = k / (s^2 + 0.1 s + 1) has Re G(j w) up to about 5 k = 2.5 > 1, so the circle criterion,
  // necessary and sufficient for a common P here, fails with L = 0.
  Matrix A2(2, 2);
  A2 << 0.0, 1.0, -1.0, -0.1;
  const Vector d = (Vector(2) << 0.0, 0.5).finished();
  const Vector H = (Vector(2) << 1.0, 0.0).finished();
  const PwlSystem plant = rank_one_system(A2, d, H, (Matrix(1, 2) << 1.0, 0.0).finished());
  REQUIRE(lmi::spectral_abscissa(plant.A[0]) < 0.0);
  REQUIRE(lmi::spectral_abscissa(plant.A[1]) < 0.0);
  const Matrix zero = Matrix::Zero(2, 1);
  const CircleObserverDesign c = certify_common_gain(plant, zero);
  INFO(c.brief_report());
  CHECK(c.design.status == DesignStatus::infeasible);
  CHECK_THAT(c.design.message, Catch::Contains("circle criterion violated"));
  const PwlObserverDesign v = verify_pwl_gains_rate(plant, {zero, zero});
  INFO(v.brief_report());
  CHECK_FALSE(v.ok());
  // A frozen mode that is itself unstable is named as the reason.
  const PwlSystem unstable = rank_one_system(A2, (Vector(2) << 0.0, 2.0).finished(), H, (Matrix(1, 2) << 1.0, 0.0).finished());
  const CircleObserverDesign u = certify_common_gain(unstable, zero);
  CHECK(u.design.status == DesignStatus::infeasible);
  CHECK_THAT(u.design.message, Catch::Contains("not Hurwitz"));
}

TEST_CASE("the circle design refuses what it cannot treat", "[lmi][circle]") {
  const PwlSystem plant = models::random_rank_one_pwl(4, 5);
  CHECK_THROWS_AS(certify_common_gain(plant, Matrix::Zero(3, 1)), ArgumentError);
  CHECK_THROWS_AS(certify_common_gain(plant, Matrix::Constant(4, 1, std::nan(""))), ArgumentError);
  CircleDesignOptions bad;
  bad.gain_weight = -1.0;
  CHECK_THROWS_AS(design_pwl_observer_circle(plant, bad), ArgumentError);
  PwlSystem three = plant;
  three.A.push_back(plant.A[1]);
  three.boundaries.push_back(PwlBoundary{1, 2, plant.boundaries.front().H});
  CHECK_THROWS_AS(design_pwl_observer_circle(three), ModelError);
}

TEST_CASE("the FE beam's 24-mode reduction is certified in the eigen-basis, where its own coordinates leave P singular", "[lmi][circle]") {
  const models::FeBeam beam = models::fe_beam();
  const PwlSystem plant = PwlSystem::from(beam.modal_reduction(24));
  const CircleObserverDesign d = design_pwl_observer_circle(plant);
  INFO(d.brief_report());
  REQUIRE(d.ok());
  REQUIRE(d.basis.rows() == 48);
  CHECK(d.similarity_residual < 1e-12);
  CHECK(d.design.certificate.alpha >= 0.999 * d.search.alpha_feasible);
  // The certificate is that of the plant in z = V^-1 x: re-checked from in_basis and V^-1 L.
  const PwlSystem z = in_basis(plant, d.basis);
  const Matrix Lz = d.basis.partialPivLu().solve(d.design.L.front());
  std::vector<double> lambdas;
  for (const PwlLmiCheck& block : d.design.certificate.lmis) lambdas.push_back(block.lambda);
  const PwlCertificate again = check_pwl_certificate(z, {Lz, Lz}, d.design.certificate.P, lambdas, std::numeric_limits<double>::infinity(),
                                                     1e-9, d.design.state_scaling);
  INFO(again.failure);
  CHECK(again.passed);
  CHECK(again.alpha == Approx(d.design.certificate.alpha).epsilon(1e-9));
  // e = V z: the bound on e'e carries cond(V)^2.
  CHECK(d.design.bound.prefactor >= d.basis_condition * d.basis_condition);
  // In the plant's own coordinates alone the rate has to be backed off to make P representable.
  CircleDesignOptions own;
  own.eigen_basis = false;
  const CircleObserverDesign b = design_pwl_observer_circle(plant, own);
  INFO(b.brief_report());
  CHECK(b.basis.size() == 0);
  if (b.ok()) CHECK(b.design.certificate.alpha < 0.995 * d.design.certificate.alpha);
  CHECK_THROWS_AS(in_basis(plant, Matrix::Zero(48, 48)), ArgumentError);
  CHECK_THROWS_AS(in_basis(plant, Matrix::Identity(3, 3)), ArgumentError);
}

TEST_CASE("a two-mass contact whose sensor sees the contact weakly: the gain weight is raised until a common gain exists", "[lmi][circle]") {
  // Masses 1 and 2 coupled by a spring, mass 1 against a one-sided spring (mode 1: q1 <= 0), the
  // position of mass 2 measured. With the default gain weight the filter Riccati equation has no
  // solution; ten times more injection gives a certified gain.
  Matrix A2(4, 4);
  const double k = 100.0, c = 0.4, contact = 2000.0;
  A2 << 0, 0, 1, 0, 0, 0, 0, 1, -2 * k, k, -2 * c, c, k, -k, c, -c;
  const Vector H = (Vector(4) << 1, 0, 0, 0).finished();
  const Vector d = (Vector(4) << 0, 0, -contact, 0).finished();
  const PwlSystem plant = rank_one_system(A2, d, H, (Matrix(1, 4) << 0, 1, 0, 0).finished());
  const CircleObserverDesign g = design_pwl_observer_circle(plant);
  INFO(g.brief_report());
  REQUIRE(g.ok());
  CHECK(g.gain_weight_used >= 2000.0);
  CHECK(check_pwl_certificate(plant, g.design).passed);
  // Without injection no common P exists: the frozen modes are stable, the circle criterion is not met.
  const CircleObserverDesign none = certify_common_gain(plant, Matrix::Zero(4, 1));
  CHECK(none.design.status == DesignStatus::infeasible);
  CHECK_THAT(none.design.message, Catch::Contains("circle criterion violated"));
}

TEST_CASE("the random test systems are reproducible and refuse impossible sizes", "[lmi][circle]") {
  const PwlSystem a = models::random_rank_one_pwl(10, 42), b = models::random_rank_one_pwl(10, 42);
  CHECK((a.A[0] - b.A[0]).norm() == 0.0);
  CHECK(lmi::spectral_abscissa(a.A[1]) == Approx(-0.5).epsilon(1e-9));
  CHECK(((a.A[0] - a.A[1]) - (a.A[0] - a.A[1]) * a.boundaries.front().H * a.boundaries.front().H.transpose()).norm() < 1e-12);
  const PwlSystem none = models::pwl_without_common_lyapunov(10, 42);
  CHECK(lmi::spectral_abscissa(none.A[0]) < 0.0);
  CHECK(lmi::spectral_abscissa(none.A[1]) < 0.0);
  CHECK_THROWS_AS(models::random_rank_one_pwl(0, 1), ArgumentError);
  CHECK_THROWS_AS(models::random_rank_one_pwl(3, 1, -1.0), ArgumentError);
  CHECK_THROWS_AS(models::pwl_without_common_lyapunov(1, 1), ArgumentError);
  CHECK_THROWS_AS(models::random_passive_lure(3, 4, 1), ArgumentError);
}

TEST_CASE("a target alpha gives a slower design whose certified rate is at least the target", "[lmi][circle]") {
  const PwlSystem plant = PwlSystem::from(models::fe_beam().modal_reduction(6));
  CircleDesignOptions options;
  options.target_alpha = 5.0;
  const CircleObserverDesign slow = design_pwl_observer_circle(plant, options);
  INFO(slow.brief_report());
  REQUIRE(slow.ok());
  CHECK(slow.design.certificate.alpha >= 5.0 * (1.0 - 1e-3));
  CHECK(slow.design.certificate.alpha < design_pwl_observer_circle(plant).design.certificate.alpha);
  options.target_alpha = -1.0;
  CHECK_THROWS_AS(design_pwl_observer_circle(plant, options), ArgumentError);
}
