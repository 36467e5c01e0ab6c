// `hysim design beam|rotor [--objective decay|gain|feasible] [--mu M | --nu V] [--json]`: every
// objective and fixed parameter the README shows, its certificate rebuilt from the JSON's own
// matrices (both of (4a)-(4b) for the beam, (14) and its equality for the rotor), the gains equal to
// the library's design with the same options, the bound from the certificate, and the text output
// stating the JSON's figures. (lmi_design_cli_test covers --verify-paper and the rotor's default.)
#include <catch2/catch.hpp>

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_checks.hpp"
#include "hysim/core/lmi/eigen_checks.hpp"
#include "run_hysim.hpp"

using nlohmann::json;
using namespace hysim;
using namespace hysim::test;

namespace {

// A block of an LMI "<= 0" holds when its largest eigenvalue is at most 1e-9 of its largest entry:
// the re-check's own tolerance (PwlDesignOptions::check_tolerance), needed because the full
// (4a)-(4b) are singular by construction (rank-one lower right block), so their top eigenvalue is 0
// up to the rounding of entries as large as the block's scale.
bool negative_semidefinite(const Matrix& F) { return lmi::max_eigenvalue(F) <= 1e-9 * F.cwiseAbs().maxCoeff(); }

// (4a) (plant in mode 1, estimate in mode 2) and (4b) (plant in mode 2, estimate in mode 1) of the
// beam at the given rate term R (mu I, or alpha P for the coordinate-free rate), from the JSON.
void check_beam_certificate(const json& d, double mu) {
  const Matrix A1 = matrix_from_json(d.at("problem").at("A1")), A2 = matrix_from_json(d.at("problem").at("A2")), C = matrix_from_json(d.at("problem").at("C"));
  const Matrix H = column_from_json(d.at("problem").at("H"));
  const Matrix L1 = column_from_json(d.at("gains").at("L1")), L2 = column_from_json(d.at("gains").at("L2"));
  const Matrix P = matrix_from_json(d.at("certificate").at("P"));
  const double lambda1 = d.at("certificate").at("lambda1").get<double>(), lambda2 = d.at("certificate").at("lambda2").get<double>();
  const double alpha = d.at("certificate").at("alpha").get<double>();
  CHECK(lmi::min_eigenvalue(P) > 0.0);
  CHECK(lambda1 >= 0.0);
  CHECK(lambda2 >= 0.0);
  const Matrix HH = H * H.transpose();
  const int n = static_cast<int>(P.rows());
  const auto block = [&](const Matrix& Aa, const Matrix& Ab, const Matrix& Lb, double lambda, const Matrix& rate) {
    const Matrix Acl = Ab - Lb * C;
    const Matrix off = P * (Aa - Ab) + 0.5 * lambda * HH;
    Matrix F(2 * n, 2 * n);
    F << Acl.transpose() * P + P * Acl + rate, off, off.transpose(), -lambda * HH;
    return F;
  };
  const Matrix muI = mu * Matrix::Identity(n, n), alphaP = alpha * P;
  CHECK(negative_semidefinite(block(A1, A2, L2, lambda1, muI)));     // (4a) at mu
  CHECK(negative_semidefinite(block(A2, A1, L1, lambda2, muI)));     // (4b) at mu
  CHECK(negative_semidefinite(block(A1, A2, L2, lambda1, alphaP)));  // the same with alpha P: Vdot <= -alpha V
  CHECK(negative_semidefinite(block(A2, A1, L1, lambda2, alphaP)));
  // The bound (5): e'e(t) <= lambda_max(P) / lambda_min(P) e'e(0) exp(-alpha t).
  CHECK(d.at("bound").at("rate").get<double>() == alpha);
  CHECK(d.at("bound").at("prefactor").get<double>() == Approx(lmi::max_eigenvalue(P) / lmi::min_eigenvalue(P)).epsilon(1e-9));
  CHECK(d.at("certificate").at("lambda_min_P").get<double>() == Approx(lmi::min_eigenvalue(P)).epsilon(1e-9));
}

// (14) for the rotor: (A~ - L C)' P + P (A~ - L C) + nu I <= 0 and G' P = H - K C (to the
// equality's own re-check tolerance, 1e-9 of its size), with A~ = A - m G H.
void check_rotor_certificate(const json& d, double nu) {
  const Matrix A = matrix_from_json(d.at("problem").at("A")), At = matrix_from_json(d.at("problem").at("A_tilde")), C = matrix_from_json(d.at("problem").at("C"));
  const Matrix G = matrix_from_json(d.at("problem").at("G")), H = matrix_from_json(d.at("problem").at("H"));
  const double m = d.at("problem").at("m").get<double>();
  CHECK((At - (A - m * G * H)).cwiseAbs().maxCoeff() <= 1e-12 * A.cwiseAbs().maxCoeff());
  const Matrix L = column_from_json(d.at("gains").at("L")), K = column_from_json(d.at("gains").at("K"));
  const Matrix P = matrix_from_json(d.at("certificate").at("P"));
  CHECK(lmi::min_eigenvalue(P) > 0.0);
  const Matrix Acl = At - L * C;
  const Matrix F = Acl.transpose() * P + P * Acl + nu * Matrix::Identity(3, 3);
  CHECK(negative_semidefinite(F));
  const Matrix equality = G.transpose() * P - (H - K * C);
  CHECK(equality.cwiseAbs().maxCoeff() <= 1e-9 * std::max(1.0, (H - K * C).cwiseAbs().maxCoeff()));
  const double alpha = d.at("certificate").at("alpha").get<double>();
  CHECK(negative_semidefinite(Acl.transpose() * P + P * Acl + alpha * P));  // Vdot <= -alpha V
  CHECK(d.at("bound").at("rate").get<double>() == alpha);
  CHECK(d.at("bound").at("prefactor").get<double>() == Approx(lmi::max_eigenvalue(P) / lmi::min_eigenvalue(P)).epsilon(1e-9));
}

}  // namespace

