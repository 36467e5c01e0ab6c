// LMI design and verification of the PWL observer (Theorem II.1, LMIs (4a)-(4b)) for the paper's
// beam and for small systems whose answers are known.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "hysim/core/errors.hpp"
#include "hysim/models/paper_beam.hpp"
#include "hysim/observers/pwl_observer_design.hpp"
#include "hysim/core/coupling.hpp"
#include "hysim/observers/pwl_observer_automaton.hpp"
#include "hysim/solvers/event_driven.hpp"
#include "independent_lmi_checks.hpp"

using namespace hysim;
namespace check = hysim::lmi_test;

namespace {

// (4a)/(4b) written out once more from the model's own M_r, K_r, B_r, k_nl, exactly as printed in
// the paper, so that the test does not trust the library's assembly of them; the blocks and their
// eigenvalues are checked by independent_lmi_checks.hpp (Eigen directly), never by the library's
// own check.
struct PaperLmis {
  Matrix A1, A2, C, H;
  // (4a): plant in mode 1, estimate in mode 2 (A2 - L2 C); (4b): plant in mode 2, estimate in mode 1.
  check::PwlPairLmi block(int which, const Matrix& P, const Matrix& L1, const Matrix& L2, double lambda) const {
    return which == 0 ? check::PwlPairLmi(A1, A2, L2, C, H, P, lambda) : check::PwlPairLmi(A2, A1, L1, C, H, P, lambda);
  }
};

PaperLmis paper_lmis(const models::PaperBeam& beam) {
  const Matrix Minv = beam.M_r.inverse();
  PaperLmis lmis;
  lmis.A1 = Matrix::Zero(6, 6);
  lmis.A1.topRightCorner(3, 3).setIdentity();
  lmis.A1.bottomLeftCorner(3, 3) = -Minv * (beam.K_r + beam.k_nl * beam.h * beam.h.transpose());
  lmis.A1.bottomRightCorner(3, 3) = -Minv * beam.B_r;
  lmis.A2 = lmis.A1;
  lmis.A2.bottomLeftCorner(3, 3) = -Minv * beam.K_r;
  lmis.C = beam.C1;
  lmis.H = Matrix::Zero(6, 1);
  lmis.H.topRows(3) = beam.h;
  return lmis;
}

// A1 - A2 = -M^-1 k_nl h h^T is rank one in exact arithmetic; as formed here (the same M^-1 in both,
// so its own error cancels) it deviates from rank one by at most the rounding of K_r + k_nl h h^T
// (u), of the two products (gamma_3) and of their difference (u).
double continuity_rounding(const models::PaperBeam& beam) {
  const Matrix Minv = beam.M_r.inverse().cwiseAbs();
  const Matrix K1 = (beam.K_r + beam.k_nl * beam.h * beam.h.transpose()).cwiseAbs();
  return ((check::gamma(3) + 2.0 * check::unit_roundoff) * (Minv * K1 + Minv * beam.K_r.cwiseAbs())).maxCoeff();
}

// Plant (1) and observer (2) as coupled components, simulated by the event-driven solver: the
// product's 4 modes are the 4 modes of the error dynamics (3).
HybridAutomaton beam_pair(const BimodalPwlSystem& s, const std::vector<Matrix>& L) {
  std::vector<Component> parts;
  parts.push_back({.name = "plant", .automaton = to_hybrid_automaton(PwlSystem::from(s))});
  parts.push_back({.name = "observer",
                   .automaton = pwl_observer_automaton(PwlSystem::from(s), {L[0], L[1]}),
                   .input = [](double, ConstVectorRef u, const ComponentOutputs& y, VectorRef uo) {
                     uo[0] = u[0];
                     uo[1] = y[0][0];
                   }});
  return couple(std::move(parts), s.input_dim()).automaton;
}

}  // namespace

