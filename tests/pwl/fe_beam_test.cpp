// The full-order finite-element beam against the Euler-Bernoulli closed form, and its PWL structure.
#include <catch2/catch.hpp>

#include <cmath>

#include <Eigen/Eigenvalues>

#include "hysim/core/errors.hpp"
#include "hysim/core/lmi/eigen_checks.hpp"
#include "hysim/models/fe_beam.hpp"

using namespace hysim;
using namespace hysim::models;

TEST_CASE("fe_beam: the first eigenfrequencies match Euler-Bernoulli and converge at the Hermite rate", "[pwl][fe_beam]") {
  for (const BeamSupports supports : {BeamSupports::pinned_pinned, BeamSupports::clamped_clamped}) {
    FeBeamParameters p;
    p.supports = supports;
    p.elements = 56;
    const FeBeam fine = fe_beam(p);
    p.elements = 28;
    const FeBeam coarse = fe_beam(p);
    CHECK(fine.dof() == (supports == BeamSupports::pinned_pinned ? 112 : 110));
    const Vector f_fine = fine.free_frequencies_hz(5), f_coarse = coarse.free_frequencies_hz(5);
    for (int m = 1; m <= 5; ++m) {
      const double exact = euler_bernoulli_frequency_hz(p, m);
      const double e_fine = f_fine[m - 1] / exact - 1.0, e_coarse = f_coarse[m - 1] / exact - 1.0;
      INFO("supports " << static_cast<int>(supports) << ", mode " << m << ": " << f_fine[m - 1] << " Hz vs " << exact
                       << " Hz, relative errors " << e_coarse << " (28 elements), " << e_fine << " (56)");
      // The a-priori error of consistent-mass Hermite elements: (beta l)^4 / 1440 in frequency.
      const double EI = p.youngs_modulus_Pa * p.width_m * std::pow(p.thickness_m, 3) / 12.0;
      const double rhoA = p.density_kg_m3 * p.width_m * p.thickness_m;
      const double beta = std::sqrt(2.0 * M_PI * exact / std::sqrt(EI / rhoA));
      CHECK(std::abs(e_fine) <= 1.1 * std::pow(beta * p.length_m / 56.0, 4) / 1440.0);
      CHECK(std::abs(e_fine) < 1e-5);
      CHECK(e_fine >= -1e-12);  // a consistent-mass Rayleigh-Ritz model bounds from above
      // Halving the element length cuts the error by about 2^4 (Hermite cubics: O(l^4)).
      if (std::abs(e_coarse) > 1e-11) CHECK(e_coarse / e_fine > 10.0);
    }
  }
}

TEST_CASE("fe_beam: the 112-DOF beam is a continuous bimodal PWL system whose contact mode is stiffer", "[pwl][fe_beam]") {
  const FeBeam beam = fe_beam({});
  const BimodalPwlSystem s = beam.system();  // validate()s continuity across w_mid = 0
  CHECK(s.state_dim() == 224);
  CHECK(lmi::spectral_abscissa(s.A1) < 0.0);
  CHECK(lmi::spectral_abscissa(s.A2) < 0.0);
  // Rayleigh damping gives exactly the requested ratio in free modes 1 and 2.
  const Vector w = beam.free_frequencies_hz(2) * 2.0 * M_PI;
  for (int m = 0; m < 2; ++m) CHECK(beam.rayleigh_alpha / (2 * w[m]) + beam.rayleigh_beta * w[m] / 2 == Approx(0.01));
  // The modal reduction keeps the low frequencies of the full model in both modes.
  const BimodalPwlSystem r = beam.modal_reduction(6);
  CHECK(r.state_dim() == 12);
  // (|lambda| of a damped mode is its undamped frequency; the full model's are taken from the
  // symmetric generalised problems, which the badly scaled 224 x 224 A cannot give as accurately.)
  const auto slowest = [](const Matrix& A) { return A.eigenvalues().cwiseAbs().minCoeff(); };
  CHECK(slowest(r.A2) == Approx(w[0]).epsilon(1e-9));
  const Matrix K_contact = beam.K + beam.parameters.spring_stiffness_N_m * beam.h * beam.h.transpose();
  const double w1_contact = std::sqrt(Eigen::GeneralizedSelfAdjointEigenSolver<Matrix>(K_contact, beam.M).eigenvalues()[0]);
  CHECK(w1_contact > w[0]);
  // The spring couples the truncated modes in, so the reduced contact frequency differs a little.
  CHECK(slowest(r.A1) == Approx(w1_contact).epsilon(2e-2));
}

TEST_CASE("fe_beam: the mode shapes are the reduction's basis and lift its states to full order", "[pwl][fe_beam]") {
  const FeBeam beam = fe_beam({});
  const Matrix Phi = beam.mode_shapes(4);
  REQUIRE(Phi.rows() == beam.dof());
  REQUIRE(Phi.cols() == 4);
  CHECK((Phi.transpose() * beam.M * Phi - Matrix::Identity(4, 4)).norm() < 1e-10);
  const Vector w = beam.free_frequencies_hz(4) * 2.0 * M_PI;
  const Matrix K_modal = Phi.transpose() * beam.K * Phi;
  // The generalised eigenproblem spans lambda_max / lambda_1 ~ 1e12 (element modes at 5.9e7 1/s),
  // which limits the relative accuracy of the low eigenpairs: 2e-9 is what LAPACK-style solvers
  // give here, 1e-6 would still catch a wrong normalisation or basis by orders of magnitude.
  for (int m = 0; m < 4; ++m) CHECK(K_modal(m, m) == Approx(w[m] * w[m]).epsilon(1e-6));
  CHECK(std::abs(K_modal(0, 1)) < 1e-6 * K_modal(1, 1));
  // The reduction's sensor and contact rows are the full ones seen through Phi.
  const BimodalPwlSystem r = beam.modal_reduction(4);
  CHECK((r.H.head(4) - Phi.transpose() * beam.h).norm() < 1e-12 * beam.h.norm() * Phi.norm());
  CHECK((r.C.leftCols(4).transpose() - Phi.transpose() * beam.c).norm() < 1e-12 * beam.c.norm() * Phi.norm());
  CHECK_THROWS_WITH(beam.mode_shapes(0), Catch::Contains("modes = 0"));
  CHECK_THROWS_WITH(beam.mode_shapes(beam.dof() + 1), Catch::Contains("must be in 1.."));
}

TEST_CASE("fe_beam: bad parameters are refused by name", "[pwl][fe_beam][bad-input]") {
  FeBeamParameters p;
  p.elements = 7;
  CHECK_THROWS_WITH(fe_beam(p), Catch::Contains("elements = 7"));
  p = {};
  p.thickness_m = -1.0;
  CHECK_THROWS_WITH(fe_beam(p), Catch::Contains("thickness_m"));
  CHECK_THROWS_AS(fe_beam({}).modal_reduction(0), ArgumentError);
}