TEST_CASE("cli: design beam, each objective and --mu: certificates rebuilt from the JSON, the library's gains, alpha = 70.7",
          "[cli][design]") {
  const models::PaperBeam beam = models::paper_beam();
  struct Case {
    std::vector<std::string> args;
    DesignObjective objective;
    double mu;  ///< fixed by --mu (0: the design's own)
  };
  const std::vector<Case> cases{{{"design", "beam"}, DesignObjective::max_decay, 0.0},
                                {{"design", "beam", "--objective", "gain"}, DesignObjective::min_gain, 0.0},
                                {{"design", "beam", "--mu", "0.01"}, DesignObjective::min_gain, 0.01},
                                {{"design", "beam", "--objective", "feasible", "--mu", "0.01"}, DesignObjective::feasibility, 0.01}};
  for (const Case& c : cases) {
    INFO(show(c.args));
    const json d = run_json(c.args);
    CHECK(d.at("status") == "certified");
    CHECK(d.at("objective") == std::string(to_string(c.objective)));
    const double mu = d.at("certificate").at("mu").get<double>();
    if (c.mu > 0) CHECK(mu >= c.mu * (1 - 1e-9));  // the fixed mu is a constraint the certificate meets
    check_beam_certificate(d, c.mu > 0 ? c.mu : mu);
    // The library's design with the same options gives the same gains (same solver, same data).
    PwlDesignOptions options;
    options.objective = c.objective;
    options.mu = c.mu;
    const PwlObserverDesign lib = design_pwl_observer(PwlSystem::from(beam.system()), options);
    REQUIRE(lib.ok());
    CHECK(d.at("gains").at("L1") == column_json(lib.L[0]));
    CHECK(d.at("gains").at("L2") == column_json(lib.L[1]));
    CHECK(d.at("certificate").at("alpha").get<double>() == lib.certificate.alpha);
    if (c.objective == DesignObjective::max_decay) {
      // README: synthesised gains are certified, alpha = 70.7 1/s (three digits).
      CHECK(std::abs(d.at("certificate").at("alpha").get<double>() - 70.7) <= 0.05);
    }
  }
}