TEST_CASE("lmi: the paper's beam gains are checked against (4a)-(4b) and the verdict carries its margin", "[lmi][pwl][paper]") {
  const auto beam = models::paper_beam();
  const auto system = beam.system();
  const PwlObserverDesign v = verify_pwl_gains(PwlSystem::from(system), {beam.paper_L1, beam.paper_L2});
  INFO(v.brief_report());
  REQUIRE(v.verification);
  // The verdict: the paper's gains do not satisfy (4a)-(4b), negative in both blocks.
  REQUIRE(v.status == DesignStatus::infeasible);
  REQUIRE(v.solver.usable());
  CHECK_FALSE(v.ok());
  CHECK_FALSE(v.certificate.passed);
  CHECK(v.certificate.lmis[0].mu_limit < 0.0);
  CHECK(v.certificate.lmis[1].mu_limit < 0.0);
  CHECK_THAT(v.message, Catch::Contains("mu ="));
  // The paper's gains do stabilise each mode on its own: it is the switching that (4) cannot certify.
  for (double a : v.certificate.closed_loop_abscissa) CHECK(a < 0.0);
  const double worst = std::min(v.certificate.lmis[0].mu_limit, v.certificate.lmis[1].mu_limit);
  CHECK(v.certificate.mu == Approx(worst).margin(1e-12 * std::abs(worst)));

  // Both blocks rebuilt from M_r, K_r, B_r, k_nl and the returned P, lambda (Eigen's own
  // eigensolver): the margin the library reports is the one its P gives, to the rounding the
  // data allow (the bounds of independent_lmi_checks.hpp, about 1e-8 here against mu ~ 2e-4).
  const PaperLmis lmis = paper_lmis(beam);
  const Matrix& P = v.certificate.P;
  REQUIRE(check::min_eigenvalue(P) > check::eigensolver_error(P));
  double recomputed_mu = 0.0;
  for (int which = 0; which < 2; ++which) {
    INFO((which == 0 ? "(4a)" : "(4b)"));
    const double lambda = v.certificate.lmis[which].lambda;
    REQUIRE(lambda > 0.0);
    const check::PwlPairLmi lmi = lmis.block(which, P, beam.paper_L1, beam.paper_L2, lambda);
    CHECK(lmi.continuity_residual <= continuity_rounding(beam));
    const double limit = lmi.mu_limit(), error = lmi.schur_error();
    INFO("mu limit " << limit << " +- " << error << ", reported " << v.certificate.lmis[which].mu_limit);
    CHECK(std::abs(limit - v.certificate.lmis[which].mu_limit) <= error);
    recomputed_mu = which == 0 ? limit : std::min(recomputed_mu, limit);
    // The full 2n x 2n form holds at the reported mu, and fails at mu = 0 (what a certificate
    // needs) by more than its rounding: the sign of the margin is resolved, not lost in it.
    const Matrix F = lmi.full(v.certificate.mu);
    INFO("full (4) at mu: max eig " << check::max_eigenvalue(F) << ", rounding " << lmi.full_error(v.certificate.mu));
    CHECK(check::max_eigenvalue(F) <= lmi.full_error(v.certificate.mu));
    CHECK(check::max_eigenvalue(lmi.full(0.0)) > lmi.full_error(0.0));
  }
  // The figures the README quotes (two and three significant digits), each held to its rounding
  // interval: the margin at the solver's P, re-checked, is -1.86e-4, i.e. in [-1.865e-4, -1.855e-4)
  // (recomputed here to ~1e-8, far inside); the SDP's own optimum, its primal and dual objectives
  // (the problem minimises -mu), is -1.84e-4: both objectives in [-1.845e-4, -1.835e-4). They
  // differ by 1.3 %: CSDP's tolerance (1e-8 of its balanced data, where mu enters with weights down
  // to T1^2 / omega ~ 1e-3) is what separates the solver's point from one that passes the re-check.
  INFO("re-checked mu " << v.certificate.mu << ", recomputed " << recomputed_mu << "; SDP objectives " << v.solver.primal_objective
                        << " / " << v.solver.dual_objective);
  CHECK(recomputed_mu >= -1.865e-4);
  CHECK(recomputed_mu < -1.855e-4);
  CHECK(v.certificate.mu >= -1.865e-4);
  CHECK(v.certificate.mu < -1.855e-4);
  for (const double objective : {v.solver.primal_objective, v.solver.dual_objective}) {
    CHECK(-objective >= -1.845e-4);
    CHECK(-objective < -1.835e-4);
  }
  // The message (what `hysim design beam --verify-paper` and the report print) states both, to
  // the three digits just pinned (the recomputation resolves the re-checked mu to ~2e-8, 1e-4 of it).
  CHECK_THAT(v.message, Catch::Contains("mu = -0.000186 <= 0 at the solver's P") && Catch::Contains("the SDP's optimum is mu = -0.000184"));
  // A point that passes the re-check cannot beat the solver's optimum (up to the solver's gap).
  CHECK(v.certificate.mu <= -std::min(v.solver.primal_objective, v.solver.dual_objective));
  // The normalisation the README states, I <= T'PT <= 1e4 I (T = diag of the balancing, powers of
  // two, so T'PT is exact): the solver keeps it to its feasibility tolerance, 1e-8 of its data,
  // whose largest entry is kappa = 1e4, i.e. 1e-4 absolute.
  const Matrix Ps = v.state_scaling.asDiagonal() * P * v.state_scaling.asDiagonal();
  const Vector eig_Ps = check::eigenvalues(Ps);
  INFO("eigenvalues of T'PT: " << eig_Ps.transpose());
  CHECK(eig_Ps.minCoeff() >= 1.0 - 1e-4);
  CHECK(eig_Ps.maxCoeff() <= 1e4 + 1e-4);
}

