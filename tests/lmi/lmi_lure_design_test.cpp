// LMI design and verification of the Lur'e observer (Theorem II.2, LMI (14)) for the paper's
// rotor and for small systems whose answers are known.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "hysim/core/errors.hpp"
#include "hysim/core/input.hpp"
#include "hysim/core/set_valued/loop_transformation.hpp"
#include "hysim/core/set_valued/stribeck_friction.hpp"
#include "hysim/models/paper_rotor.hpp"
#include "hysim/observers/lure_observer_design.hpp"
#include "hysim/solvers/moreau.hpp"
#include "independent_lmi_checks.hpp"
#include "observer_simulation.hpp"

using namespace hysim;
namespace check = hysim::lmi_test;

namespace {

// The loop transformation from the friction law (18) itself: m is its steepest descent (-0.020862),
// not the paper's -0.02, which leaves the transformed law non-monotone (refused below).
const LoopTransformation& rotor_loop(const models::PaperRotor& rotor) {
  static const LoopTransformation loop = loop_transform(rotor.inclusion());
  return loop;
}
double law_m(const models::PaperRotor& rotor) { return rotor_loop(rotor).m[0]; }

LureDesignOptions rotor_options(const models::PaperRotor& rotor) {
  LureDesignOptions options;
  options.loop_slope = law_m(rotor);
  options.map_min_slope = rotor_loop(rotor).original[0].most_negative_slope;
  return options;
}

// Table I turned into A_tilde, C, G, H once more, independently of the model code.
struct RotorData {
  Matrix A_tilde, C, G, H;
};
RotorData rotor_data(const models::PaperRotor& rotor) {
  const auto& p = rotor.parameters;
  RotorData d;
  d.A_tilde = (Matrix(3, 3) << 0, 1, -1, -p.k_theta / p.J_u, -p.b_up / p.J_u, 0, p.k_theta / p.J_l, 0, -law_m(rotor) / p.J_l).finished();
  d.C = (Matrix(1, 3) << 1, 0, 0).finished();
  d.G = (Matrix(3, 1) << 0, 0, 1 / p.J_l).finished();
  d.H = (Matrix(1, 3) << 0, 0, 1).finished();
  return d;
}

// Checks (14) from scratch, eigenvalues by Eigen directly (independent_lmi_checks.hpp): P > 0,
// Q = -((A~ - LC)'P + P(A~ - LC)) >= nu I, G'P = H - KC, each to the rounding of forming it.
// `variables`: the SDP's decision variables, through which it imposed the equality.
check::LureLmi14 require_strictly_passive(const RotorData& r, const Matrix& L, const Matrix& K, const Matrix& P, double nu, int variables) {
  const check::LureLmi14 lmi(r.A_tilde, L, r.C, r.G, r.H, K, P);
  CHECK(check::min_eigenvalue(P) > check::eigensolver_error(P));
  CHECK(nu > 0.0);
  INFO("lambda_min(Q) = " << lmi.nu() << " +- " << lmi.Q_error << ", nu = " << nu);
  CHECK(lmi.nu() >= nu - lmi.Q_error);
  INFO("equality residual " << lmi.equality_residual << ", bound " << lmi.equality_bound(variables, r.G, P, K));
  CHECK(lmi.equality_residual <= lmi.equality_bound(variables, r.G, P, K));
  return lmi;
}

// A smooth, strictly increasing stand-in for the loop-transformed friction map: Theorem II.2 holds
// for every monotone map, and a single-valued one keeps the test's RK4 accurate.
double monotone_map(double v) { return 0.3 * std::tanh(4.0 * v) + 0.05 * v; }

}  // namespace

