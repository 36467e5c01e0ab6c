// The rotor's Moreau run through MoreauStepper::advance_to, timed the way the hand-written
// yardstick outside the project (rotor_moreau_twin.cpp, see scripts/rotor_yardstick.sh) times its
// own loop, so the two can be run side by side:
//   plant            the loop-transformed rotor (eq. 19 of Doris et al. 2008), x0 = 0, u = 2 V;
//   plant + observer the stacked inclusion z = [x; xhat] of plant_and_observer() with the paper's
//                    L and K (l = 2, M lower triangular: two scalar resolvents per step), xhat0 = 3.
// Both backward Euler (theta = 1), h and T as given, recording phase changes only (an ArcRecorder
// with record_every = 0). Each configuration is one advance_to over [0, T] from a fresh state;
// the stepper (monotonicity scan, factorization) is made before the clock starts.
//
//   rotor_yardstick_run [h [T [m]]] [--yardstick-coefficients]
//
// m: the loop slope (default: the one loop_transform() computes from the law). With
// --yardstick-coefficients the linear part is built from the 4-decimal coefficients the yardstick
// hard-codes (A21 = -0.1526, A22 = -4.6688, A31 = 2.2301, B2 = 8.3841, G3 = 30.6748) instead of
// Table I's ratios, so that both programs integrate the same system and their final states can be
// compared to rounding. Prints one JSON line with the yardstick's keys plus m, the phase-change
// counts, the observer's final estimate and ("digits") all final states to 17 digits.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "hysim/core/input.hpp"
#include "hysim/core/set_valued/loop_transformation.hpp"
#include "hysim/core/set_valued/stribeck_friction.hpp"
#include "hysim/models/paper_rotor.hpp"
#include "hysim/observers/lure_observer.hpp"
#include "hysim/solvers/moreau.hpp"

using namespace hysim;

namespace {

// The rotor's Lur'e system with the yardstick's rounded coefficients (friction law unchanged).
LureSystem yardstick_system(const LureSystem& paper) {
  LureSystem s = paper;
  s.A << 0.0, 1.0, -1.0, -0.1526, -4.6688, 0.0, 2.2301, 0.0, 0.0;
  s.B << 0.0, 8.3841, 0.0;
  s.G << 0.0, 0.0, 30.6748;
  return s;
}

struct Timed {
  double ns_per_step = 0.0;
  long steps = 0;
  long phase_changes = 0;
  Vector x;
};

Timed run(MoreauStepper& stepper, const Vector& x0, const Vector& u, double T) {
  MoreauState state = make_moreau_state(stepper.inclusion(), x0, 0.0, constant_input(u));
  HybridArc arc;
  const auto t0 = std::chrono::steady_clock::now();
  const MoreauSummary summary = stepper.advance_to(T, state, arc);
  const auto t1 = std::chrono::steady_clock::now();
  if (!summary.ok()) {
    std::fprintf(stderr, "rotor_yardstick_run: %s\n", summary.brief_report().c_str());
    std::exit(1);
  }
  Timed out;
  out.steps = summary.steps;
  out.phase_changes = summary.jumps;
  out.ns_per_step = std::chrono::duration<double, std::nano>(t1 - t0).count() / static_cast<double>(summary.steps);
  out.x = state.x;
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  double numbers[3] = {1e-4, 20.0, 0.0};
  int given = 0;
  bool yardstick_coefficients = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--yardstick-coefficients") == 0) {
      yardstick_coefficients = true;
    } else if (given < 3) {
      numbers[given++] = std::atof(argv[i]);
    } else {
      std::fprintf(stderr, "usage: rotor_yardstick_run [h [T [m]]] [--yardstick-coefficients]\n");
      return 2;
    }
  }
  const double h = numbers[0], T = numbers[1];
  const models::PaperRotor rotor = models::paper_rotor();
  const LureInclusion physical{.system = yardstick_coefficients ? yardstick_system(rotor.system()) : rotor.system(),
                               .map = StribeckFriction(rotor.friction())};
  LoopTransformOptions loop_options;
  if (given == 3) loop_options.m = Vector::Constant(1, numbers[2]);
  const LoopTransformation loop = loop_transform(physical, loop_options);
  const Vector u = Vector::Constant(1, rotor.input_voltage);

  MoreauOptions options;
  options.h = h;
  options.record_every = 0;  // phase changes only
  MoreauStepper plant(loop.inclusion, options);
  const LurePlantAndObserver joint = plant_and_observer(LureObserver(loop.inclusion, rotor.paper_L, rotor.paper_K));
  MoreauStepper pair(joint.inclusion, options);

  const Timed p = run(plant, rotor.x0, u, T);
  const Timed z = run(pair, joint.stack(rotor.x0, rotor.xhat0), u, T);
  const Vector e = joint.error(z.x);
  std::printf(
      "{\"h\": %g, \"T\": %g, \"m\": %.17g, \"steps\": %ld, \"plant_ns_per_step\": %.1f, \"plant_observer_ns_per_step\": %.1f, "
      "\"x_T\": [%.9f, %.9f, %.9f], \"eTe_T\": %.3e, \"xs_T\": [%.9f, %.9f, %.9f], \"xhat_T\": [%.9f, %.9f, %.9f], "
      "\"plant_phase_changes\": %ld, \"plant_observer_phase_changes\": %ld, \"coefficients\": \"%s\", "
      "\"digits\": \"%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\"}\n",
      h, T, loop.m[0], p.steps, p.ns_per_step, z.ns_per_step, p.x[0], p.x[1], p.x[2], e.squaredNorm(), z.x[0], z.x[1], z.x[2],
      z.x[3], z.x[4], z.x[5], p.phase_changes, z.phase_changes, yardstick_coefficients ? "yardstick" : "paper", p.x[0], p.x[1],
      p.x[2], z.x[0], z.x[1], z.x[2], z.x[3], z.x[4], z.x[5]);
  return 0;
}
