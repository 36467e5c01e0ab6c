// A guard that returns its value instead of writing it: must fail to compile, naming the signature.
#include "hysim/core/hybrid_automaton.hpp"

int main() {
  hysim::Transition t{.name = "hit", .from = "a", .to = "a",
                      .guard = [](double, hysim::ConstVectorRef x, hysim::ConstVectorRef) { return x[0]; }};
  (void)t;
}