TEST_CASE("lmi: synthesised beam gains are certified, Hurwitz in each mode, and pass (4a)-(4b) rebuilt from M_r, K_r, B_r",
          "[lmi][pwl][paper]") {
  const auto beam = models::paper_beam();
  const PwlObserverDesign d = design_pwl_observer(PwlSystem::from(beam.system()));
  INFO(d.brief_report());
  REQUIRE(d.status == DesignStatus::certified);
  REQUIRE(d.L.size() == 2);
  REQUIRE(d.solver.status == SdpStatus::solved);
  const PaperLmis lmis = paper_lmis(beam);
  const auto abscissa = [](const Matrix& A) { return Eigen::EigenSolver<Matrix>(A, false).eigenvalues().real().maxCoeff(); };
  CHECK(abscissa(lmis.A1 - d.L[0] * lmis.C) < 0.0);
  CHECK(abscissa(lmis.A2 - d.L[1] * lmis.C) < 0.0);
  const Matrix& P = d.certificate.P;
  CHECK(check::min_eigenvalue(P) > check::eigensolver_error(P));
  CHECK(d.certificate.mu > 0.0);
  double alpha = std::numeric_limits<double>::infinity(), alpha_error = 0.0;
  for (int which = 0; which < 2; ++which) {
    INFO((which == 0 ? "(4a)" : "(4b)"));
    const double lambda = d.certificate.lmis[which].lambda;
    REQUIRE(lambda > 0.0);
    const check::PwlPairLmi lmi = lmis.block(which, P, d.L[0], d.L[1], lambda);
    // (4a)/(4b) hold with the certified mu > 0: the Schur complement (which resolves mu) and the full form.
    INFO("mu limit " << lmi.mu_limit() << " +- " << lmi.schur_error() << ", certified mu " << d.certificate.mu);
    CHECK(lmi.mu_limit() >= d.certificate.mu - lmi.schur_error());
    CHECK(check::max_eigenvalue(lmi.full(d.certificate.mu)) <= lmi.full_error(d.certificate.mu));
    if (lmi.alpha_limit(P) < alpha) {
      alpha = lmi.alpha_limit(P);
      alpha_error = lmi.alpha_error(P);
    }
  }
  // The designed rate, recomputed from P and the multipliers (the largest a with every block's
  // Schur complement + a P <= 0, by Eigen's generalised eigensolver), is what the design reports,
  // to the rounding of that recomputation.
  INFO("alpha recomputed " << alpha << " +- " << alpha_error << ", reported " << d.certificate.alpha);
  CHECK(std::abs(alpha - d.certificate.alpha) <= alpha_error);
  CHECK(d.bound.rate == d.certificate.alpha);
  // README: "synthesised gains are certified (alpha = 70.7 1/s)": three significant digits, so the
  // certified rate must round to 70.7, i.e. lie in [70.65, 70.75). The bisection that finds it
  // stops at a bracket of 0.1 % (0.07 1/s), no finer than that interval: three digits is all the
  // figure can carry, and the certified (lower) end is the one stated.
  CHECK(d.certificate.alpha >= 70.65);
  CHECK(d.certificate.alpha < 70.75);
  CHECK(alpha >= 70.65 - alpha_error);
  CHECK(alpha < 70.75 + alpha_error);
  // The gain sizes are reported, and the bound derived from the certificate is a real one.
  CHECK(d.gain_norms.size() == 2);
  CHECK(d.gain_norms[0] == Approx(Eigen::JacobiSVD<Matrix>(d.L[0]).singularValues()(0)));
  CHECK(d.bound.rate >= d.certificate.mu / check::max_eigenvalue(P) * (1.0 - 1e-9));
  CHECK(d.bound.prefactor == Approx(check::max_eigenvalue(P) / check::min_eigenvalue(P)));
}