TEST_CASE("lmi: the paper's rotor gains L, K are checked against (14) and the verdict carries its margin", "[lmi][lure][paper]") {
  const auto rotor = models::paper_rotor();
  const LureObserverDesign v = verify_lure_gains(rotor.system(), rotor.paper_L, rotor.paper_K, rotor_options(rotor));
  INFO(v.brief_report());
  REQUIRE(v.verification);
  // The verdict: at the law's own slope the paper's L, K pass (14), with the margin the README
  // quotes (nu = 0.0903, alpha = 0.373 1/s).
  REQUIRE(v.status == DesignStatus::certified);
  REQUIRE(v.solver.usable());
  CHECK(v.certificate.nu == Approx(v.certificate.lambda_min_Q));
  const RotorData r = rotor_data(rotor);
  const Matrix& P = v.certificate.P;
  const check::LureLmi14 lmi = require_strictly_passive(r, rotor.paper_L, rotor.paper_K, P, v.certificate.nu, v.solver.variables_given);
  // nu recomputed from the returned P is the reported one, to the rounding of Q (~1e-15 here).
  CHECK(std::abs(lmi.nu() - v.certificate.nu) <= lmi.Q_error);
  // README: nu = lambda_min(Q) = 0.0903, three significant digits: in [0.09025, 0.09035).
  CHECK(lmi.nu() >= 0.09025);
  CHECK(lmi.nu() < 0.09035);
  // The equality G'P = H - KC pins the last row of P: P31 = -K/g, P32 = 0, P33 = 1/g.
  const double g = 1.0 / rotor.parameters.J_l;
  CHECK(P(2, 2) == Approx(1.0 / g).epsilon(1e-9));
  CHECK(P(2, 0) == Approx(-rotor.paper_K(0, 0) / g).epsilon(1e-9));
  CHECK(std::abs(P(2, 1)) < 1e-12);

  // (12) as printed decays at lambda_min(Q)/lambda_min(P). V = e'Pe supports alpha, the smallest
  // generalised eigenvalue of (Q, P) (Vdot = -e'Qe <= -alpha V), at least lambda_min(Q)/lambda_max(P)
  // and at most lambda_min(Q)/lambda_min(P): e'e(t) <= cond(P) e'e(0) exp(-alpha t). All recomputed
  // here from the returned P by Eigen's solvers; the bound uses the corrected rate.
  const double q_min = lmi.nu();
  const double p_min = check::min_eigenvalue(P), p_max = check::max_eigenvalue(P);
  const double printed = q_min / p_min;
  // The rounding of a ratio of two eigenvalues, each off by at most its bound.
  const double printed_error = printed * (lmi.Q_error / q_min + check::eigensolver_error(P) / p_min);
  CHECK(std::abs(v.certificate.paper_eq12_rate - printed) <= printed_error);
  // README: "not nu / lambda_min(P) = 3.36 1/s": three digits, [3.355, 3.365).
  CHECK(printed >= 3.355);
  CHECK(printed < 3.365);
  const double alpha = lmi.alpha(P);
  INFO("alpha recomputed " << alpha << " +- " << lmi.alpha_error(P) << ", reported " << v.bound.rate);
  CHECK(std::abs(v.bound.rate - alpha) <= lmi.alpha_error(P));
  // README: "the rate the certificate supports is alpha = 0.373 1/s": three digits, [0.3725, 0.3735)
  // (the certificate's value, 0.37253, is 2.7e-5 inside; its recomputation is good to ~1e-13).
  CHECK(alpha >= 0.3725);
  CHECK(alpha < 0.3735);
  CHECK(alpha >= q_min / p_max);
  CHECK(alpha <= printed);
  CHECK(v.bound.rate < v.certificate.paper_eq12_rate / 5.0);  // P is far from a multiple of I
  CHECK(v.bound.prefactor == Approx(p_max / p_min).epsilon(1e-6));
}

