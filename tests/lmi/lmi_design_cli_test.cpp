// `hysim design`: the JSON it prints is complete enough to re-check the certificate from it alone.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <fstream>
#include <string>
#include <vector>

#include "../cli/run_hysim.hpp"
#include "hysim/core/lmi/eigen_checks.hpp"
#include "hysim/core/types.hpp"

using hysim::Matrix;
using hysim::Vector;
using nlohmann::json;
using hysim::test::Run;
using hysim::test::column_from_json;
using hysim::test::matrix_from_json;
using hysim::test::run_hysim;

TEST_CASE("lmi: hysim design rotor --json gives gains and a certificate that re-check from the JSON alone", "[lmi][cli]") {
  const Run run = run_hysim({"design", "rotor", "--json"});
  REQUIRE(run.exit_code == 0);
  const json d = json::parse(run.out);
  CHECK(d.at("feasible").get<bool>());
  const Matrix At = matrix_from_json(d.at("problem").at("A_tilde")), C = matrix_from_json(d.at("problem").at("C"));
  const Matrix G = matrix_from_json(d.at("problem").at("G")), H = matrix_from_json(d.at("problem").at("H"));
  const Matrix A = matrix_from_json(d.at("problem").at("A"));
  const double m = d.at("problem").at("m").get<double>();
  CHECK((At - (A - m * G * H)).cwiseAbs().maxCoeff() < 1e-12);
  // (14) itself is rebuilt from this JSON, eigenvalues by Eigen, in the last test case below.
  CHECK(d.at("certificate").at("max_eig_lmi").contains("(14)"));
  CHECK(d.at("certificate").contains("equality_residual"));
  CHECK(d.at("bound").at("rate").get<double>() > 0.0);
  CHECK(d.at("bound").at("formula").get<std::string>().find("exp") != std::string::npos);
  CHECK(d.at("solve_time_s").get<double>() >= 0.0);
}

TEST_CASE("lmi: hysim design beam --verify-paper --json states the verdict on the paper's gains with its margin", "[lmi][cli]") {
  const Run run = run_hysim({"design", "beam", "--verify-paper", "--json"});
  const json d = json::parse(run.out);
  // The paper's beam gains fail (4a)-(4b): an infeasible design exits 1, with the margin the README
  // quotes, re-checked at the solver's P: -1.86e-4 (three digits: [-1.865e-4, -1.855e-4)).
  CHECK(run.exit_code == 1);
  CHECK_FALSE(d.at("feasible").get<bool>());
  CHECK(d.at("status") == "infeasible");
  CHECK(d.at("certificate").at("mu").get<double>() >= -1.865e-4);
  CHECK(d.at("certificate").at("mu").get<double>() < -1.855e-4);
  CHECK(d.at("mode") == "verification");
  CHECK((column_from_json(d.at("gains").at("L1")) - column_from_json(d.at("paper_gains").at("L1"))).cwiseAbs().maxCoeff() == 0.0);
  // (4a) and (4b) are rebuilt from this JSON, eigenvalues by Eigen, in the last test case below.
  CHECK(d.at("certificate").at("max_eig_lmi").contains("(4a)"));
  CHECK(d.at("certificate").at("max_eig_lmi").contains("(4b)"));
  CHECK(d.at("certificate").contains("lambda2"));
}