TEST_CASE("lmi: with the synthesised beam gains, V = e'Pe never increases along plant and observer, across switches",
          "[lmi][pwl][simulation]") {
  const auto beam = models::paper_beam();
  const auto system = beam.system();
  const PwlObserverDesign d = design_pwl_observer(PwlSystem::from(system));
  REQUIRE(d.ok());
  const Matrix& P = d.certificate.P;
  Vector z0(12);
  z0 << beam.x0, beam.xhat0;
  const HybridAutomaton pair = beam_pair(system, d.L);
  // The product mode follows from the states (the plant at rest moves into the mode the forcing pushes it to).
  Context ctx = pair.make_context(z0, 0.0, [&](double t, VectorRef u) { u[0] = beam.input(t); });
  EventDrivenOptions opt;
  opt.t_end = 0.2;
  opt.rtol = 1e-10;
  opt.atol = 1e-14;
  opt.output_interval = 5e-6;
  HybridArc arc;
  const auto run = simulate_event_driven(pair, ctx, opt, arc);
  REQUIRE(run.ok());
  double V_prev = -1.0, V0 = 0.0, worst_increase = 0.0, worst_bound_ratio = 0.0;
  int switches_apart = 0;
  for (std::size_t i = 0; i < arc.size(); ++i) {
    const double t = arc.time(i);
    if (i > 0) REQUIRE(t >= arc.time(i - 1));  // a hybrid arc never goes back in time
    const Vector z = arc.state(i);
    const Vector e = z.head(6) - z.tail(6);
    const double V = e.dot(P * e);
    if (V_prev < 0.0) V0 = V;
    else worst_increase = std::max(worst_increase, (V - V_prev) / V0);
    V_prev = V;
    const std::string& mode = arc.mode_names()[arc.mode(i)];
    if (mode == "mode1|mode2" || mode == "mode2|mode1") ++switches_apart;
    worst_bound_ratio = std::max(worst_bound_ratio, e.squaredNorm() / d.bound.squared_error_bound((z0.head(6) - z0.tail(6)).squaredNorm(), t));
  }
  INFO("V(0) = " << V0 << ", V(T) = " << V_prev << ", samples with plant and observer in different modes: " << switches_apart);
  CHECK(switches_apart > 0);             // the run does exercise the cross terms of (4a)/(4b)
  CHECK(worst_increase <= 1e-9);         // Vdot <= -mu e'e <= 0 (5), up to integration error
  CHECK(V_prev < V0);
  CHECK(worst_bound_ratio <= 1.0 + 1e-9);  // e'e(t) <= prefactor e'e(0) exp(-rate t)
}

