#include "hysim/solvers/impact_hybrid.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>

#include "hysim/core/errors.hpp"

namespace hysim {

std::string HybridImpactSummary::brief_report() const {
  return fmt::format("hybrid impacts: {} at t = {} - {}; {} switches, {} impacts, {} CVODE steps, {} Moreau-Jean steps, {} accumulations "
                     "completed, {:.3g} s",
                     to_string(termination), t_final, message, switches.size(), impacts, event_steps, moreau_jean_steps,
                     accumulations.size(), wall_time_s);
}

HybridImpactSummary simulate_impacts_hybrid(const LinearMechanicalSystem& system, const Vector& q0, const Vector& v0,
                                            const HybridImpactOptions& options, HybridArc& arc, InputSignal input, double input_time_scale,
                                            double t0) {
  if (options.quiet_steps < 1) throw ArgumentError(fmt::format("HybridImpactOptions: quiet_steps must be >= 1, got {}", options.quiet_steps));
  if (options.max_switches < 0) throw ArgumentError(fmt::format("HybridImpactOptions: max_switches must be >= 0, got {}", options.max_switches));
  // Moreau–Jean may run any part of the horizon, so its step is held to the input contract now,
  // not when the first accumulation hands it over.
  check_input_time_scale(input_time_scale, "simulate_impacts_hybrid");
  if (input_time_scale > 0.0 && options.moreau_jean.h > input_time_scale)
    throw ArgumentError(fmt::format("simulate_impacts_hybrid: the Moreau-Jean step h = {} is longer than the input's time scale {} (a fixed "
                                    "step cannot resolve an input that changes within it): take h <= {}",
                                    options.moreau_jean.h, input_time_scale, input_time_scale));
  const auto wall0 = std::chrono::steady_clock::now();
  const double t_end = options.event.t_end;
  ImpactEventDriven event(system, options.event, options.impact);
  MoreauJeanStepper stepper(system, options.moreau_jean);
  HybridImpactSummary summary;
  summary.termination = Termination::reached_end_time;
  summary.message = "reached t_end";
  ImpactState state = event.make_state(q0, v0, t0, input, input_time_scale);
  auto switch_to = [&](double t, const char* from, const char* to, std::string reason) {
    summary.switches.push_back({t, from, to, std::move(reason)});
    return static_cast<int>(summary.switches.size()) <= options.max_switches;
  };
  for (;;) {
    // Event-driven until the end, an accumulation it cannot complete or too many held contacts.
    const EventDrivenSummary ed = event.run(state, arc);
    summary.event_steps += ed.steps;
    summary.impacts += event.impacts();
    summary.accumulations.insert(summary.accumulations.end(), event.accumulations().begin(), event.accumulations().end());
    summary.t_final = state.t;
    summary.q = state.q;
    summary.v = state.v;
    summary.phases = state.phases;
    if (ed.ok()) break;
    if (ed.termination != Termination::zeno && ed.termination != Termination::contact_limit) {
      summary.termination = ed.termination;
      summary.message = "event-driven: " + ed.message;
      break;
    }
    if (!switch_to(state.t, "event", "moreau-jean", ed.message)) {
      summary.termination = Termination::solver_failure;
      summary.message = fmt::format("max_switches = {} reached at t = {}", options.max_switches, state.t);
      break;
    }
    // Moreau–Jean through the accumulation, in chunks of quiet_steps steps, until a chunk has no
    // active contact and the state is one the event-driven solver accepts.
    MoreauJeanState mj = make_moreau_jean_state(system, state.q, state.v, state.t, state.input, state.input_time_scale);
    mj.jump_index = state.jump_index;
    const double chunk = options.quiet_steps * options.moreau_jean.h;
    bool handed_back = false;
    while (mj.t < t_end - 1e-12 * std::max(1.0, std::abs(t_end))) {
      const MoreauJeanSummary part = stepper.advance_to(std::min(t_end, mj.t + chunk), mj, arc);
      summary.moreau_jean_steps += part.steps;
      summary.impacts += part.impacts;
      if (!part.ok()) {
        summary.termination = part.termination;
        summary.message = "moreau-jean: " + part.message;
        break;
      }
      if (part.contact_steps > 0 || mj.t >= t_end) continue;
      try {
        state = event.make_state(mj.q, mj.v, mj.t, mj.input, mj.input_time_scale);
      } catch (const ArgumentError&) {
        continue;  // still penetrated beyond the event-driven tolerance: keep stepping
      }
      state.jump_index = mj.jump_index;
      handed_back = true;
      break;
    }
    summary.t_final = mj.t;
    summary.q = mj.q;
    summary.v = mj.v;
    summary.phases = mj.phases;
    if (!handed_back) break;  // reached t_end in Moreau–Jean, or a failure
    if (!switch_to(state.t, "moreau-jean", "event", fmt::format("no contact active for {} steps", options.quiet_steps))) {
      summary.termination = Termination::solver_failure;
      summary.message = fmt::format("max_switches = {} reached at t = {}", options.max_switches, state.t);
      break;
    }
  }
  summary.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return summary;
}

}  // namespace hysim