TEST_CASE("lmi: hysim design refuses contradictory arguments with the bad-input exit code", "[lmi][cli]") {
  CHECK(run_hysim({"design", "rotor", "--mu", "1"}).exit_code == 2);
  CHECK(run_hysim({"design", "beam", "--nu", "1"}).exit_code == 2);
  CHECK(run_hysim({"design", "beam", "--objective", "decay", "--mu", "1"}).exit_code == 2);
  CHECK(run_hysim({"design", "pendulum"}).exit_code == 2);  // an unknown system is bad input
  // fe-beam's own options, and theirs refused with it.
  for (const std::vector<std::string>& bad :
       {std::vector<std::string>{"design", "fe-beam", "--modes", "2.5"}, {"design", "fe-beam", "--modes", "300"},
        {"design", "fe-beam", "--modes", "6", "--full"}, {"design", "fe-beam", "--physical"}, {"design", "fe-beam", "--mu", "1"},
        {"design", "beam", "--full"}, {"design", "rotor", "--certificate-out", "x.json"}, {"design", "fe-beam", "--gain-weight", "nan"},
        {"design", "fe-beam", "--target-alpha", "-2"}, {"design", "rotor", "--target-alpha", "2"},
        {"design", "fe-beam", "--full", "--compare-sdp"}}) {
    const Run run = run_hysim(bad);
    INFO(run.err);
    CHECK(run.exit_code == 2);
    CHECK(run.err.find("hysim") != std::string::npos);
  }
  const Run gain = run_hysim({"design", "beam", "--objective", "gain", "--json"});
  CHECK(gain.exit_code == 0);
  CHECK(json::parse(gain.out).at("objective") == "min_gain");
}

TEST_CASE("lmi: hysim design rotor --verify-paper passes the paper's gains and prints the figures the README quotes", "[lmi][cli]") {
  const Run run = run_hysim({"design", "rotor", "--verify-paper"});
  CHECK(run.exit_code == 0);
  INFO(run.out);
  CHECK_THAT(run.out, Catch::Contains("Lur'e observer certified"));
  CHECK_THAT(run.out, Catch::Contains("does NOT make it monotone"));
  CHECK_THAT(run.out, Catch::Contains("nu = 0.0903"));                          // README: nu = 0.0903
  CHECK_THAT(run.out, Catch::Contains("exp(-0.3725 t)"));                        // README: 0.373 1/s
  CHECK_THAT(run.out, Catch::Contains("(12) as printed would claim rate 3.358"));  // README: not 3.36 1/s
  const Run as_json = run_hysim({"design", "rotor", "--verify-paper", "--json"});
  CHECK(as_json.exit_code == 0);
  const json d = json::parse(as_json.out);
  CHECK(d.at("status") == "certified");
  const double nu = d.at("certificate").at("nu").get<double>();
  const double printed = d.at("certificate").at("paper_eq12_rate").get<double>();
  const double rate = d.at("bound").at("rate").get<double>();
  // The printed (12) divides by lambda_min(P); the corrected rate is alpha, far smaller.
  CHECK(printed == Approx(nu / d.at("certificate").at("lambda_min_P").get<double>()).epsilon(1e-9));
  CHECK(rate == Approx(d.at("certificate").at("alpha").get<double>()));
  CHECK(rate < printed / 5.0);
}

// ---- The certificates rebuilt from the JSON alone: (4a) and (4b) for the beam (the paper's gains
// and the designed ones), (14) for the rotor. The LMI matrices are assembled here from the JSON's
// problem matrices, gains and certificate, and their eigenvalues come from Eigen directly
// (independent_lmi_checks.hpp), never from hysim's own check; every comparison carries the
// rounding bound of forming the matrix it looks at.
#include "independent_lmi_checks.hpp"

namespace {

json design_json(const std::vector<std::string>& arguments, int expected_exit_code) {
  const Run run = run_hysim(arguments);
  REQUIRE(run.exit_code == expected_exit_code);
  return json::parse(run.out);
}

}  // namespace

