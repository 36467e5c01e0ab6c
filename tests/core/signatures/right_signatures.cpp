// The same callables written right compile with the same flags (so the failures above are the
// signatures', not the command line's).
#include "hysim/core/context.hpp"
#include "hysim/core/hybrid_automaton.hpp"

namespace {
void unit_flow(double, hysim::ConstVectorRef, hysim::ConstVectorRef, hysim::VectorRef xdot) { xdot.setOnes(); }
struct Decay {
  double rate = 1.0;
  void operator()(double, hysim::ConstVectorRef x, hysim::ConstVectorRef, hysim::VectorRef xdot) const { xdot = -rate * x; }
};
}  // namespace

int main() {
  hysim::HybridAutomaton::Builder b(1);
  b.add_mode({.name = "decay", .flow = [](double, hysim::ConstVectorRef x, hysim::ConstVectorRef, hysim::VectorRef xdot) { xdot = -x; }});
  hysim::Transition t{.name = "hit", .from = "decay", .to = "decay",
                      .guard = [](double, hysim::ConstVectorRef x, hysim::ConstVectorRef, hysim::VectorRef g) { g[0] = x[0]; }};
  hysim::InputSignal u = [](double t, hysim::VectorRef v) { v[0] = t; };
  // A function, a function object and a generic lambda are accepted as well.
  b.add_mode({.name = "unit", .flow = unit_flow});
  b.add_mode({.name = "decay2", .flow = Decay{2.0}});
  b.add_mode({.name = "generic", .flow = [](double, const auto& x, const auto&, auto xdot) { xdot = -x; }});
  (void)t;
  (void)u;
}
