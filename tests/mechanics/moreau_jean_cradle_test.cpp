// Moreau–Jean on Newton's cradle: momentum to round-off and energy never increasing; with gaps
// the sequential result (the last ball leaves with v0, the others rest); with zero gaps what the
// simultaneous Newton law gives, computed here by hand for three balls.
#include <catch2/catch.hpp>

#include "hysim/models/mechanical_model.hpp"
#include "hysim/solvers/moreau_jean.hpp"

using namespace hysim;

namespace {

struct CradleRun {
  models::MechanicalModel model;
  HybridArc arc;
  MoreauJeanSummary summary;
  MoreauJeanState state;
};

CradleRun run_cradle(const models::NewtonCradleParameters& p, double h, double t_end) {
  CradleRun run{models::newton_cradle(p), {}, {}, {}};
  run.state = make_moreau_jean_state(run.model.system, run.model.q0, run.model.v0);
  MoreauJeanOptions options;
  options.h = h;
  options.t_end = t_end;
  run.summary = simulate_moreau_jean(run.model.system, run.state, options, run.arc);
  return run;
}

}  // namespace

TEST_CASE("Moreau-Jean cradle with gaps: momentum exact, energy not increasing, the sequential result", "[moreau_jean][cradle]") {
  for (int balls : {2, 5, 16}) {
    INFO(balls << " balls");
    const CradleRun run = run_cradle({.balls = balls, .gap = 1e-3, .restitution = 1.0, .v0 = 1.0}, 1e-5, 0.1);
    REQUIRE(run.summary.ok());
    const int n = balls;
    double worst_momentum = 0.0, previous = INFINITY, worst_rise = -INFINITY;
    for (std::size_t i = 0; i < run.arc.size(); ++i) {
      const auto v = run.arc.state(i).tail(n);
      worst_momentum = std::max(worst_momentum, std::abs(v.sum() - 1.0));
      const double E = 0.5 * v.squaredNorm();
      worst_rise = std::max(worst_rise, E - previous);
      previous = E;
    }
    CHECK(worst_momentum <= 1e-14 * n);
    CHECK(worst_rise <= 1e-14);
    // The pulse went down the line: the last ball carries v0, the others rest (e = 1).
    CHECK(run.state.v[n - 1] == Approx(1.0).margin(1e-12));
    CHECK(run.state.v.head(n - 1).cwiseAbs().maxCoeff() < 1e-12);
    CHECK(run.summary.impacts == n - 1);
  }
}

TEST_CASE("Moreau-Jean cradle with zero gaps: the simultaneous Newton law, stated", "[moreau_jean][cradle]") {
  // Three touching balls, the first hit at 1 m/s, e = 1. The law on both contacts at once,
  // 0 <= U+ + e U- ⊥ P >= 0 with U = (v1 - v0, v2 - v1), U- = (-1, 0):
  //   v+ = (1 - P0, P0 - P1, P1);  2 P0 - P1 - 2 = 0,  2 P1 - P0 = 0  =>  P = (4/3, 2/3),
  // v+ = (-1/3, 2/3, 2/3): momentum 1 and energy 1/2 kept, but not the sequential (0, 0, 1).
  const CradleRun run = run_cradle({.balls = 3, .gap = 0.0, .restitution = 1.0, .v0 = 1.0}, 1e-4, 0.01);
  REQUIRE(run.summary.ok());
  CHECK(run.state.v[0] == Approx(-1.0 / 3.0).epsilon(1e-12));
  CHECK(run.state.v[1] == Approx(2.0 / 3.0).epsilon(1e-12));
  CHECK(run.state.v[2] == Approx(2.0 / 3.0).epsilon(1e-12));
  CHECK(run.state.v.sum() == Approx(1.0).epsilon(1e-14));
  CHECK(0.5 * run.state.v.squaredNorm() == Approx(0.5).epsilon(1e-12));
}

TEST_CASE("Moreau-Jean cradle of 64 balls with zero gaps: the coupled LCP of 63 contacts is solved and checked", "[moreau_jean][cradle]") {
  const CradleRun run = run_cradle({.balls = 64, .gap = 0.0, .restitution = 1.0, .v0 = 1.0}, 1e-4, 0.01);
  REQUIRE(run.summary.ok());
  CHECK(run.summary.max_lcp_residual <= 1e-10);
  CHECK(std::abs(run.state.v.sum() - 1.0) <= 1e-12);
  CHECK(0.5 * run.state.v.squaredNorm() <= 0.5 + 1e-12);
}
