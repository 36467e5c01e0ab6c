// A guard that takes x as `const Vector&`: it would compile with a plain std::function and copy x
// into a new Vector on every call; it must fail to compile, saying to take ConstVectorRef.
#include "hysim/core/hybrid_automaton.hpp"

int main() {
  hysim::HybridAutomaton::Builder b(1);
  b.add_mode({.name = "a", .flow = [](double, hysim::ConstVectorRef, hysim::ConstVectorRef, hysim::VectorRef xdot) { xdot[0] = 1.0; }});
  b.add_transition({.name = "a->a", .from = "a", .to = "a",
                    .guard = [](double, const hysim::Vector& x, hysim::ConstVectorRef, hysim::VectorRef g) { g[0] = x[0] - 1.0; }});
}