TEST_CASE("lmi: the paper's m = -0.02 leaves friction law (18) non-monotone and is refused", "[lmi][lure][paper][bad-input]") {
  const auto rotor = models::paper_rotor();
  const double steepest = rotor_loop(rotor).original[0].most_negative_slope;
  // The law's own steepest descent, recomputed from (18) as printed: for v > 0,
  // d/dv (1 - 2/(1 + e^(w v))) = 2 w e^(w v) / (1 + e^(w v))^2, on a grid of 1e-5 rad/s up to 2 rad/s.
  const auto& p = rotor.parameters;
  const auto sigmoid_slope = [](double w, double v) { const double e = std::exp(w * v); return 2.0 * w * e / ((1.0 + e) * (1.0 + e)); };
  double grid_min = 0.0;
  for (int i = 1; i <= 200000; ++i) {
    const double v = 1e-5 * i;
    grid_min = std::min(grid_min, p.T_1 * sigmoid_slope(p.w_1, v) + p.T_2 * sigmoid_slope(p.w_2, v) + p.b_l);
  }
  double grid_at = 0.0;
  for (int i = 1; i <= 200000; ++i) {
    const double v = 1e-5 * i;
    if (p.T_1 * sigmoid_slope(p.w_1, v) + p.T_2 * sigmoid_slope(p.w_2, v) + p.b_l == grid_min) grid_at = v;
  }
  CHECK(steepest == Approx(grid_min).epsilon(1e-6));
  CHECK(steepest < rotor.loop_slope);  // steeper than the paper's m
  CHECK(grid_min < rotor.loop_slope);  // and so says (18) as printed: T(v) - (-0.02) v decreases somewhere
  // README: "the most negative slope of (18) with Table I is -0.02086 (at |v| = 1.337 rad/s)" and
  // "the time-stepper applies m = -0.020862". Each held to its rounding interval: the slope to four
  // digits, [-0.020865, -0.020855); the place to four, [1.3365, 1.3375) (the grid's 1e-5 and the
  // library's root-finding are both far finer); m to five, [-0.0208625, -0.0208615), and m is the
  // slope less the loop transformation's documented margin, 1e-6 max(1, |slope|).
  const double at = std::abs(rotor_loop(rotor).original[0].at);
  INFO("steepest slope " << steepest << " at |v| = " << at << " (grid: " << grid_min << " at " << grid_at << "), m = " << law_m(rotor));
  for (const double slope : {steepest, grid_min}) {
    CHECK(slope >= -0.020865);
    CHECK(slope < -0.020855);
  }
  for (const double v : {at, grid_at}) {
    CHECK(v >= 1.3365);
    CHECK(v < 1.3375);
  }
  CHECK(law_m(rotor) >= -0.0208625);
  CHECK(law_m(rotor) < -0.0208615);
  CHECK(law_m(rotor) == Approx(steepest - 1e-6).epsilon(1e-12));
  LureDesignOptions options;
  options.loop_slope = rotor.loop_slope;  // -0.02
  options.map_min_slope = steepest;
  const LureObserverDesign d = design_lure_observer(rotor.system(), options);
  CHECK(d.status == DesignStatus::not_monotone);
  CHECK(d.L.size() == 0);
  const LureObserverDesign v = verify_lure_gains(rotor.system(), rotor.paper_L, rotor.paper_K, options);
  CHECK(v.status == DesignStatus::not_monotone);
  CHECK_FALSE(v.ok());
}

TEST_CASE("lmi: synthesised rotor gains are certified, Hurwitz, and make the triple strictly passive", "[lmi][lure][paper]") {
  const auto rotor = models::paper_rotor();
  const LureObserverDesign d = design_lure_observer(rotor.system(), rotor_options(rotor));
  INFO(d.brief_report());
  REQUIRE(d.status == DesignStatus::certified);
  REQUIRE(d.solver.status == SdpStatus::solved);
  const RotorData r = rotor_data(rotor);
  CHECK((d.A_tilde - r.A_tilde).cwiseAbs().maxCoeff() < 1e-12);
  CHECK(Eigen::EigenSolver<Matrix>(r.A_tilde - d.L * r.C, false).eigenvalues().real().maxCoeff() < 0.0);
  require_strictly_passive(r, d.L, d.K, d.certificate.P, d.certificate.nu, d.solver.variables_given);
  CHECK(d.gain_norm_L == Approx(Eigen::JacobiSVD<Matrix>(d.L).singularValues()(0)));
  CHECK(d.bound.rate >= d.certificate.lambda_min_Q / d.certificate.lambda_max_P * (1.0 - 1e-9));
}