TEST_CASE("lmi: an unstable mode that C cannot see is reported as not detectable, before any solve", "[lmi][pwl][bad-input]") {
  // x1 grows like e^t and never reaches y = x2.
  BimodalPwlSystem s;
  s.A2 = (Matrix(2, 2) << 1.0, 0.0, 0.0, -1.0).finished();
  s.A1 = s.A2 + Vector::Unit(2, 1) * Vector::Unit(2, 1).transpose();
  s.B = Matrix::Zero(2, 1);
  s.C = (Matrix(1, 2) << 0.0, 1.0).finished();
  s.H = Vector::Unit(2, 1);
  const PwlObserverDesign d = design_pwl_observer(PwlSystem::from(s));
  CHECK(d.status == DesignStatus::not_detectable);
  CHECK_THAT(d.message, Catch::Contains("mode 1") && Catch::Contains("unobservable") && Catch::Contains("eigenvalue 1"));
  CHECK(d.L.empty());
  CHECK(d.solver.status == SdpStatus::not_run);
}

TEST_CASE("lmi: PWL LMIs that cannot hold are reported infeasible with the margin, and no gains", "[lmi][pwl][bad-input]") {
  // Observable but unstable; a gain bound of 1e-6 leaves A_j - L_j C unstable.
  BimodalPwlSystem s;
  s.A2 = (Matrix(2, 2) << 1.0, 1.0, 0.0, -1.0).finished();
  s.A1 = s.A2 + Vector::Unit(2, 1) * Vector::Unit(2, 0).transpose();
  s.B = Matrix::Zero(2, 1);
  s.C = (Matrix(1, 2) << 1.0, 0.0).finished();
  s.H = Vector::Unit(2, 0);
  PwlDesignOptions tiny;
  tiny.gain_bound = 1e-6;
  const PwlObserverDesign d = design_pwl_observer(PwlSystem::from(s), tiny);
  INFO(d.brief_report());
  CHECK(d.status == DesignStatus::infeasible);
  CHECK(d.L.empty());
  CHECK(d.certificate.mu <= 0.0);
  CHECK_THROWS_WITH(check_pwl_certificate(PwlSystem::from(s), d), Catch::Contains("the design has no gains to check"));
  // Zero gains, verified: the same verdict from the other side.
  const PwlObserverDesign v = verify_pwl_gains(PwlSystem::from(s), {Matrix::Zero(2, 1), Matrix::Zero(2, 1)});
  CHECK(v.status == DesignStatus::infeasible);
  CHECK(v.certificate.mu <= 0.0);
  // With the default bound the same system is fine.
  const PwlObserverDesign ok = design_pwl_observer(PwlSystem::from(s));
  INFO(ok.brief_report());
  CHECK(ok.status == DesignStatus::certified);
}

