#pragma once
// One event-driven run of a HybridAutomaton: the step loop of the pseudocode in
// hysim/solvers/event_driven.hpp (flow starts, CVODE steps, the in-step scan, jumps, the end of a
// call), assembled from the components beside it: the guard table, the model calls, the clocks
// of time-triggered transitions, the flow start's masks, the step scan, the invariant check, the
// output grid, the Zeno ring and the run's stop. It serves CVODE's callbacks too.
#include <memory>
#include <vector>

#include "crossing.hpp"
#include "cvode_integrator.hpp"
#include "flow_start.hpp"
#include "guard_table.hpp"
#include "hysim/core/context.hpp"
#include "hysim/core/hybrid_arc.hpp"
#include "hysim/core/hybrid_automaton.hpp"
#include "hysim/solvers/event_driven.hpp"
#include "invariant_check.hpp"
#include "model_calls.hpp"
#include "output_grid.hpp"
#include "run_summary.hpp"
#include "step_scan.hpp"
#include "timed_clocks.hpp"
#include "zeno_ring.hpp"

namespace hysim::detail {

class EventDrivenRun final : public CvodeProblem {
 public:
  EventDrivenRun(const HybridAutomaton& automaton, Context& ctx, const EventDrivenOptions& options, HybridArc& arc,
                 EventDrivenSummary& summary);
  ~EventDrivenRun() override;

  /// Set-up for a run from the context: output grid, first sample, CVODE, the first flow.
  void start();
  /// The next advance_to starts from the context as it then is (state, time, mode, input).
  void context_changed() { context_changed_ = true; }
  /// One call: advances to `target` (<= options.t_end, the horizon CVODE never steps past), or
  /// until the run stops. Reaching the horizon ends the run; an earlier target leaves it resumable.
  /// Rethrows an exception of a model function.
  void advance_to(double target);
  bool stopped() const { return stop_.stopped() && !context_changed_; }

  int rhs(double t, ConstVectorRef x, VectorRef xdot) override { return calls_.flow(mode_, t, x, xdot); }
  int roots(double t, ConstVectorRef x, VectorRef g) override;
  int jacobian(double t, ConstVectorRef x, MatrixRef jac) override { return calls_.jacobian(mode_, t, x, jac); }

 private:
  void synchronise_with_context();
  void advance(double target);
  void stop_inside_step(double target);
  void write_outputs(double ta, double tb, bool exclusive_end);
  void add_guards_reaching_zero(double t);
  void begin_flow();
  void jump();
  void check_invariant() { invariants_.check(mode_, time_, x_, calls_, stop_); }
  void store_context();
  FlowView flow() const { return {mode_, flow_start_time_, steps_in_flow_, sampling_interval_}; }

  const HybridAutomaton& ha_;
  Context& ctx_;
  const EventDrivenOptions& opt_;
  HybridArc& arc_;
  EventDrivenSummary& summary_;
  const int n_;

  GuardTable table_;
  RunStop stop_;
  ModelCalls calls_;
  TimedClocks clocks_;
  FlowStart flow_start_;
  StepScan scan_;
  InvariantCheck invariants_;
  OutputGrid outputs_;
  ZenoRing zeno_;
  ProgressReporter progress_;
  std::unique_ptr<CvodeIntegrator> integrator_;

  ModeId mode_ = 0;
  double time_ = 0.0;
  int jump_index_ = 0;
  long steps_ = 0;
  long steps_in_flow_ = 0;  // CVODE steps since the last restart
  double flow_start_time_ = 0.0;
  double step_end_ = 0.0;   // end of CVODE's last step (== time_ when all of it is used)
  double stop_time_ = 0.0;  // CVODE's stop time in this flow: t_end or the next timed instance
  double next_timed_ = 0.0;
  double sampling_interval_ = 0.0;  // of the active mode (0: none declared)
  bool context_changed_ = false;

  Vector x_, x_minus_, x_plus_, x_flow_start_;
  std::vector<Crossing> crossings_;
};

}  // namespace hysim::detail