TEST_CASE("lmi: hysim design --json certificates rebuilt from the JSON alone, (4a) and (4b) for the beam, (14) for the rotor",
          "[lmi][cli]") {
  namespace check = hysim::lmi_test;
  SECTION("beam: the paper's gains (verification) and the designed gains") {
    for (const bool paper : {true, false}) {
      INFO((paper ? "--verify-paper" : "designed"));
      const json d = design_json(paper ? std::vector<std::string>{"design", "beam", "--verify-paper", "--json"}
                                         : std::vector<std::string>{"design", "beam", "--json"},
                                   paper ? 1 : 0);
      const Matrix A1 = matrix_from_json(d.at("problem").at("A1")), A2 = matrix_from_json(d.at("problem").at("A2")), C = matrix_from_json(d.at("problem").at("C"));
      const Matrix H = column_from_json(d.at("problem").at("H"));
      const Matrix L1 = column_from_json(d.at("gains").at("L1")), L2 = column_from_json(d.at("gains").at("L2"));
      const json& c = d.at("certificate");
      const Matrix P = matrix_from_json(c.at("P"));
      const double mu = c.at("mu").get<double>();
      REQUIRE(check::min_eigenvalue(P) > check::eigensolver_error(P));
      // (4a): plant in mode 1, estimate in mode 2 (A2 - L2 C), multiplier lambda1; (4b): the other way, lambda2.
      const check::PwlPairLmi lmi_a(A1, A2, L2, C, H, P, c.at("lambda1").get<double>());
      const check::PwlPairLmi lmi_b(A2, A1, L1, C, H, P, c.at("lambda2").get<double>());
      double smallest_limit = std::numeric_limits<double>::infinity();
      for (const auto& [name, lmi] : {std::pair<std::string, const check::PwlPairLmi&>{"(4a)", lmi_a}, {"(4b)", lmi_b}}) {
        INFO(name << ": lambda = " << lmi.lambda << ", mu limit " << lmi.mu_limit() << " +- " << lmi.schur_error() << ", JSON "
                  << c.at("mu_limit").at(name).get<double>() << "; mu = " << mu);
        REQUIRE(lmi.lambda > 0.0);
        // The JSON's per-block limit is this block's (a swapped label or multiplier would show here).
        CHECK(std::abs(lmi.mu_limit() - c.at("mu_limit").at(name).get<double>()) <= lmi.schur_error());
        // The block holds at the reported mu: the Schur complement, which resolves mu, and the full 2n x 2n form.
        CHECK(lmi.mu_limit() >= mu - lmi.schur_error());
        CHECK(check::max_eigenvalue(lmi.full(mu)) <= lmi.full_error(mu));
        smallest_limit = std::min(smallest_limit, lmi.mu_limit());
      }
      // The reported mu is the binding block's limit: the margin is tight, not merely satisfied.
      CHECK(std::abs(smallest_limit - mu) <= std::max(lmi_a.schur_error(), lmi_b.schur_error()));
      if (paper) {
        // The verdict's sign is resolved by the full forms too: at mu = 0 (what certification
        // needs) (4a) fails by more than its rounding.
        CHECK(mu < 0.0);
        CHECK(check::max_eigenvalue(lmi_a.full(0.0)) > lmi_a.full_error(0.0));
        CHECK_FALSE(d.at("feasible").get<bool>());
      } else {
        CHECK(mu > 0.0);
        CHECK(d.at("feasible").get<bool>());
        // The rate the JSON reports, recomputed: the largest a with each block's S + a P <= 0.
        const double alpha = std::min(lmi_a.alpha_limit(P), lmi_b.alpha_limit(P));
        const double error = std::max(lmi_a.alpha_error(P), lmi_b.alpha_error(P));
        INFO("alpha " << alpha << " +- " << error << ", JSON " << c.at("alpha").get<double>());
        CHECK(std::abs(alpha - c.at("alpha").get<double>()) <= error);
        CHECK(d.at("bound").at("rate").get<double>() == c.at("alpha").get<double>());
      }
    }
  }
  SECTION("rotor: the designed gains") {
    const json d = design_json({"design", "rotor", "--json"}, 0);
    const Matrix At = matrix_from_json(d.at("problem").at("A_tilde")), C = matrix_from_json(d.at("problem").at("C"));
    const Matrix G = matrix_from_json(d.at("problem").at("G")), H = matrix_from_json(d.at("problem").at("H"));
    const Matrix L = column_from_json(d.at("gains").at("L")), K = column_from_json(d.at("gains").at("K"));
    const json& c = d.at("certificate");
    const Matrix P = matrix_from_json(c.at("P"));
    const double nu = c.at("nu").get<double>();
    const check::LureLmi14 lmi(At, L, C, G, H, K, P);
    INFO("lambda_min(Q) = " << lmi.nu() << " +- " << lmi.Q_error << ", nu = " << nu << "; equality residual " << lmi.equality_residual
                            << " (bound " << lmi.equality_bound(d.at("solver").at("variables").get<int>(), G, P, K) << ")");
    CHECK(check::min_eigenvalue(P) > check::eigensolver_error(P));
    CHECK(nu > 0.0);
    CHECK(std::abs(lmi.nu() - nu) <= lmi.Q_error);  // nu = lambda_min(Q), recomputed
    CHECK(lmi.equality_residual <= lmi.equality_bound(d.at("solver").at("variables").get<int>(), G, P, K));
    CHECK(std::abs(c.at("lambda_min_P").get<double>() - check::min_eigenvalue(P)) <= check::eigensolver_error(P));
    // The rate: alpha = lambda_min(P^-1 Q), recomputed.
    CHECK(std::abs(lmi.alpha(P) - d.at("bound").at("rate").get<double>()) <= lmi.alpha_error(P));
  }
}

