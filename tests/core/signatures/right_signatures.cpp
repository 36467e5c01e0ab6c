// The same callables written right compile with the same flags (so the failures above are the
// signatures', not the command line's).
#include "hysim/core/context.hpp"
#include "hysim/core/hybrid_automaton.hpp"

int main() {
  hysim::HybridAutomaton::Builder b(1);
  b.add_mode({.name = "decay", .flow = [](double, hysim::ConstVectorRef x, hysim::ConstVectorRef, hysim::VectorRef xdot) { xdot = -x; }});
  hysim::Transition t{.name = "hit", .from = "decay", .to = "decay",
                      .guard = [](double, hysim::ConstVectorRef x, hysim::ConstVectorRef, hysim::VectorRef g) { g[0] = x[0]; }};
  hysim::InputSignal u = [](double t, hysim::VectorRef v) { v[0] = t; };
  (void)t;
  (void)u;
}
