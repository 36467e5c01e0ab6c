// A chain of N masses, each with a Coulomb friction contact, springs between neighbours (and to a
// wall at each end), the first mass forced: l = N sign components, 3^N phases. Nothing enumerates
// them: the run names only the combinations it visits and logs one event per changed contact.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <regex>
#include <set>
#include <string>

#include "hysim/core/set_valued/piecewise_linear_maps.hpp"
#include "hysim/solvers/moreau.hpp"

using namespace hysim;

namespace {

struct Chain {
  LureSystem system;
  DiagonalMap map;
  Matrix K;        // stiffness
  double c = 0.05;  // viscous damping of each mass
  std::vector<double> Fc;
};

// x = (q_1..q_N, p_1..p_N), p_i' = -(K q)_i - c p_i + [i = 1] u - lambda_i, lambda_i in Fc_i Sign(p_i).
Chain make_chain(int N) {
  Chain chain;
  chain.K = Matrix::Zero(N, N);
  for (int i = 0; i < N; ++i) {
    chain.K(i, i) = 2.0;
    if (i > 0) chain.K(i, i - 1) = -1.0;
    if (i + 1 < N) chain.K(i, i + 1) = -1.0;
  }
  Matrix A = Matrix::Zero(2 * N, 2 * N), B = Matrix::Zero(2 * N, 1), G = Matrix::Zero(2 * N, N), H = Matrix::Zero(N, 2 * N);
  A.topRightCorner(N, N).setIdentity();
  A.bottomLeftCorner(N, N) = -chain.K;
  A.bottomRightCorner(N, N) = -chain.c * Matrix::Identity(N, N);
  B(N, 0) = 1.0;
  G.bottomRows(N).setIdentity();
  H.rightCols(N).setIdentity();
  chain.system = LureSystem{.A = A, .B = B, .C = Matrix::Zero(0, 2 * N), .G = G, .H = H};
  std::vector<std::shared_ptr<const ScalarSetValuedMap>> contacts;
  for (int i = 0; i < N; ++i) {
    chain.Fc.push_back(0.1 + 0.05 * (i % 3));
    contacts.push_back(std::make_shared<const SignMap>(-chain.Fc.back(), chain.Fc.back()));
  }
  chain.map = DiagonalMap(contacts);
  return chain;
}

void forcing(double t, VectorRef u) { u[0] = 1.5 * std::sin(2.0 * t); }

}  // namespace

TEST_CASE("Friction chains with l = 8 and l = 64: per-contact phases, exact sticking, multipliers in rho(v)",
          "[moreau][chain][phases]") {
  for (int N : {8, 64}) {
    INFO("N = " << N);
    const Chain chain = make_chain(N);
    REQUIRE_THROWS(chain.map.phase_count());  // 3^N phases: too many to enumerate
    MoreauOptions options;
    options.h = 1e-3;
    options.t_end = 6.0;
    MoreauState state = make_moreau_state(chain.system, chain.map, Vector::Zero(2 * N), 0.0, forcing);
    HybridArc arc;
    const MoreauSummary summary = simulate_moreau(chain.system, chain.map, state, options, arc);
    REQUIRE(summary.ok());
    REQUIRE(summary.max_step_residual < 1e-9);
    REQUIRE(summary.phase_changes >= 4);

    // Modes are the visited combinations only, each naming all N contacts; labels name one contact.
    REQUIRE(arc.mode_names().size() <= arc.events().size() + 1);
    for (const std::string& name : arc.mode_names()) REQUIRE(std::count(name.begin(), name.end(), ',') == N - 1);
    const std::regex label("c([0-9]+):(slip\\+|slip-|stick)->(slip\\+|slip-|stick)");
    std::set<int> moved;
    for (std::size_t e = 0; e < arc.events().size(); ++e) {
      std::smatch m;
      REQUIRE(std::regex_match(arc.event_label(e), m, label));
      moved.insert(std::stoi(m[1]));
      // The event changes that one contact's token of the mode name and no other.
      const int i = std::stoi(m[1]);
      const std::string& a = arc.mode_names()[arc.events()[e].from];
      const std::string& b = arc.mode_names()[arc.events()[e].to];
      auto tokens = [](const std::string& s) {
        std::vector<std::string> out;
        std::size_t start = 0;
        for (std::size_t k = 0; k <= s.size(); ++k)
          if (k == s.size() || s[k] == ',') out.push_back(s.substr(start, k - start)), start = k + 1;
        return out;
      };
      const auto ta = tokens(a), tb = tokens(b);
      for (int k = 0; k < N; ++k) REQUIRE((ta[k] == tb[k]) == (k != i));
      REQUIRE(ta[i] + "->" + tb[i] == arc.event_label(e).substr(arc.event_label(e).find(':') + 1));
    }
    REQUIRE(moved.size() >= 2);

    // From the arc alone: stuck velocities are exactly zero, and the multiplier that the step
    // applied, recomputed from two consecutive samples by the backward Euler velocity update
    //   lambda = (p_k - p_{k+1}) / h - (K q_{k+1})_i - c p_{k+1,i} + [i = 0] u(t_{k+1}),
    // lies in Fc_i Sign(p_{k+1,i}).
    long stuck_samples = 0, slipping_samples = 0;
    Vector u(1);
    for (std::size_t s = 0; s + 1 < arc.size(); ++s) {
      if (arc.time(s + 1) == arc.time(s)) continue;  // the sample before a jump
      const Eigen::Map<const Vector> before = arc.state(s), after = arc.state(s + 1);
      if (std::abs(arc.time(s + 1) - arc.time(s) - options.h) > 1e-9) continue;
      std::size_t last_at_time = s + 1;  // after the jumps at that time, if any
      while (last_at_time + 1 < arc.size() && arc.time(last_at_time + 1) == arc.time(s + 1)) ++last_at_time;
      const std::string& mode = arc.mode_names()[arc.mode(last_at_time)];
      forcing(arc.time(s + 1), u);
      const Vector q = after.head(N), p_next = after.tail(N), p = before.tail(N);
      const Vector spring = chain.K * q;
      std::size_t token_start = 0;
      for (int i = 0; i < N; ++i) {
        const std::size_t token_end = std::min(mode.find(',', token_start), mode.size());
        const bool stick_named = mode.compare(token_start, token_end - token_start, "stick") == 0;
        token_start = token_end + 1;
        double lambda = (p[i] - p_next[i]) / options.h - spring[i] - chain.c * p_next[i] + (i == 0 ? u[0] : 0.0);
        if (stick_named) {
          REQUIRE(p_next[i] == 0.0);
          ++stuck_samples;
        }
        if (p_next[i] == 0.0) {
          REQUIRE(std::abs(lambda) <= chain.Fc[i] + 1e-8);
        } else {
          REQUIRE(lambda == Approx(std::copysign(chain.Fc[i], p_next[i])).margin(1e-8));
          ++slipping_samples;
        }
      }
    }
    REQUIRE(stuck_samples > 1000);
    REQUIRE(slipping_samples > 1000);
  }
}