TEST_CASE("lmi: with synthesised rotor gains the error obeys the certificate's bound for a monotone map", "[lmi][lure][simulation]") {
  const auto rotor = models::paper_rotor();
  const LureSystem s = rotor.system();
  const LureObserverDesign d = design_lure_observer(s, rotor_options(rotor));
  REQUIRE(d.ok());
  const Matrix At = d.A_tilde;
  const Matrix L = d.L, K = d.K;
  const double u = rotor.input_voltage;
  const test::Field pair = [&](double, const Vector& z) {
    const Vector x = z.head(3), xh = z.tail(3);
    const double y = (s.C * x)(0, 0);
    Vector dz(6);
    dz.head(3) = At * x + s.B.col(0) * u - s.G.col(0) * monotone_map((s.H * x)(0, 0));
    dz.tail(3) = (At - L * s.C) * xh - s.G.col(0) * monotone_map(((s.H - K * s.C) * xh)(0, 0) + K(0, 0) * y) + L.col(0) * y + s.B.col(0) * u;
    return dz;
  };
  Vector z0(6);
  z0 << rotor.x0, rotor.xhat0;
  const double e0 = (rotor.x0 - rotor.xhat0).squaredNorm();
  double V_prev = -1.0, worst_increase = 0.0, worst_ratio = 0.0, final_error = 0.0;
  test::rk4(pair, z0, 10.0, 200000, [&](double t, const Vector& z) {
    const Vector e = z.head(3) - z.tail(3);
    const double V = e.dot(d.certificate.P * e);
    if (V_prev >= 0.0) worst_increase = std::max(worst_increase, V - V_prev);  // V(0) is O(1)
    V_prev = V;
    // Below ~1e-20 e'e(0) the error is rounding of x - xhat, not dynamics: the bound is checked above that floor.
    worst_ratio = std::max(worst_ratio, e.squaredNorm() / (d.bound.squared_error_bound(e0, t) + 1e-20 * e0));
    final_error = e.squaredNorm();
  });
  INFO("final e'e = " << final_error << ", bound " << d.bound.squared_error_bound(e0, 10.0));
  CHECK(worst_increase <= 1e-10);
  CHECK(worst_ratio <= 1.0 + 1e-9);
  CHECK(final_error < 1e-3 * e0);
}

TEST_CASE("lmi: the rotor's decay objective beats the nu-maximising design on alpha, and the paper's gains", "[lmi][lure]") {
  const auto rotor = models::paper_rotor();
  LureDesignOptions by_nu = rotor_options(rotor);
  by_nu.objective = DesignObjective::max_mu;
  const LureObserverDesign nu_design = design_lure_observer(rotor.system(), by_nu);
  const LureObserverDesign rate_design = design_lure_observer(rotor.system(), rotor_options(rotor));
  INFO(nu_design.brief_report() << "\n" << rate_design.brief_report());
  REQUIRE(nu_design.ok());
  REQUIRE(rate_design.ok());
  CHECK(rate_design.certificate.alpha >= nu_design.certificate.alpha * (1.0 - 2e-3));
  CHECK(rate_design.bound.rate == Approx(rate_design.certificate.alpha));
}

TEST_CASE("lmi: the non-monotone friction map without loop transformation is refused as not monotone", "[lmi][lure][bad-input]") {
  const auto rotor = models::paper_rotor();
  LureDesignOptions options;
  options.map_min_slope = rotor_loop(rotor).original[0].most_negative_slope;  // slope -0.0209, but no loop transformation (m = 0)
  const LureObserverDesign d = design_lure_observer(rotor.system(), options);
  CHECK(d.status == DesignStatus::not_monotone);
  CHECK_THAT(d.message, Catch::Contains("-0.0208") && Catch::Contains("loop transformation"));
  CHECK(d.L.size() == 0);
  const LureObserverDesign v = verify_lure_gains(rotor.system(), rotor.paper_L, rotor.paper_K, options);
  CHECK(v.status == DesignStatus::not_monotone);
}

TEST_CASE("lmi: a Lur'e system with an unstable unobservable mode is not detectable", "[lmi][lure][bad-input]") {
  LureSystem s;
  s.A = (Matrix(2, 2) << 0.5, 0.0, 0.0, -1.0).finished();
  s.B = Matrix::Zero(2, 1);
  s.C = (Matrix(1, 2) << 0.0, 1.0).finished();
  s.G = (Matrix(2, 1) << 0.0, 1.0).finished();
  s.H = (Matrix(1, 2) << 0.0, 1.0).finished();
  const LureObserverDesign d = design_lure_observer(s);
  CHECK(d.status == DesignStatus::not_detectable);
  CHECK_THAT(d.message, Catch::Contains("eigenvalue 0.5"));
}

TEST_CASE("lmi: gains that cannot satisfy (14) are reported infeasible, with the solver's verdict", "[lmi][lure][bad-input]") {
  // L = 0, K = 0 on the loop-transformed rotor: A_tilde has a positive diagonal entry in x3 and
  // G'P = H pins P's last row, so no P makes (14) hold.
  const auto rotor = models::paper_rotor();
  const LureObserverDesign v = verify_lure_gains(rotor.system(), Matrix::Zero(3, 1), Matrix::Zero(1, 1), rotor_options(rotor));
  INFO(v.brief_report());
  CHECK(v.status == DesignStatus::infeasible);
  CHECK_FALSE(v.ok());
}

