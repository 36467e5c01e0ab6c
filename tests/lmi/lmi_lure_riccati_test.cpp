// The passivity LMI (14) for given gains without an SDP (lure_riccati_certificate.hpp): the rotor
// against CSDP's own bisection, a passive system built with a known P, and gains for which no P
// can exist.
#include <catch2/catch.hpp>

#include <cmath>

#include "hysim/core/errors.hpp"
#include "hysim/core/lmi/eigen_checks.hpp"
#include "hysim/models/paper_rotor.hpp"
#include "hysim/models/random_systems.hpp"
#include "hysim/observers/lure_observer_design.hpp"
#include "hysim/observers/lure_riccati_certificate.hpp"

using namespace hysim;

namespace {

LureRiccatiOptions rotor_riccati_options(const models::PaperRotor& rotor) {
  LureRiccatiOptions o;
  o.loop_slope = LureDesignOptions::for_inclusion(rotor.inclusion()).loop_slope;
  return o;
}

}  // namespace

TEST_CASE("(14) by a Riccati inequality: the rotor's paper gains, certified, and CSDP's bisection within 1 %", "[lmi][lure_riccati]") {
  const models::PaperRotor rotor = models::paper_rotor();
  const LureRiccatiOptions options = rotor_riccati_options(rotor);
  const LureRiccatiCertificate c = certify_lure_gains(rotor.system(), rotor.paper_L, rotor.paper_K, options);
  INFO(c.brief_report());
  REQUIRE(c.ok());
  CHECK(c.design.certificate.equality_residual <= 1e-9);
  CHECK(c.alpha_feasible <= c.alpha_infeasible);
  CHECK(c.design.certificate.alpha >= 0.99 * c.alpha_feasible);
  LureDesignOptions sdp = LureDesignOptions::for_inclusion(rotor.inclusion());
  sdp.conditioning_bound = 1e6;
  const LureObserverDesign v = verify_lure_gains_rate(rotor.system(), rotor.paper_L, rotor.paper_K, sdp);
  INFO(v.brief_report());
  REQUIRE(v.ok());
  CHECK(std::abs(v.certificate.alpha - c.design.certificate.alpha) <= 0.01 * c.design.certificate.alpha);
}

TEST_CASE("(14) by a Riccati inequality: a passive system with a known P, n = 12, two multipliers", "[lmi][lure_riccati]") {
  double rate_with_identity = 0.0;
  const LureSystem s = models::random_passive_lure(12, 2, 3, &rate_with_identity);
  const Matrix L = Matrix::Zero(12, 1), K = Matrix::Zero(2, 1);
  const LureRiccatiCertificate c = certify_lure_gains(s, L, K);
  INFO(c.brief_report());
  REQUIRE(c.ok());
  // P = I certifies 2 lambda_min(R): the largest rate can only be larger.
  CHECK(c.design.certificate.alpha >= (1.0 - 2e-3) * rate_with_identity);
  LureDesignOptions sdp;
  sdp.conditioning_bound = 1e6;
  const LureObserverDesign v = verify_lure_gains_rate(s, L, K, sdp);
  INFO(v.brief_report());
  REQUIRE(v.ok());
  CHECK(std::abs(v.certificate.alpha - c.design.certificate.alpha) <= 0.01 * c.design.certificate.alpha);
}

TEST_CASE("(14) by a Riccati inequality: gains for which no P exists are named, bad input refused", "[lmi][lure_riccati]") {
  double rate = 0.0;
  const LureSystem s = models::random_passive_lure(6, 2, 5, &rate);
  const Matrix L = Matrix::Zero(6, 1);
  // H - K C = -G^T: G^T P G = -G^T G is negative definite.
  LureSystem flipped = s;
  flipped.H = -s.G.transpose();
  const LureRiccatiCertificate negative = certify_lure_gains(flipped, L, Matrix::Zero(2, 1));
  CHECK(negative.design.status == DesignStatus::infeasible);
  CHECK_THAT(negative.design.message, Catch::Contains("positive definite"));
  // (H - K C) G not symmetric.
  LureSystem skew = s;
  skew.H.row(0) += s.G.col(1).transpose();
  skew.H.row(1) -= 2.0 * s.G.col(0).transpose();
  const LureRiccatiCertificate asym = certify_lure_gains(skew, L, Matrix::Zero(2, 1));
  CHECK(asym.design.status == DesignStatus::infeasible);
  CHECK_THAT(asym.design.message, Catch::Contains("symmetric"));
  // An unstable closed loop.
  LureSystem unstable = s;
  unstable.A += 10.0 * Matrix::Identity(6, 6);
  CHECK_THAT(certify_lure_gains(unstable, L, Matrix::Zero(2, 1)).design.message, Catch::Contains("not Hurwitz"));
  CHECK_THROWS_AS(certify_lure_gains(s, Matrix::Zero(5, 1), Matrix::Zero(2, 1)), ArgumentError);
  CHECK_THROWS_AS(certify_lure_gains(s, L, Matrix::Constant(2, 1, std::nan(""))), ArgumentError);
  LureRiccatiOptions bad;
  bad.relative_tolerance = 0.0;
  CHECK_THROWS_AS(certify_lure_gains(s, L, Matrix::Zero(2, 1), bad), ArgumentError);
}