TEST_CASE("lmi: the N-mode form has one LMI per ordered pair of neighbouring modes", "[lmi][pwl]") {
  // The beam with a second one-sided spring acting on q_act: modes "spring 1", "free", "spring 2".
  const auto beam = models::paper_beam();
  const auto s = beam.system();
  const Matrix Minv = beam.M_r.inverse();
  const Vector h2 = Vector::Unit(3, 1);
  Matrix A3 = s.A2;
  A3.bottomLeftCorner(3, 3) -= Minv * (0.5 * beam.k_nl) * h2 * h2.transpose();
  Vector H2 = Vector::Zero(6);
  H2.head(3) = h2;
  const PwlSystem problem{.A = {s.A1, s.A2, A3}, .B = s.B, .C = s.C, .boundaries = {PwlBoundary{0, 1, s.H}, PwlBoundary{1, 2, H2}}};
  const PwlObserverDesign d = design_pwl_observer(problem);
  INFO(d.brief_report());
  REQUIRE(d.status == DesignStatus::certified);
  REQUIRE(d.L.size() == 3);
  REQUIRE(d.certificate.lmis.size() == 4);
  // The certificate re-checked here, not by the library's own check: every LMI assembled from the
  // problem's A_j, C, boundaries and the returned P, L_j, lambdas, eigenvalues by Eigen directly.
  // Boundary k gives "plant in a, estimate in b" then "plant in b, estimate in a".
  const Matrix& P = d.certificate.P;
  CHECK(check::min_eigenvalue(P) > check::eigensolver_error(P));
  CHECK(d.certificate.mu > 0.0);
  for (std::size_t k = 0; k < problem.boundaries.size(); ++k) {
    const PwlBoundary& boundary = problem.boundaries[k];
    for (int side = 0; side < 2; ++side) {
      const int plant = side == 0 ? boundary.mode_a : boundary.mode_b, estimate = side == 0 ? boundary.mode_b : boundary.mode_a;
      const PwlLmiCheck& block = d.certificate.lmis[2 * k + side];
      INFO("plant in mode " << plant + 1 << ", estimate in mode " << estimate + 1);
      REQUIRE(block.plant_mode == plant);
      REQUIRE(block.estimate_mode == estimate);
      REQUIRE(block.lambda > 0.0);
      const check::PwlPairLmi lmi(problem.A[plant], problem.A[estimate], d.L[estimate], problem.C, boundary.H, P, block.lambda);
      INFO("mu limit " << lmi.mu_limit() << " +- " << lmi.schur_error() << ", certified " << d.certificate.mu);
      CHECK(lmi.mu_limit() >= d.certificate.mu - lmi.schur_error());
      CHECK(check::max_eigenvalue(lmi.full(d.certificate.mu)) <= lmi.full_error(d.certificate.mu));
      CHECK(std::abs(lmi.mu_limit() - block.mu_limit) <= lmi.schur_error());
    }
  }
  for (std::size_t j = 0; j < problem.A.size(); ++j)
    CHECK(Eigen::EigenSolver<Matrix>(problem.A[j] - d.L[j] * problem.C, false).eigenvalues().real().maxCoeff() < 0.0);
  CHECK_THAT(d.certificate.lmis[2].name, Catch::Contains("mode 2") && Catch::Contains("mode 3"));
}

TEST_CASE("lmi: malformed PWL input is refused with the culprit named", "[lmi][pwl][bad-input]") {
  const auto beam = models::paper_beam();
  const auto s = beam.system();
  BimodalPwlSystem wrong = s;
  wrong.C = Matrix::Ones(1, 5);
  CHECK_THROWS_AS(design_pwl_observer(PwlSystem::from(wrong)), ModelError);
  const PwlSystem discontinuous{.A = {s.A1, s.A2 + Matrix::Identity(6, 6)}, .B = s.B, .C = s.C, .boundaries = {PwlBoundary{0, 1, s.H}}};
  CHECK_THROWS_WITH(design_pwl_observer(discontinuous), Catch::Contains("discontinuous"));
  CHECK_THROWS_WITH(verify_pwl_gains(PwlSystem::from(s), {beam.paper_L1}), Catch::Contains("1 gains for 2 modes"));
  CHECK_THROWS_AS(verify_pwl_gains(PwlSystem::from(s), {beam.paper_L1, Matrix::Ones(5, 1)}), ArgumentError);
  PwlDesignOptions bad;
  bad.conditioning_bound = 0.5;
  bad.mu = -1.0;
  CHECK_THAT(bad.validate(), Catch::Contains("conditioning_bound") && Catch::Contains("mu"));
  CHECK_THROWS_AS(design_pwl_observer(PwlSystem::from(s), bad), ArgumentError);
  CHECK(PwlDesignOptions{}.validate().empty());
}