TEST_CASE("lmi: hysim design fe-beam --certificate-out writes matrices that re-check (4a) and (4b) by Eigen alone", "[lmi][cli]") {
  const std::string path = std::string(HYSIM_BINARY_DIR) + "/lmi_fe_beam_certificate.json";
  const Run run = run_hysim({"design", "fe-beam", "--modes", "6", "--json", "--certificate-out", path});
  REQUIRE(run.exit_code == 0);
  const json d = json::parse(run.out);
  CHECK(d.at("feasible").get<bool>());
  CHECK(d.at("states").get<int>() == 12);
  CHECK(d.at("alpha_bracket").at("feasible").get<double>() <= d.at("alpha_bracket").at("infeasible").get<double>());
  std::ifstream file(path);
  REQUIRE(file.good());
  const json c = json::parse(file);
  const Matrix A1 = matrix_from_json(c.at("A1")), A2 = matrix_from_json(c.at("A2")), C = matrix_from_json(c.at("C"));
  const Matrix P = matrix_from_json(c.at("P"));
  const Matrix L = column_from_json(c.at("L")), H = column_from_json(c.at("H"));
  const double lambda = c.at("lambda").get<double>(), alpha = c.at("alpha").get<double>();
  REQUIRE(c.at("V").is_null());  // 12 states: certified in the plant's own coordinates
  CHECK(alpha == Approx(d.at("certificate").at("alpha").get<double>()));
  // The inequality how_to_check states, for (a, b) = (1, 2) and (2, 1), at 0.999 alpha.
  const int n = static_cast<int>(A1.rows());
  for (int pair = 0; pair < 2; ++pair) {
    const Matrix& Aa = pair == 0 ? A1 : A2;
    const Matrix& Ab = pair == 0 ? A2 : A1;
    const Matrix dvec = (Aa - Ab) * H / H.squaredNorm();
    const Matrix Acl = Ab - L * C;
    Matrix M(n + 1, n + 1);
    M.topLeftCorner(n, n) = Acl.transpose() * P + P * Acl + 0.999 * alpha * P;
    M.topRightCorner(n, 1) = P * dvec + 0.5 * lambda * H;
    M.bottomLeftCorner(1, n) = M.topRightCorner(n, 1).transpose();
    M(n, n) = -lambda;
    // The congruence by diag(T, 1) with T the design's state scaling leaves the sign unchanged.
    Vector t(n + 1);
    t << column_from_json(d.at("scaling").at("T")), 1.0;
    const Matrix Ms = t.asDiagonal() * M * t.asDiagonal();
    CHECK(hysim::lmi::max_eigenvalue(Ms) <= 1e-9 * Ms.cwiseAbs().maxCoeff());
  }
  CHECK(hysim::lmi::min_eigenvalue(P) > 0.0);
}