TEST_CASE("cli: design rotor, each objective and --nu: certificates rebuilt from the JSON, the library's gains", "[cli][design]") {
  const LureDesignOptions base = rotor_design_options();
  struct Case {
    std::vector<std::string> args;
    DesignObjective objective;
    double nu;
  };
  const std::vector<Case> cases{{{"design", "rotor", "--objective", "gain"}, DesignObjective::min_gain, 0.0},
                                {{"design", "rotor", "--nu", "0.05"}, DesignObjective::min_gain, 0.05},
                                {{"design", "rotor", "--objective", "feasible", "--nu", "0.05"}, DesignObjective::feasibility, 0.05}};
  for (const Case& c : cases) {
    INFO(show(c.args));
    const json d = run_json(c.args);
    CHECK(d.at("status") == "certified");
    CHECK(d.at("objective") == std::string(to_string(c.objective)));
    const double nu = d.at("certificate").at("nu").get<double>();
    if (c.nu > 0) CHECK(nu >= c.nu * (1 - 1e-9));
    check_rotor_certificate(d, c.nu > 0 ? c.nu : nu);
    CHECK(d.at("problem").at("m").get<double>() == base.loop_slope);
    LureDesignOptions options = base;
    options.objective = c.objective;
    options.nu = c.nu;
    const LureObserverDesign lib = design_lure_observer(models::paper_rotor().system(), options);
    REQUIRE(lib.ok());
    CHECK(d.at("gains").at("L") == column_json(lib.L));
    CHECK(d.at("gains").at("K") == column_json(lib.K));
    CHECK(d.at("certificate").at("alpha").get<double>() == lib.certificate.alpha);
  }
}

TEST_CASE("cli: design without --json prints the JSON's gains and bound", "[cli][design]") {
  // The text prints gains with 6 significant digits ({:.6g}: within 5e-6 of their size) and the
  // bound with 4 (5e-4).
  const auto entries = [](const std::string& text, const std::string& marker) {
    const std::size_t at = text.find(marker);
    INFO("'" << marker << "' in:\n" << text);
    REQUIRE(at != std::string::npos);
    const std::string inside = text.substr(at + marker.size(), text.find(']', at) - at - marker.size());
    std::vector<double> values;
    std::istringstream s(inside);
    for (double v; s >> v;) values.push_back(v);
    return values;
  };
  const auto close = [](const std::vector<double>& printed, const json& values, double digits) {
    REQUIRE(printed.size() == values.size());
    for (std::size_t i = 0; i < printed.size(); ++i) CHECK(std::abs(printed[i] - values[i].get<double>()) <= digits * std::abs(values[i].get<double>()));
  };
  const auto bound = [](const std::string& text) {
    const std::size_t at = text.find("bound: e'e(t) <= ");
    REQUIRE(at != std::string::npos);
    const double prefactor = std::stod(text.substr(at + 17));
    const std::size_t rate_at = text.find("exp(-", at);
    REQUIRE(rate_at != std::string::npos);
    return std::pair<double, double>{prefactor, std::stod(text.substr(rate_at + 5))};
  };
  {
    const Run text = run_hysim({"design", "beam"});
    REQUIRE(text.exit_code == 0);
    const json d = run_json({"design", "beam"});
    close(entries(text.out, "  L1 = ["), d.at("gains").at("L1"), 5e-6);
    close(entries(text.out, "  L2 = ["), d.at("gains").at("L2"), 5e-6);
    const auto [prefactor, rate] = bound(text.out);
    CHECK(std::abs(prefactor - d.at("bound").at("prefactor").get<double>()) <= 5e-4 * prefactor);
    CHECK(std::abs(rate - d.at("bound").at("rate").get<double>()) <= 5e-4 * rate);
  }
  {
    const Run text = run_hysim({"design", "rotor", "--nu", "0.05"});
    REQUIRE(text.exit_code == 0);
    const json d = run_json({"design", "rotor", "--nu", "0.05"});
    close(entries(text.out, "  L = ["), d.at("gains").at("L"), 5e-6);
    close(entries(text.out, ", K = ["), d.at("gains").at("K"), 5e-6);
    const auto [prefactor, rate] = bound(text.out);
    CHECK(std::abs(prefactor - d.at("bound").at("prefactor").get<double>()) <= 5e-4 * prefactor);
    CHECK(std::abs(rate - d.at("bound").at("rate").get<double>()) <= 5e-4 * rate);
  }
}
