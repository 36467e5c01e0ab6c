// The public face of the event-driven solver: argument checks, simulate_event_driven and the
// resumable EventDrivenSimulator. The run itself is detail::EventDrivenRun (event_driven_run.hpp).
#include "hysim/solvers/event_driven.hpp"

#include <fmt/format.h>

#include <cmath>

#include "event_driven_run.hpp"
#include "hysim/core/errors.hpp"
#include "run_summary.hpp"

namespace hysim {
namespace {

using detail::EventDrivenRun;
using detail::fresh_summary;

// The counts of a summary, to take differences of.
struct RunCounts {
  long steps, rhs_evaluations, jacobian_evaluations, root_function_calls, jumps, interior_crossings,
      steps_without_interior_checks, zeno_stops;
  double wall_time_s;
};

RunCounts counts_of(const EventDrivenSummary& s) {
  return {s.steps,        s.rhs_evaluations,    s.jacobian_evaluations,          s.root_function_calls,
          s.jumps,        s.interior_crossings, s.steps_without_interior_checks, s.zeno_stops,
          s.wall_time_s};
}

// `call` := what the run did since its counts were `before`: the counts and wall time are the
// differences; termination, message, t_final, method, Jacobian use and warnings are the run's as
// they are now. Copies into call's own storage (no allocation once it has grown to the run's
// message and warnings).
void describe_call(const EventDrivenSummary& run, const RunCounts& before, EventDrivenSummary& call) {
  call.termination = run.termination;
  call.message.assign(run.message);
  call.t_final = run.t_final;
  call.steps = run.steps - before.steps;
  call.rhs_evaluations = run.rhs_evaluations - before.rhs_evaluations;
  call.jacobian_evaluations = run.jacobian_evaluations - before.jacobian_evaluations;
  call.root_function_calls = run.root_function_calls - before.root_function_calls;
  call.jumps = run.jumps - before.jumps;
  call.interior_crossings = run.interior_crossings - before.interior_crossings;
  call.steps_without_interior_checks = run.steps_without_interior_checks - before.steps_without_interior_checks;
  call.zeno_stops = run.zeno_stops - before.zeno_stops;
  call.method_used = run.method_used;
  call.jacobian_used = run.jacobian_used;
  call.wall_time_s = run.wall_time_s - before.wall_time_s;
  call.warnings.resize(run.warnings.size());
  for (std::size_t i = 0; i < run.warnings.size(); ++i) call.warnings[i].assign(run.warnings[i]);
}

void check_run_arguments(const char* who, const HybridAutomaton& automaton, const Context& ctx,
                         const EventDrivenOptions& options, HybridArc& arc) {
  if (const std::string problems = options.validate(); !problems.empty())
    throw ArgumentError(fmt::format("{}: invalid options:\n{}", who, problems));
  if (ctx.automaton_id() != automaton.id())
    throw ArgumentError(fmt::format("{}: the context was made by another automaton; use automaton.make_context()", who));
  automaton.check_input(ctx.input(), who);
  if (options.t_end < ctx.time())
    throw ArgumentError(fmt::format("{}: t_end = {} is before the context's time {}", who, options.t_end, ctx.time()));
  if (arc.state_dim() != automaton.state_dim() || arc.mode_names() != automaton.mode_names()) {
    if (!arc.empty() || !arc.events().empty())
      throw ArgumentError(fmt::format("{}: the arc already holds samples of another system; pass an empty arc", who));
    arc = HybridArc(automaton.mode_names(), automaton.state_dim());
  }
}

}  // namespace

EventDrivenSummary simulate_event_driven(const HybridAutomaton& automaton, Context& ctx,
                                         const EventDrivenOptions& options, HybridArc& arc) {
  check_run_arguments("simulate_event_driven", automaton, ctx, options, arc);
  EventDrivenSummary summary = fresh_summary();
  EventDrivenRun run(automaton, ctx, options, arc, summary);
  run.start();
  run.advance_to(options.t_end);
  return summary;
}

struct EventDrivenSimulator::Impl {
  Impl(HybridAutomaton a, Context c, EventDrivenOptions o)
      : automaton(std::move(a)), options(std::move(o)), context(std::move(c)), summary(fresh_summary()),
        run(automaton, context, options, arc, summary) {}

  const HybridAutomaton automaton;
  const EventDrivenOptions options;
  Context context;
  HybridArc arc;
  EventDrivenSummary summary;   // the run so far
  EventDrivenSummary last_call;  // what the latest advance_to did
  EventDrivenRun run;
};


EventDrivenSimulator::EventDrivenSimulator(HybridAutomaton automaton, Context context, EventDrivenOptions options) {
  HybridArc arc;
  check_run_arguments("EventDrivenSimulator", automaton, context, options, arc);
  impl_ = std::make_unique<Impl>(std::move(automaton), std::move(context), std::move(options));
  impl_->arc = std::move(arc);
  impl_->run.start();
}

EventDrivenSimulator::~EventDrivenSimulator() = default;
EventDrivenSimulator::EventDrivenSimulator(EventDrivenSimulator&&) noexcept = default;
EventDrivenSimulator& EventDrivenSimulator::operator=(EventDrivenSimulator&&) noexcept = default;

const EventDrivenSummary& EventDrivenSimulator::advance_to(double t) {
  const Context& ctx = impl_->context;
  if (!std::isfinite(t)) throw ArgumentError(fmt::format("EventDrivenSimulator::advance_to: t = {} is not finite", t));
  if (t < ctx.time())
    throw ArgumentError(fmt::format("EventDrivenSimulator::advance_to: t = {:.17g} is before the context's time {:.17g}",
                                    t, ctx.time()));
  if (t > impl_->options.t_end)
    throw ArgumentError(fmt::format(
        "EventDrivenSimulator::advance_to: t = {} is past options.t_end = {}, the horizon CVODE never steps past; "
        "make the simulator with a later t_end",
        t, impl_->options.t_end));
  impl_->automaton.check_input(ctx.input(), "EventDrivenSimulator::advance_to");  // mutable_context() may replace it
  const RunCounts before = counts_of(impl_->summary);
  if (!impl_->run.stopped()) impl_->run.advance_to(t);
  describe_call(impl_->summary, before, impl_->last_call);
  return impl_->last_call;
}

const Context& EventDrivenSimulator::context() const { return impl_->context; }

Context& EventDrivenSimulator::mutable_context() {
  impl_->run.context_changed();
  return impl_->context;
}

const HybridArc& EventDrivenSimulator::arc() const { return impl_->arc; }

void EventDrivenSimulator::reserve_arc(std::size_t samples, std::size_t events) {
  impl_->arc.reserve(impl_->arc.size() + samples, impl_->arc.events().size() + events);
}
const EventDrivenSummary& EventDrivenSimulator::summary() const { return impl_->summary; }
const EventDrivenOptions& EventDrivenSimulator::options() const { return impl_->options; }
const HybridAutomaton& EventDrivenSimulator::automaton() const { return impl_->automaton; }

}  // namespace hysim
