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
#include "hysim/core/errors.hpp"
#include "hysim/core/run_comparison.hpp"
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

void chain_drive(double t, VectorRef u) { u[0] = 1.5 * std::sin(2.0 * t); }

}  // namespace

TEST_CASE("Friction chains with l = 8 and l = 64: per-contact phases, exact sticking, multipliers in rho(v)",
          "[moreau][chain][phases]") {
  const MoreauLinearAlgebra algebra = GENERATE(MoreauLinearAlgebra::dense, MoreauLinearAlgebra::sparse);
  for (int N : {8, 64}) {
    INFO("N = " << N << ", linear algebra " << (algebra == MoreauLinearAlgebra::sparse ? "sparse" : "dense"));
    const Chain chain = make_chain(N);
    REQUIRE_THROWS(chain.map.phase_count());  // 3^N phases: too many to enumerate
    MoreauOptions options;
    options.h = 1e-3;
    options.t_end = 6.0;
    options.linear_algebra = algebra;
    MoreauState state = make_moreau_state(LureInclusion{chain.system, chain.map}, Vector::Zero(2 * N), 0.0, chain_drive);
    HybridArc arc;
    const MoreauSummary summary = simulate_moreau(LureInclusion{chain.system, chain.map}, state, options, arc);
    REQUIRE(summary.ok());
    REQUIRE(summary.max_step_residual < 1e-9);
    REQUIRE(summary.jumps >= 4);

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
      chain_drive(arc.time(s + 1), u);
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

namespace {

struct ChainRun {
  HybridArc arc;
  MoreauSummary summary;
};

ChainRun run_chain(const Chain& chain, MoreauLinearAlgebra algebra, double t_end) {
  MoreauOptions options;
  options.h = 1e-3;
  options.t_end = t_end;
  options.linear_algebra = algebra;
  const int n = chain.system.state_dim();
  ChainRun run;
  MoreauState state = make_moreau_state(LureInclusion{chain.system, chain.map}, Vector::Zero(n), 0.0, chain_drive);
  run.summary = simulate_moreau(LureInclusion{chain.system, chain.map}, state, options, run.arc);
  return run;
}

}  // namespace

TEST_CASE("Dense and sparse linear algebra give the same chain runs (N = 8, 40)", "[moreau][chain][sparse]") {
  for (int N : {8, 40}) {
    INFO("N = " << N);
    const Chain chain = make_chain(N);
    const ChainRun dense = run_chain(chain, MoreauLinearAlgebra::dense, 6.0);
    const ChainRun sparse = run_chain(chain, MoreauLinearAlgebra::sparse, 6.0);
    REQUIRE(dense.summary.ok());
    REQUIRE(sparse.summary.ok());
    REQUIRE(sparse.summary.max_step_residual < 1e-9);
    REQUIRE(dense.summary.jumps >= 4);
    REQUIRE(sparse.summary.jumps == dense.summary.jumps);
    REQUIRE(sparse.summary.stick_steps == dense.summary.stick_steps);
    // Identical phase-change logs: same labels at the same times (the same steps).
    const EventMatch same_steps = match_events(sparse.arc, dense.arc, 0.0);
    INFO(sparse.arc.events().size() << " sparse events, " << dense.arc.events().size() << " dense");
    REQUIRE(same_steps.same_sequence);
    REQUIRE(same_steps.complete());
    REQUIRE(sparse.arc.mode_names() == dense.arc.mode_names());
    // The same states at every sample, to rounding.
    REQUIRE(sparse.arc.size() == dense.arc.size());
    double worst = 0.0;
    for (std::size_t k = 0; k < dense.arc.size(); ++k) {
      REQUIRE(sparse.arc.time(k) == dense.arc.time(k));
      REQUIRE(sparse.arc.mode(k) == dense.arc.mode(k));
      const Eigen::Map<const Vector> a = dense.arc.state(k), b = sparse.arc.state(k);
      worst = std::max(worst, (a - b).lpNorm<Eigen::Infinity>() / (1.0 + a.lpNorm<Eigen::Infinity>()));
    }
    INFO("largest relative state difference " << worst);
    REQUIRE(worst < 1e-10);
  }
}

TEST_CASE("The automatic choice takes the sparse path for a long chain and the dense one for a short chain",
          "[moreau][chain][sparse]") {
  for (const auto& [N, expected] : {std::pair{8, MoreauLinearAlgebra::dense}, std::pair{40, MoreauLinearAlgebra::sparse}}) {
    INFO("N = " << N);
    const Chain chain = make_chain(N);
    const MoreauStepper stepper(LureInclusion{chain.system, chain.map}, MoreauOptions{});
    const MoreauLinearAlgebraInfo info = stepper.linear_algebra();
    REQUIRE(info.sparse == (expected == MoreauLinearAlgebra::sparse));
    if (info.sparse) {  // a chain reordered is a band of constant width, whatever N
      REQUIRE(info.lower_bandwidth <= 6);
      REQUIRE(info.upper_bandwidth <= 6);
    }
    // The two paths differ only by rounding, so the choice also shows in the states' last bits:
    // the automatic run matches the forced path's run bit for bit.
    const ChainRun automatic = run_chain(chain, MoreauLinearAlgebra::automatic, 1.0);
    const ChainRun forced = run_chain(chain, expected, 1.0);
    REQUIRE(automatic.arc.size() == forced.arc.size());
    for (std::size_t k = 0; k < forced.arc.size(); ++k) REQUIRE((automatic.arc.state(k).array() == forced.arc.state(k).array()).all());
  }
}

TEST_CASE("The sparse path on a system that is not a chain: coupled multipliers, feedthrough, theta = 1/2 splitting",
          "[moreau][sparse]") {
  // 40 states in a ring of springs with cross links, 12 contacts whose G columns touch two masses
  // and whose H rows read two velocities (M is not diagonal), D != 0, theta = 1/2 (so the
  // theta-splitting's explicit part goes through the sparse predict as well), saturations among
  // the Coulomb contacts (resolvent slopes strictly between 0 and 1).
  const int N = 20, n = 2 * N, l = 12;
  Matrix A = Matrix::Zero(n, n), B = Matrix::Zero(n, 1), G = Matrix::Zero(n, l), H = Matrix::Zero(l, n), D = Matrix::Zero(l, 1);
  for (int i = 0; i < N; ++i) {
    A(i, N + i) = 1.0;
    const int next = (i + 1) % N, far = (i + 7) % N;
    A(N + i, i) -= 2.5;
    A(N + i, next) += 1.0;
    A(N + i, (i + N - 1) % N) += 1.0;
    A(N + i, far) += 0.25;
    A(N + i, i) -= 0.25;
    A(N + i, N + i) = -0.1;
  }
  B(N, 0) = 1.0;
  std::vector<std::shared_ptr<const ScalarSetValuedMap>> contacts;
  for (int c = 0; c < l; ++c) {
    const int a = N + c, b = N + (c + 1) % N;
    G(a, c) = 1.0;
    G(b, c) = 0.5;
    H(c, a) = 1.0;
    H(c, b) = 0.5;
    D(c, 0) = 0.01 * (c % 2);
    if (c % 3 == 2) {  // single-valued: all of it goes by the theta-rule (ThetaSplitMap's smooth part)
      contacts.push_back(std::make_shared<const Saturation>(0.5, 0.08));
    } else {
      contacts.push_back(std::make_shared<const SignMap>(-0.05 - 0.02 * (c % 4), 0.05 + 0.02 * (c % 4)));
    }
  }
  const LureSystem system{.A = A, .B = B, .C = Matrix::Zero(0, n), .G = G, .H = H, .D = D};
  const DiagonalMap map(contacts);
  auto run = [&](MoreauLinearAlgebra algebra) {
    MoreauOptions options;
    options.h = 2e-3;
    options.t_end = 4.0;
    options.theta = 0.5;
    options.linear_algebra = algebra;
    ChainRun r;
    MoreauState state = make_moreau_state(LureInclusion{system, map}, Vector::Zero(n), 0.0, chain_drive);
    r.summary = simulate_moreau(LureInclusion{system, map}, state, options, r.arc);
    return r;
  };
  const ChainRun dense = run(MoreauLinearAlgebra::dense), sparse = run(MoreauLinearAlgebra::sparse);
  REQUIRE(dense.summary.ok());
  REQUIRE(sparse.summary.ok());
  REQUIRE(dense.summary.jumps >= 4);
  REQUIRE(match_events(sparse.arc, dense.arc).same_sequence);
  REQUIRE(sparse.arc.size() == dense.arc.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < dense.arc.size(); ++k) {
    const Eigen::Map<const Vector> a = dense.arc.state(k), b = sparse.arc.state(k);
    worst = std::max(worst, (a - b).lpNorm<Eigen::Infinity>() / (1.0 + a.lpNorm<Eigen::Infinity>()));
  }
  INFO("largest relative state difference " << worst);
  REQUIRE(worst < 1e-10);
}

TEST_CASE("The sparse path reports a singular implicit part and a multiplier that does not oppose v", "[moreau][sparse]") {
  Chain chain = make_chain(20);
  MoreauOptions options;
  options.linear_algebra = MoreauLinearAlgebra::sparse;
  LureSystem wrong_sign = chain.system;
  wrong_sign.G(20 + 3, 3) = -1.0;
  REQUIRE_THROWS_AS(MoreauStepper(LureInclusion{wrong_sign, chain.map}, options), ModelError);
  REQUIRE_THROWS_WITH(MoreauStepper(LureInclusion{wrong_sign, chain.map}, options), Catch::Contains("M(3,3)"));
  LureSystem singular = chain.system;
  singular.A = Matrix::Identity(40, 40) / (options.h * options.theta);  // I - h theta A = 0
  REQUIRE_THROWS_WITH(MoreauStepper(LureInclusion{singular, chain.map}, options), Catch::Contains("singular"));
  options.linear_algebra = static_cast<MoreauLinearAlgebra>(7);
  REQUIRE(options.validate().find("linear_algebra") != std::string::npos);
  REQUIRE_THROWS_AS(MoreauStepper(LureInclusion{chain.system, chain.map}, options), ArgumentError);
}

TEST_CASE("The sparse path with one contact (l = 1), a shortened last step and step_to agrees with the dense path",
          "[moreau][sparse]") {
  const Chain chain = make_chain(1);
  for (const double t_end : {3.0, 3.0004321}) {  // the second ends on a shortened step
    INFO("t_end = " << t_end);
    const ChainRun dense = run_chain(chain, MoreauLinearAlgebra::dense, t_end);
    const ChainRun sparse = run_chain(chain, MoreauLinearAlgebra::sparse, t_end);
    REQUIRE(sparse.summary.ok());
    REQUIRE(dense.summary.jumps >= 2);
    REQUIRE(match_events(sparse.arc, dense.arc).same_sequence);
    REQUIRE(sparse.arc.size() == dense.arc.size());
    for (std::size_t k = 0; k < dense.arc.size(); ++k)
      REQUIRE((dense.arc.state(k) - sparse.arc.state(k)).lpNorm<Eigen::Infinity>() < 1e-12);
  }
  const Chain chain8 = make_chain(8);
  MoreauOptions options;
  MoreauState states[2] = {make_moreau_state(LureInclusion{chain8.system, chain8.map}, Vector::Zero(16), 0.0, chain_drive),
                           make_moreau_state(LureInclusion{chain8.system, chain8.map}, Vector::Zero(16), 0.0, chain_drive)};
  for (int p = 0; p < 2; ++p) {
    options.linear_algebra = p == 0 ? MoreauLinearAlgebra::dense : MoreauLinearAlgebra::sparse;
    MoreauStepper stepper(LureInclusion{chain8.system, chain8.map}, options);
    for (int k = 1; k <= 400; ++k) REQUIRE(stepper.step_to(k * 0.0037, states[p]).ok);  // h = 3.7e-3, not options.h
  }
  REQUIRE((states[0].x - states[1].x).lpNorm<Eigen::Infinity>() < 1e-10 * (1.0 + states[0].x.lpNorm<Eigen::Infinity>()));
  REQUIRE(states[0].regions == states[1].regions);
  REQUIRE(states[0].jump_index >= 2);
  REQUIRE(states[0].jump_index == states[1].jump_index);
}
