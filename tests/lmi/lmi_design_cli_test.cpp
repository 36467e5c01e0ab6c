// `hysim design`: the JSON it prints is complete enough to re-check the certificate from it alone.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <string>

#include "../cli/run_hysim.hpp"
#include "hysim/core/lmi/eigen_checks.hpp"
#include "hysim/core/types.hpp"

using hysim::Matrix;
using nlohmann::json;
using hysim::test::Run;
using hysim::test::run_hysim;

namespace {

Matrix rows(const json& j) {
  Matrix M(static_cast<int>(j.size()), static_cast<int>(j.at(0).size()));
  for (int i = 0; i < M.rows(); ++i)
    for (int k = 0; k < M.cols(); ++k) M(i, k) = j.at(i).at(k).get<double>();
  return M;
}

Matrix column(const json& j) {
  Matrix v(static_cast<int>(j.size()), 1);
  for (int i = 0; i < v.rows(); ++i) v(i, 0) = j.at(i).get<double>();
  return v;
}

}  // namespace

TEST_CASE("lmi: hysim design rotor --json gives gains and a certificate that re-check from the JSON alone", "[lmi][cli]") {
  const Run run = run_hysim({"design", "rotor", "--json"});
  REQUIRE(run.exit_code == 0);
  const json d = json::parse(run.out);
  CHECK(d.at("feasible").get<bool>());
  const Matrix At = rows(d.at("problem").at("A_tilde")), C = rows(d.at("problem").at("C"));
  const Matrix G = rows(d.at("problem").at("G")), H = rows(d.at("problem").at("H"));
  const Matrix A = rows(d.at("problem").at("A"));
  const double m = d.at("problem").at("m").get<double>();
  CHECK((At - (A - m * G * H)).cwiseAbs().maxCoeff() < 1e-12);
  const Matrix L = column(d.at("gains").at("L")), K = column(d.at("gains").at("K"));
  const Matrix P = rows(d.at("certificate").at("P"));
  const double nu = d.at("certificate").at("nu").get<double>();
  const Matrix Acl = At - L * C;
  const Matrix block = Acl.transpose() * P + P * Acl + nu * Matrix::Identity(3, 3);
  CHECK(hysim::lmi::min_eigenvalue(P) > 0.0);
  CHECK(nu > 0.0);
  CHECK(hysim::lmi::max_eigenvalue(block) <= 1e-9 * block.cwiseAbs().maxCoeff());
  CHECK((G.transpose() * P - (H - K * C)).cwiseAbs().maxCoeff() < 1e-9);
  CHECK(d.at("certificate").at("lambda_min_P").get<double>() == Approx(hysim::lmi::min_eigenvalue(P)));
  CHECK(d.at("certificate").at("max_eig_lmi").contains("(14)"));
  CHECK(d.at("certificate").contains("equality_residual"));
  CHECK(d.at("bound").at("rate").get<double>() > 0.0);
  CHECK(d.at("bound").at("formula").get<std::string>().find("exp") != std::string::npos);
  CHECK(d.at("solve_time_s").get<double>() >= 0.0);
}

TEST_CASE("lmi: hysim design beam --verify-paper --json states the verdict on the paper's gains with its margin", "[lmi][cli]") {
  const Run run = run_hysim({"design", "beam", "--verify-paper", "--json"});
  const json d = json::parse(run.out);
  // The paper's beam gains fail (4a)-(4b): an infeasible design exits 1, with mu = -1.9e-4.
  CHECK(run.exit_code == 1);
  CHECK_FALSE(d.at("feasible").get<bool>());
  CHECK(d.at("status") == "infeasible");
  CHECK(d.at("certificate").at("mu").get<double>() == Approx(-1.9e-4).margin(0.05e-4));
  CHECK(d.at("mode") == "verification");
  const Matrix A1 = rows(d.at("problem").at("A1")), A2 = rows(d.at("problem").at("A2")), C = rows(d.at("problem").at("C"));
  const Matrix H = column(d.at("problem").at("H"));
  const Matrix L1 = column(d.at("gains").at("L1")), L2 = column(d.at("gains").at("L2"));
  CHECK((L1 - column(d.at("paper_gains").at("L1"))).cwiseAbs().maxCoeff() == 0.0);
  const Matrix P = rows(d.at("certificate").at("P"));
  const double mu = d.at("certificate").at("mu").get<double>();
  const double lambda1 = d.at("certificate").at("lambda1").get<double>();
  // (4a) from the JSON's own matrices: holds at the reported mu, whatever its sign.
  const Matrix dA = A1 - A2, HH = H * H.transpose();
  const Matrix Acl = A2 - L2 * C;
  const Matrix off = P * dA + 0.5 * lambda1 * HH;
  Matrix F(12, 12);
  F << Acl.transpose() * P + P * Acl + mu * Matrix::Identity(6, 6), off, off.transpose(), -lambda1 * HH;
  CHECK(hysim::lmi::max_eigenvalue(F) <= 1e-9 * F.cwiseAbs().maxCoeff());
  CHECK(mu < 0.0);
  CHECK(d.at("certificate").at("max_eig_lmi").contains("(4a)"));
  CHECK(d.at("certificate").at("max_eig_lmi").contains("(4b)"));
  CHECK(d.at("certificate").contains("lambda2"));
}

TEST_CASE("lmi: hysim design refuses contradictory arguments with the bad-input exit code", "[lmi][cli]") {
  CHECK(run_hysim({"design", "rotor", "--mu", "1"}).exit_code == 2);
  CHECK(run_hysim({"design", "beam", "--nu", "1"}).exit_code == 2);
  CHECK(run_hysim({"design", "beam", "--objective", "decay", "--mu", "1"}).exit_code == 2);
  CHECK(run_hysim({"design", "pendulum"}).exit_code == 2);  // an unknown system is bad input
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
