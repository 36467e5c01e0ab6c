// A flow written with two parameters instead of four: must fail to compile, naming the signature.
#include "hysim/core/hybrid_automaton.hpp"

int main() {
  hysim::HybridAutomaton::Builder b(1);
  b.add_mode({.name = "decay", .flow = [](double, hysim::ConstVectorRef x) { (void)x; }});
}