TEST_CASE("lmi: malformed Lur'e input is refused with the culprit named", "[lmi][lure][bad-input]") {
  const auto rotor = models::paper_rotor();
  const LureSystem s = rotor.system();
  CHECK_THROWS_WITH(verify_lure_gains(s, Matrix::Ones(2, 1), rotor.paper_K), Catch::Contains("L is 2x1"));
  CHECK_THROWS_WITH(verify_lure_gains(s, rotor.paper_L, Matrix::Ones(2, 1)), Catch::Contains("K is 2x1"));
  LureSystem broken = s;
  broken.H = Matrix::Ones(1, 2);
  CHECK_THROWS_AS(design_lure_observer(broken), ModelError);
  LureDesignOptions bad;
  bad.gain_bound = 0.0;
  CHECK_THAT(bad.validate(), Catch::Contains("gain_bound"));
  CHECK(LureDesignOptions{}.validate().empty());
}

TEST_CASE("lmi: for the rotor, min_gain with a fixed nu gives smaller gains than max_mu", "[lmi][lure]") {
  const auto rotor = models::paper_rotor();
  LureDesignOptions by_nu = rotor_options(rotor);
  by_nu.objective = DesignObjective::max_mu;
  const LureObserverDesign fast = design_lure_observer(rotor.system(), by_nu);
  REQUIRE(fast.ok());
  LureDesignOptions small = rotor_options(rotor);
  small.objective = DesignObjective::min_gain;
  small.nu = 0.25 * fast.certificate.nu;
  const LureObserverDesign slow = design_lure_observer(rotor.system(), small);
  INFO(fast.brief_report() << "\n" << slow.brief_report());
  REQUIRE(slow.ok());
  CHECK(slow.certificate.nu >= small.nu);
  CHECK(slow.gain_norm_L < fast.gain_norm_L);
}

TEST_CASE("lmi: the independent re-check rejects a Lur'e certificate that breaks G'P = H - KC", "[lmi][lure]") {
  const auto rotor = models::paper_rotor();
  const LureObserverDesign d = design_lure_observer(rotor.system(), rotor_options(rotor));
  REQUIRE(d.ok());
  const LureCertificate same = check_lure_certificate(rotor.system(), law_m(rotor), d.L, d.K, d.certificate.P, d.certificate.nu);
  CHECK(same.passed);
  Matrix P = d.certificate.P;
  P(2, 2) *= 1.01;  // still positive definite, but G'P no longer equals H - K C
  const LureCertificate broken = check_lure_certificate(rotor.system(), law_m(rotor), d.L, d.K, P, d.certificate.nu);
  CHECK_FALSE(broken.passed);
  CHECK(broken.equality_residual > 1e-3);
  CHECK_THAT(broken.failure, Catch::Contains("G'P = H - KC"));
  // The paper's L with the synthesised K: the equality pins P's last row to the K it was made for.
  const LureCertificate mixed = check_lure_certificate(rotor.system(), law_m(rotor), d.L, rotor.paper_K, d.certificate.P, d.certificate.nu);
  CHECK_FALSE(mixed.passed);
}

namespace {

// Plant (19) and observer (10) as one Lur'e system z = [x; xhat] with l = 2:
//   zdot in [A~ 0; L C  A~ - L C] z + [B; B] u - diag(G, G) rho~([H 0; K C  H - K C] z),
// rho~ the loop-transformed friction law in both components. Backward Euler on this inclusion
// keeps |e|_P non-increasing exactly: (I - h A_cl) e+ + h G (w - what) = e and monotonicity give
// |e+|_P^2 <= e+' P e, and with Q: V+ <= V / (1 + h alpha), the discrete form of the bound.
LureSystem plant_and_observer(const LureSystem& loop, const Matrix& L, const Matrix& K) {
  const Matrix& A = loop.A;
  const Matrix& C = loop.C;
  LureSystem z;
  z.A = Matrix::Zero(6, 6);
  z.A.topLeftCorner(3, 3) = A;
  z.A.bottomLeftCorner(3, 3) = L * C;
  z.A.bottomRightCorner(3, 3) = A - L * C;
  z.B = Matrix::Zero(6, 1);
  z.B << loop.B, loop.B;
  z.C = Matrix::Zero(1, 6);
  z.C.leftCols(3) = C;
  z.G = Matrix::Zero(6, 2);
  z.G.block(0, 0, 3, 1) = loop.G;
  z.G.block(3, 1, 3, 1) = loop.G;
  z.H = Matrix::Zero(2, 6);
  z.H.block(0, 0, 1, 3) = loop.H;
  z.H.block(1, 0, 1, 3) = K * C;
  z.H.block(1, 3, 1, 3) = loop.H - K * C;
  return z;
}

}  // namespace

