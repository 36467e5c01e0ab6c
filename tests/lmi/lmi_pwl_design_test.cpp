// LMI design and verification of the PWL observer (Theorem II.1, LMIs (4a)-(4b)) for the paper's
// beam and for small systems whose answers are known.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "hysim/core/errors.hpp"
#include "hysim/core/lmi/eigen_checks.hpp"
#include "hysim/models/paper_beam.hpp"
#include "hysim/observers/pwl_observer_design.hpp"
#include "hysim/core/coupling.hpp"
#include "hysim/observers/pwl_observer_automaton.hpp"
#include "hysim/solvers/event_driven.hpp"

using namespace hysim;

namespace {

// (4a)/(4b) written out once more from the model's own M_r, K_r, B_r, k_nl, exactly as printed in
// the paper, so that the test does not trust the library's assembly of them.
struct PaperLmis {
  Matrix A1, A2, C, H;
  Matrix block(int which, const Matrix& P, const Matrix& L1, const Matrix& L2, double lambda, double mu) const {
    const Matrix dA = A1 - A2;
    const Matrix HH = H * H.transpose();
    const int n = static_cast<int>(A1.rows());
    const Matrix Acl = which == 0 ? Matrix(A2 - L2 * C) : Matrix(A1 - L1 * C);
    const Matrix off = (which == 0 ? Matrix(P * dA) : Matrix(-P * dA)) + 0.5 * lambda * HH;
    Matrix F(2 * n, 2 * n);
    F << Acl.transpose() * P + P * Acl + mu * Matrix::Identity(n, n), off, off.transpose(), -lambda * HH;
    return F;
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

// Plant (1) and observer (2) as coupled components, simulated by the event-driven solver: the
// product's 4 modes are the 4 modes of the error dynamics (3).
HybridAutomaton beam_pair(const BimodalPwlSystem& s, const std::vector<Matrix>& L) {
  std::vector<Component> parts;
  parts.push_back({.name = "plant", .automaton = to_hybrid_automaton(s)});
  parts.push_back({.name = "observer",
                   .automaton = pwl_observer_automaton(s, L[0], L[1]),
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
  const PwlObserverDesign v = verify_pwl_gains(system, {beam.paper_L1, beam.paper_L2});
  INFO(v.brief_report());
  REQUIRE(v.verification);
  // The verdict: the paper's gains do not satisfy (4a)-(4b); the best margin is mu = -1.9e-4 (the
  // figure the README quotes, P normalised by I <= T'PT <= 1e4 I), negative in both blocks.
  REQUIRE(v.status == DesignStatus::infeasible);
  REQUIRE(v.solver.usable());
  CHECK_FALSE(v.ok());
  CHECK_FALSE(v.certificate.passed);
  CHECK(v.certificate.mu == Approx(-1.9e-4).margin(0.05e-4));
  CHECK(v.certificate.lmis[0].mu_limit < 0.0);
  CHECK(v.certificate.lmis[1].mu_limit < 0.0);
  CHECK_THAT(v.message, Catch::Contains("mu ="));
  // The paper's gains do stabilise each mode on its own: it is the switching that (4) cannot certify.
  for (double a : v.certificate.closed_loop_abscissa) CHECK(a < 0.0);
  const double worst = std::min(v.certificate.lmis[0].mu_limit, v.certificate.lmis[1].mu_limit);
  CHECK(v.certificate.mu == Approx(worst).margin(1e-12 * std::abs(worst)));
  // The full (4a)/(4b) at the reported mu hold for the returned P, lambda: the margin is a fact
  // about the paper's gains, not an artefact of the solver.
  const PaperLmis lmis = paper_lmis(beam);
  for (int which = 0; which < 2; ++which) {
    const Matrix F = lmis.block(which, v.certificate.P, beam.paper_L1, beam.paper_L2, v.certificate.lmis[which].lambda, v.certificate.mu);
    CHECK(lmi::max_eigenvalue(F) <= 1e-9 * F.cwiseAbs().maxCoeff());
  }
}

TEST_CASE("lmi: synthesised beam gains are certified, Hurwitz in each mode, and pass (4a)-(4b) rebuilt from M_r, K_r, B_r",
          "[lmi][pwl][paper]") {
  const auto beam = models::paper_beam();
  const PwlObserverDesign d = design_pwl_observer(beam.system());
  INFO(d.brief_report());
  REQUIRE(d.status == DesignStatus::certified);
  REQUIRE(d.L.size() == 2);
  REQUIRE(d.solver.status == SdpStatus::solved);
  const PaperLmis lmis = paper_lmis(beam);
  CHECK(lmi::spectral_abscissa(lmis.A1 - d.L[0] * lmis.C) < 0.0);
  CHECK(lmi::spectral_abscissa(lmis.A2 - d.L[1] * lmis.C) < 0.0);
  CHECK(lmi::min_eigenvalue(d.certificate.P) > 0.0);
  CHECK(d.certificate.mu > 0.0);
  for (int which = 0; which < 2; ++which) {
    CHECK(d.certificate.lmis[which].lambda >= 0.0);
    const Matrix F = lmis.block(which, d.certificate.P, d.L[0], d.L[1], d.certificate.lmis[which].lambda, d.certificate.mu);
    CHECK(lmi::max_eigenvalue(F) <= 1e-9 * F.cwiseAbs().maxCoeff());
  }
  // The gain sizes are reported, and the bound derived from the certificate is a real one.
  CHECK(d.gain_norms.size() == 2);
  CHECK(d.gain_norms[0] == Approx(lmi::spectral_norm(d.L[0])));
  CHECK(d.bound.rate > 0.0);
  CHECK(d.bound.rate >= d.certificate.mu / d.certificate.lambda_max_P * (1.0 - 1e-9));
  CHECK(d.bound.prefactor == Approx(d.certificate.lambda_max_P / d.certificate.lambda_min_P));
}

TEST_CASE("lmi: with the synthesised beam gains, V = e'Pe never increases along plant and observer, across switches",
          "[lmi][pwl][simulation]") {
  const auto beam = models::paper_beam();
  const auto system = beam.system();
  const PwlObserverDesign d = design_pwl_observer(system);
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
    worst_bound_ratio = std::max(worst_bound_ratio, e.squaredNorm() / d.bound.squared_error((z0.head(6) - z0.tail(6)).squaredNorm(), t));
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
  const PwlObserverDesign d = design_pwl_observer(s);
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
  const PwlObserverDesign d = design_pwl_observer(s, tiny);
  INFO(d.brief_report());
  CHECK(d.status == DesignStatus::infeasible);
  CHECK(d.L.empty());
  CHECK(d.certificate.mu <= 0.0);
  // Zero gains, verified: the same verdict from the other side.
  const PwlObserverDesign v = verify_pwl_gains(s, {Matrix::Zero(2, 1), Matrix::Zero(2, 1)});
  CHECK(v.status == DesignStatus::infeasible);
  CHECK(v.certificate.mu <= 0.0);
  // With the default bound the same system is fine.
  const PwlObserverDesign ok = design_pwl_observer(s);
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
  PwlObserverProblem problem{{s.A1, s.A2, A3}, s.C, {PwlBoundary{0, 1, s.H}, PwlBoundary{1, 2, H2}}};
  const PwlObserverDesign d = design_pwl_observer(problem);
  INFO(d.brief_report());
  REQUIRE(d.status == DesignStatus::certified);
  CHECK(d.L.size() == 3);
  CHECK(d.certificate.lmis.size() == 4);
  for (const auto& block : d.certificate.lmis) CHECK(block.max_eigenvalue <= 1e-9 * block.scale);
  for (double a : d.certificate.closed_loop_abscissa) CHECK(a < 0.0);
  CHECK_THAT(d.certificate.lmis[2].name, Catch::Contains("mode 2") && Catch::Contains("mode 3"));
}

TEST_CASE("lmi: malformed PWL input is refused with the culprit named", "[lmi][pwl][bad-input]") {
  const auto beam = models::paper_beam();
  const auto s = beam.system();
  BimodalPwlSystem wrong = s;
  wrong.C = Matrix::Ones(1, 5);
  CHECK_THROWS_AS(design_pwl_observer(wrong), ModelError);
  PwlObserverProblem discontinuous{{s.A1, s.A2 + Matrix::Identity(6, 6)}, s.C, {PwlBoundary{0, 1, s.H}}};
  CHECK_THROWS_WITH(design_pwl_observer(discontinuous), Catch::Contains("discontinuous"));
  CHECK_THROWS_WITH(verify_pwl_gains(s, {beam.paper_L1}), Catch::Contains("1 gains for 2 modes"));
  CHECK_THROWS_AS(verify_pwl_gains(s, {beam.paper_L1, Matrix::Ones(5, 1)}), ArgumentError);
  PwlDesignOptions bad;
  bad.conditioning_bound = 0.5;
  bad.mu = -1.0;
  CHECK_THAT(bad.validate(), Catch::Contains("conditioning_bound") && Catch::Contains("mu"));
  CHECK_THROWS_AS(design_pwl_observer(s, bad), ArgumentError);
  CHECK(PwlDesignOptions{}.validate().empty());
}

TEST_CASE("lmi: the decay objective's rate alpha is at least that of the mu-maximising design under the same bounds", "[lmi][pwl]") {
  const auto beam = models::paper_beam();
  const auto s = beam.system();
  PwlDesignOptions by_mu;
  by_mu.objective = DesignObjective::max_mu;
  const PwlObserverDesign mu_design = design_pwl_observer(s, by_mu);
  const PwlObserverDesign rate_design = design_pwl_observer(s);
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
  const PwlObserverDesign fast = design_pwl_observer(s, by_mu);
  REQUIRE(fast.ok());
  PwlDesignOptions small;
  small.objective = DesignObjective::min_gain;
  small.mu = 0.25 * fast.certificate.mu;
  const PwlObserverDesign slow = design_pwl_observer(s, small);
  INFO(fast.brief_report() << "\n" << slow.brief_report());
  REQUIRE(slow.ok());
  CHECK(slow.certificate.mu >= small.mu * (1.0 - 1e-6));
  CHECK(*std::max_element(slow.gain_norms.begin(), slow.gain_norms.end()) <
        *std::max_element(fast.gain_norms.begin(), fast.gain_norms.end()));
}

TEST_CASE("lmi: the independent re-check rejects a PWL certificate whose gains or P were altered", "[lmi][pwl]") {
  const auto beam = models::paper_beam();
  const auto problem = PwlObserverProblem::from(beam.system());
  const PwlObserverDesign d = design_pwl_observer(problem);
  REQUIRE(d.ok());
  std::vector<double> lambdas;
  for (const auto& block : d.certificate.lmis) lambdas.push_back(block.lambda);
  const PwlCertificate same = check_pwl_certificate(problem, d.L, d.certificate.P, lambdas, d.certificate.mu);
  CHECK(same.passed);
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
