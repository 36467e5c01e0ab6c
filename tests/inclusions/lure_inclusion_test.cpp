// LureInclusion::validate(): the one check of a Lur'e inclusion that every paradigm calls. Each
// refusal names the problem; a good inclusion passes, and every converter refuses a bad one with
// the same message.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "hysim/core/errors.hpp"
#include "hysim/core/lure_inclusion.hpp"
#include "hysim/core/set_valued/loop_transformation.hpp"
#include "hysim/core/set_valued/piecewise_linear_maps.hpp"
#include "hysim/core/set_valued/stick_slip_automaton.hpp"
#include "hysim/solvers/contact_event_driven.hpp"
#include "hysim/solvers/moreau.hpp"

using namespace hysim;
using Catch::Contains;

namespace {

// A mass with Coulomb friction pushed by u: x = (position, velocity), v = velocity.
LureInclusion sliding_block() {
  return {.system = {.A = (Matrix(2, 2) << 0, 1, 0, 0).finished(),
                     .B = (Matrix(2, 1) << 0, 1).finished(),
                     .C = (Matrix(1, 2) << 1, 0).finished(),
                     .G = (Matrix(2, 1) << 0, 1).finished(),
                     .H = (Matrix(1, 2) << 0, 1).finished()},
          .map = SignMap(-1, 1)};
}

}  // namespace

TEST_CASE("A good Lur'e inclusion passes validate", "[lure_inclusion]") {
  const LureInclusion block = sliding_block();
  REQUIRE_NOTHROW(block.validate());
  CHECK(block.state_dim() == 2);
  CHECK(block.input_dim() == 1);
  CHECK(block.output_dim() == 1);
  CHECK(block.multiplier_dim() == 1);
}

TEST_CASE("validate names each problem of a Lur'e inclusion", "[lure_inclusion]") {
  SECTION("a map with the wrong number of components") {
    LureInclusion two_maps = sliding_block();
    two_maps.map = DiagonalMap::product(SignMap(), SignMap());
    REQUIRE_THROWS_AS(two_maps.validate(), ModelError);
    REQUIRE_THROWS_WITH(two_maps.validate(),
                        "LureInclusion: the map has 2 components but the system's G has 1 columns (l = 1)");
  }
  SECTION("no map at all") {
    LureInclusion no_map = sliding_block();
    no_map.map = DiagonalMap();
    REQUIRE_THROWS_WITH(no_map.validate(), "LureInclusion: the map is empty; the system's G has 1 columns, so rho needs 1 component");
  }
  SECTION("a NaN in a matrix") {
    LureInclusion nan_entry = sliding_block();
    nan_entry.system.A(1, 0) = std::nan("");
    REQUIRE_THROWS_AS(nan_entry.validate(), ModelError);
    REQUIRE_THROWS_WITH(nan_entry.validate(), "LureSystem: A(1,0) = nan is not finite");
  }
  SECTION("an infinite entry") {
    LureInclusion infinite_gain = sliding_block();
    infinite_gain.system.G(1, 0) = std::numeric_limits<double>::infinity();
    REQUIRE_THROWS_WITH(infinite_gain.validate(), "LureSystem: G(1,0) = inf is not finite");
  }
  SECTION("mismatched dimensions") {
    LureInclusion wide_H = sliding_block();
    wide_H.system.H = Matrix::Ones(1, 3);
    REQUIRE_THROWS_WITH(wide_H.validate(), Contains("LureSystem: H is 1x3 but G is 2x1 (H must be 1x2)"));
  }
  SECTION("G without full column rank") {
    LureInclusion dependent = sliding_block();
    dependent.system.G = Matrix::Zero(2, 2);
    dependent.system.G(1, 0) = dependent.system.G(1, 1) = 1.0;
    dependent.system.H = Matrix::Identity(2, 2);
    dependent.map = DiagonalMap::product(SignMap(), SignMap());
    REQUIRE_THROWS_WITH(dependent.validate(), Contains("must have full column rank, has rank 1"));
  }
}

TEST_CASE("Every converter refuses a bad inclusion with validate's message", "[lure_inclusion]") {
  LureInclusion two_maps = sliding_block();
  two_maps.map = DiagonalMap::product(SignMap(), SignMap());
  const std::string message = "LureInclusion: the map has 2 components but the system's G has 1 columns (l = 1)";
  REQUIRE_THROWS_WITH(make_moreau_state(two_maps, Vector::Zero(2)), message);
  REQUIRE_THROWS_WITH(MoreauStepper(two_maps, MoreauOptions{}), message);
  REQUIRE_THROWS_WITH(ContactEventDriven(two_maps, EventDrivenOptions{}), message);
  REQUIRE_THROWS_WITH(make_stick_slip_automaton(two_maps), message);
  REQUIRE_THROWS_WITH(loop_transform(two_maps), message);
}
