// An input signal that returns u(t) instead of writing it: must fail to compile, naming the signature.
#include "hysim/core/context.hpp"

int main() {
  hysim::InputSignal u = [](double t) { return t; };
  (void)u;
}