TEST_CASE("lmi: with the set-valued friction law (18), plant and observer by Moreau time-stepping obey the certificate",
          "[lmi][lure][simulation][moreau]") {
  const auto rotor = models::paper_rotor();
  const LureSystem plant = rotor.system();
  const LoopTransformation loop = loop_transform(LureInclusion{plant, DiagonalMap(StribeckFriction(rotor.friction()))});
  REQUIRE(loop.monotone());
  LureDesignOptions options;
  options.loop_slope = loop.m[0];
  options.map_min_slope = loop.original[0].most_negative_slope;
  // The options every caller takes from the map are these, to the bit.
  const LureDesignOptions from_map = LureDesignOptions::for_inclusion(LureInclusion{plant, DiagonalMap(StribeckFriction(rotor.friction()))});
  CHECK(from_map.loop_slope == options.loop_slope);
  CHECK(from_map.map_min_slope == options.map_min_slope);
  const LureObserverDesign designs[] = {design_lure_observer(plant, options),
                                        verify_lure_gains(plant, rotor.paper_L, rotor.paper_K, options)};
  for (const LureObserverDesign& d : designs) {
    REQUIRE(d.ok());
    const LureSystem joint = plant_and_observer(loop.inclusion.system, d.L, d.K);
    const DiagonalMap both(std::vector<std::shared_ptr<const ScalarSetValuedMap>>{loop.inclusion.map.component_ptr(0),
                                                                                  loop.inclusion.map.component_ptr(0)});
    Vector z0(6);
    z0 << rotor.x0, rotor.xhat0;
    MoreauState state = make_moreau_state(LureInclusion{joint, both}, z0, 0.0, constant_input(Vector::Constant(1, rotor.input_voltage)));
    MoreauOptions opt;
    opt.h = 1e-3;
    opt.t_end = 10.0;
    HybridArc arc;
    const MoreauSummary run = simulate_moreau(LureInclusion{joint, both}, state, opt, arc);
    REQUIRE(run.ok());
    CHECK(run.stick_steps > 0);  // the plant does stick: the set-valued part is exercised

    const Matrix& P = d.certificate.P;
    const double e0 = (rotor.x0 - rotor.xhat0).squaredNorm();
    const double alpha = d.bound.rate;
    const Vector e_start = rotor.x0 - rotor.xhat0;
    const double V0 = e_start.dot(P * e_start);
    double V_prev = -1.0, worst_increase = 0.0, worst_ratio = 0.0;
    // Fixed sizes: GCC 12 sees a partial packet load in the dynamic-size e.dot(P e) once this file
    // is compiled with others in a unity batch (-Warray-bounds, a false positive).
    const Eigen::Matrix3d P3 = P;
    for (std::size_t i = 0; i < arc.size(); ++i) {
      const Vector z = arc.state(i);
      const Eigen::Vector3d e = z.head<3>() - z.tail<3>();
      const double V = e.dot(P3 * e);
      // Relative to V(0): the step solver's residual (1e-12 in v) is an absolute error in e.
      if (V_prev >= 0.0) worst_increase = std::max(worst_increase, (V - V_prev) / V0);
      V_prev = V;
      const double steps = std::round(arc.time(i) / opt.h);
      const double discrete_bound = d.bound.prefactor * e0 * std::pow(1.0 + opt.h * alpha, -steps);
      worst_ratio = std::max(worst_ratio, e.squaredNorm() / (discrete_bound + 1e-24 * e0));
    }
    const Vector e_end = state.x.head(3) - state.x.tail(3);
    INFO((d.verification ? "paper gains" : "synthesised gains") << ": e'e(10) = " << e_end.squaredNorm()
                                                                 << ", alpha = " << alpha << ", stick steps " << run.stick_steps);
    CHECK(worst_increase <= 1e-12);  // |e|_P never grows, up to the step solver's residual
    CHECK(worst_ratio <= 1.0 + 1e-6);
    CHECK(e_end.squaredNorm() < 1e-2 * e0);
  }
}