TEST_CASE("lmi: the decay objective's rate alpha is at least that of the mu-maximising design under the same bounds", "[lmi][pwl]") {
  const auto beam = models::paper_beam();
  const auto s = beam.system();
  PwlDesignOptions by_mu;
  by_mu.objective = DesignObjective::max_mu;
  const PwlObserverDesign mu_design = design_pwl_observer(PwlSystem::from(s), by_mu);
  const PwlObserverDesign rate_design = design_pwl_observer(PwlSystem::from(s));
  INFO(mu_design.brief_report() << "\n" << rate_design.brief_report());
  REQUIRE(mu_design.ok());
  REQUIRE(rate_design.ok());
  CHECK(rate_design.objective == DesignObjective::max_decay);
  CHECK(rate_design.certificate.alpha >= mu_design.certificate.alpha * (1.0 - 2e-3));
  CHECK(rate_design.bound.rate == Approx(rate_design.certificate.alpha));
}

TEST_CASE("lmi: min_gain trades decay for gain size", "[lmi][pwl]") {
  const auto beam = models::paper_beam();
  const auto s = beam.system();
  PwlDesignOptions by_mu;
  by_mu.objective = DesignObjective::max_mu;
  const PwlObserverDesign fast = design_pwl_observer(PwlSystem::from(s), by_mu);
  REQUIRE(fast.ok());
  PwlDesignOptions small;
  small.objective = DesignObjective::min_gain;
  small.mu = 0.25 * fast.certificate.mu;
  const PwlObserverDesign slow = design_pwl_observer(PwlSystem::from(s), small);
  INFO(fast.brief_report() << "\n" << slow.brief_report());
  REQUIRE(slow.ok());
  CHECK(slow.certificate.mu >= small.mu * (1.0 - 1e-6));
  CHECK(*std::max_element(slow.gain_norms.begin(), slow.gain_norms.end()) <
        *std::max_element(fast.gain_norms.begin(), fast.gain_norms.end()));
}

TEST_CASE("lmi: the independent re-check rejects a PWL certificate whose gains or P were altered", "[lmi][pwl]") {
  const auto beam = models::paper_beam();
  const PwlSystem problem = PwlSystem::from(beam.system());
  const PwlObserverDesign d = design_pwl_observer(problem);
  REQUIRE(d.ok());
  std::vector<double> lambdas;
  for (const auto& block : d.certificate.lmis) lambdas.push_back(block.lambda);
  const PwlCertificate same = check_pwl_certificate(problem, d.L, d.certificate.P, lambdas, d.certificate.mu);
  CHECK(same.passed);
  // The design overload re-checks the same gains, P, multipliers and mu.
  const PwlCertificate of_design = check_pwl_certificate(problem, d);
  CHECK(of_design.passed);
  REQUIRE(of_design.lmis.size() == same.lmis.size());
  for (std::size_t i = 0; i < same.lmis.size(); ++i) CHECK(of_design.lmis[i].max_eigenvalue == same.lmis[i].max_eigenvalue);
  // Flipping the sign of one gain destroys the decrease of V in that mode.
  const PwlCertificate flipped = check_pwl_certificate(problem, {-d.L[0], d.L[1]}, d.certificate.P, lambdas, d.certificate.mu);
  CHECK_FALSE(flipped.passed);
  CHECK_THAT(flipped.failure, Catch::Contains("mu"));
  // An indefinite P is no Lyapunov function, whatever the LMIs say.
  Matrix indefinite = d.certificate.P;
  indefinite(0, 0) = -indefinite(0, 0);
  const PwlCertificate bad_P = check_pwl_certificate(problem, d.L, indefinite, lambdas, d.certificate.mu);
  CHECK_FALSE(bad_P.passed);
  CHECK_THAT(bad_P.failure, Catch::Contains("positive definite"));
  // A negative S-procedure multiplier is not allowed either.
  const PwlCertificate bad_lambda = check_pwl_certificate(problem, d.L, d.certificate.P, {-1.0, lambdas[1]}, d.certificate.mu);
  CHECK_FALSE(bad_lambda.passed);
}
