#include "hysim/solvers/moreau.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <cmath>
#include <vector>

#include "hysim/core/errors.hpp"
#include "moreau_step.hpp"

namespace hysim {
namespace {

void check_system_and_map(const LureSystem& system, const DiagonalMap& rho, const char* caller) {
  system.validate();
  if (rho.dimension() == 0) throw ModelError(fmt::format("{}: the set-valued map is empty", caller));
  if (rho.dimension() != system.multiplier_dim())
    throw ModelError(fmt::format("{}: the map has {} components but the system's G has {} columns (l = {})", caller,
                                 rho.dimension(), system.multiplier_dim(), system.multiplier_dim()));
}

void refuse_non_monotone(const DiagonalMap& rho, const MonotonicityScan& scan) {
  for (int i = 0; i < rho.dimension(); ++i) {
    const MonotonicityReport report = check_monotonicity(rho.component(i), scan);
    if (!report.monotone)
      throw ModelError(fmt::format(
          "simulate_moreau: component {} of rho: {}. The Moreau scheme needs a monotone map: apply a loop transformation "
          "first (loop_transform(system, rho) replaces rho by rho(v) - m v with m <= {:.9g} and A by A - m G H)",
          i, report.message, report.most_negative_slope));
  }
}

void evaluate_input(const InputSignal& input, double t, VectorRef u) {
  if (u.size() == 0) return;
  if (input) {
    input(t, u);
  } else {
    u.setZero();
  }
}

// v = H x + D u.
void feedback_argument(const LureSystem& system, ConstVectorRef x, ConstVectorRef u, VectorRef v) {
  v.noalias() = system.H * x;
  if (system.D.size() != 0) v.noalias() += system.D * u;
}

bool all_finite(ConstVectorRef x) { return x.allFinite(); }

}  // namespace

std::string MoreauOptions::validate() const {
  std::string problems;
  auto complain = [&](std::string what) { problems += (problems.empty() ? "" : "\n") + what; };
  if (!std::isfinite(t_end)) complain(fmt::format("MoreauOptions: t_end = {} is not finite", t_end));
  if (!(h > 0.0) || !std::isfinite(h)) complain(fmt::format("MoreauOptions: h must be finite and > 0, got {}", h));
  if (!(theta >= 0.5 && theta <= 1.0)) complain(fmt::format("MoreauOptions: theta must be in [0.5, 1], got {}", theta));
  if (record_every < 1) complain(fmt::format("MoreauOptions: record_every must be >= 1, got {}", record_every));
  if (max_steps < 1) complain(fmt::format("MoreauOptions: max_steps must be >= 1, got {}", max_steps));
  if (newton_max_iterations < 1)
    complain(fmt::format("MoreauOptions: newton_max_iterations must be >= 1, got {}", newton_max_iterations));
  if (!(newton_tolerance > 0.0)) complain(fmt::format("MoreauOptions: newton_tolerance must be > 0, got {}", newton_tolerance));
  if (!(monotonicity.v_min < monotonicity.v_max))
    complain(fmt::format("MoreauOptions: monotonicity scan needs v_min < v_max, got [{}, {}]", monotonicity.v_min,
                         monotonicity.v_max));
  if (monotonicity.samples_per_branch < 3)
    complain(fmt::format("MoreauOptions: monotonicity.samples_per_branch must be >= 3, got {}", monotonicity.samples_per_branch));
  return problems;
}

std::string MoreauSummary::brief_report() const {
  return fmt::format(
      "Moreau (theta = {}, h = {}): {} at t = {} - {}; {} steps, {} phase changes, {} stick steps, max step residual {:.3g}, "
      "{} Newton iterations, {:.3g} s",
      theta_used, h_used, to_string(termination), t_final, message, steps, phase_changes, stick_steps, max_step_residual,
      newton_iterations, wall_time_s);
}

std::string MoreauSummary::full_report() const {
  return fmt::format(
      "Moreau time-stepping summary\n"
      "  termination        {}\n"
      "  message            {}\n"
      "  t_final            {}\n"
      "  h, theta           {}, {}\n"
      "  steps              {}\n"
      "  stick steps        {}\n"
      "  phase changes      {}\n"
      "  max step residual  {:.3g}\n"
      "  Newton iterations  {}\n"
      "  wall time          {:.3g} s\n",
      to_string(termination), message, t_final, h_used, theta_used, steps, stick_steps, phase_changes, max_step_residual,
      newton_iterations, wall_time_s);
}

MoreauState make_moreau_state(const LureSystem& system, const DiagonalMap& rho, const Vector& x0, double t0,
                              InputSignal input) {
  check_system_and_map(system, rho, "make_moreau_state");
  if (x0.size() != system.state_dim())
    throw ArgumentError(fmt::format("make_moreau_state: x0 has {} entries but the system's state_dim is {}", x0.size(),
                                    system.state_dim()));
  for (Eigen::Index i = 0; i < x0.size(); ++i)
    if (!std::isfinite(x0[i])) throw ArgumentError(fmt::format("make_moreau_state: x0[{}] = {} is not finite", i, x0[i]));
  if (!std::isfinite(t0)) throw ArgumentError(fmt::format("make_moreau_state: t0 = {} is not finite", t0));
  MoreauState state;
  state.t = t0;
  state.x = x0;
  state.input = std::move(input);
  Vector u(system.input_dim()), v(rho.dimension());
  evaluate_input(state.input, t0, u);
  feedback_argument(system, x0, u, v);
  state.lambda.resize(rho.dimension());
  rho.selection(v, state.lambda);
  state.phase = rho.phase(v);

  // l = 1 starting on a set-valued point: the phase is the one the state is about to be in. It
  // sticks only if the multiplier that holds v still, H (A x + B u) / (H G), lies in the set;
  // otherwise it starts slipping towards that side (as make_stick_slip_automaton's initial mode).
  const ScalarSetValuedMap& map = rho.component(0);
  const double HG = (system.H * system.G)(0, 0);
  if (rho.dimension() == 1 && map.is_set_valued_at(v[0]) && HG > 0.0) {
    Vector xdot = system.A * x0;
    if (system.input_dim() > 0) xdot += system.B * u;
    const double required = (system.H * xdot)(0) / HG;
    const Interval set = map.value(v[0]);
    const int region = map.region(v[0]);
    if (required > set.upper) state.phase = static_cast<std::size_t>(region + 1);
    if (required < set.lower) state.phase = static_cast<std::size_t>(region - 1);
    state.lambda[0] = std::clamp(required, set.lower, set.upper);
  }
  return state;
}

// Everything a run needs that does not change between runs: the checked model, the step
// operator for h (and one for a shortened last step), the step solver and its work vectors.
struct MoreauStepper::Impl {
  LureSystem system;
  DiagonalMap rho;
  MoreauOptions options;
  detail::StepOperator regular;
  detail::StepOperator shortened;  // valid when shortened.h > 0
  detail::StepSolver step_solver;
  std::vector<Eigen::Index> exact_entry;  // per row of H: the single state entry it reads, or -1
  std::vector<std::string> phase_names;
  std::string change_label;  // "from->to", built in place: a phase change allocates only for a new label
  Vector u_previous, u_next, u_theta, x_free, v_free, v;

  Impl(LureSystem system_, DiagonalMap rho_, const MoreauOptions& options_)
      : system(std::move(system_)), rho(std::move(rho_)), options(options_),
        regular(detail::make_step_operator(system, options.h, options.theta)),
        step_solver(rho, options.newton_max_iterations, options.newton_tolerance) {
    const int n = system.state_dim(), l = rho.dimension(), m = system.input_dim();
    // Rows of H that read one state entry: their stuck value is imposed on that entry exactly.
    exact_entry.assign(static_cast<std::size_t>(l), -1);
    for (int i = 0; i < l; ++i) {
      Eigen::Index nonzeros = 0, where = -1;
      for (Eigen::Index j = 0; j < n; ++j)
        if (system.H(i, j) != 0.0) ++nonzeros, where = j;
      if (nonzeros == 1) exact_entry[static_cast<std::size_t>(i)] = where;
    }
    phase_names = rho.phase_names();
    std::size_t longest = 0;
    for (const std::string& name : phase_names) longest = std::max(longest, name.size());
    change_label.reserve(2 * longest + 2);
    u_previous.setZero(m), u_next.setZero(m), u_theta.setZero(m);
    x_free.setZero(n), v_free.setZero(l), v.setZero(l);
  }

  const detail::StepOperator& operator_for(double h) {
    if (std::abs(h - options.h) <= 1e-12 * options.h) return regular;
    if (shortened.h != h) shortened = detail::make_step_operator(system, h, options.theta);
    return shortened;
  }

  MoreauSummary advance(double t_end, MoreauState& state, HybridArc& arc);
};

MoreauStepper::MoreauStepper(LureSystem system, DiagonalMap rho, const MoreauOptions& options) {
  if (const std::string problems = options.validate(); !problems.empty()) throw ArgumentError(problems);
  check_system_and_map(system, rho, "simulate_moreau");
  refuse_non_monotone(rho, options.monotonicity);
  impl_ = std::make_unique<Impl>(std::move(system), std::move(rho), options);
}

MoreauStepper::~MoreauStepper() = default;
MoreauStepper::MoreauStepper(MoreauStepper&&) noexcept = default;
MoreauStepper& MoreauStepper::operator=(MoreauStepper&&) noexcept = default;

const LureSystem& MoreauStepper::system() const { return impl_->system; }
const DiagonalMap& MoreauStepper::map() const { return impl_->rho; }
const MoreauOptions& MoreauStepper::options() const { return impl_->options; }

MoreauSummary MoreauStepper::advance_to(double t_end, MoreauState& state, HybridArc& arc) {
  return impl_->advance(t_end, state, arc);
}

MoreauSummary MoreauStepper::Impl::advance(double t_end, MoreauState& state, HybridArc& arc) {
  const auto wall_start = std::chrono::steady_clock::now();
  const int n = system.state_dim(), l = rho.dimension(), m = system.input_dim();
  if (state.x.size() != n)
    throw ArgumentError(fmt::format("simulate_moreau: state.x has {} entries but the system's state_dim is {}", state.x.size(), n));
  if (!all_finite(state.x) || !std::isfinite(state.t))
    throw ArgumentError(fmt::format("simulate_moreau: the state (t = {}, x = [{}]) is not finite", state.t,
                                    fmt::join(state.x.data(), state.x.data() + n, ", ")));
  if (state.lambda.size() != l) state.lambda = Vector::Zero(l);
  if (!std::isfinite(t_end)) throw ArgumentError(fmt::format("simulate_moreau: t_end = {} is not finite", t_end));
  if (t_end < state.t)
    throw ArgumentError(fmt::format("simulate_moreau: t_end = {} is before the state's time t = {}", t_end, state.t));
  if (state.phase >= rho.phase_count())
    throw ArgumentError(fmt::format("simulate_moreau: state.phase = {} but the map has {} phases", state.phase, rho.phase_count()));

  // Step count: full steps of h, the last one shortened to land on t_end.
  const double span = t_end - state.t;
  const double full_steps = std::ceil(span / options.h * (1.0 - 1e-12));
  if (full_steps > static_cast<double>(options.max_steps))
    throw ArgumentError(fmt::format("simulate_moreau: t_end - t = {} needs {} steps of h = {}, more than max_steps = {}", span,
                                    full_steps, options.h, options.max_steps));
  const long step_count = static_cast<long>(full_steps);
  const double t_start = state.t;
  const double last_h = step_count > 0 ? t_end - (t_start + static_cast<double>(step_count - 1) * options.h) : options.h;
  const detail::StepOperator& last = operator_for(last_h);

  if (arc.state_dim() != n || arc.mode_names() != phase_names) arc = HybridArc(phase_names, n);
  arc.reserve(arc.size() + static_cast<std::size_t>(step_count / options.record_every) + 514, arc.events().size() + 256);
  if (arc.empty() || arc.time(arc.size() - 1) != state.t) arc.add_sample(state.t, state.jump_index, state.phase, state.x);

  evaluate_input(state.input, state.t, u_previous);

  MoreauSummary summary;
  summary.h_used = options.h;
  summary.theta_used = options.theta;
  summary.termination = Termination::reached_end_time;
  summary.message = "reached t_end";
  for (long k = 1; k <= step_count; ++k) {
    const detail::StepOperator& op = (k == step_count) ? last : regular;
    const double t_next = (k == step_count) ? t_end : t_start + static_cast<double>(k) * options.h;

    evaluate_input(state.input, t_next, u_next);
    u_theta = options.theta * u_next + (1.0 - options.theta) * u_previous;
    x_free.noalias() = op.propagate * state.x;
    if (m > 0) x_free.noalias() += op.input_gain * u_theta;
    feedback_argument(system, x_free, u_next, v_free);

    if (!all_finite(v_free) || !all_finite(x_free)) {  // a NaN input, or overflow
      summary.termination = Termination::non_finite_state;
      summary.message = fmt::format("the predicted state or the input u({}) is not finite", t_next);
      break;
    }
    const detail::StepResult result = step_solver.solve(op, v_free, v, state.lambda);
    summary.newton_iterations += (l > 1) ? result.iterations : 0;
    summary.max_step_residual = std::max(summary.max_step_residual, result.residual);
    if (!result.converged) {
      summary.termination = Termination::solver_failure;
      summary.message = fmt::format("the semismooth Newton solve of the step problem did not converge at t = {} (residual {:.3g})",
                                    t_next, result.residual);
      break;
    }
    state.x = x_free;
    state.x.noalias() -= op.WG * state.lambda;
    for (int i = 0; i < l; ++i) {
      const Eigen::Index j = exact_entry[static_cast<std::size_t>(i)];
      if (j < 0 || !rho.component(i).is_set_valued_at(v[i])) continue;
      double offset = 0.0;  // D_i u: the part of v_i not carried by x_j
      if (system.D.size() != 0) offset = system.D.row(i).dot(u_next);
      state.x[j] = (v[i] - offset) / system.H(i, j);
    }
    state.t = t_next;
    u_previous.swap(u_next);
    ++summary.steps;

    if (!all_finite(state.x) || !all_finite(state.lambda)) {
      summary.termination = Termination::non_finite_state;
      summary.message = fmt::format("the state became non-finite at t = {}", state.t);
      arc.add_sample(state.t, state.jump_index, state.phase, state.x);
      break;
    }

    const std::size_t phase = rho.phase(v);
    if (rho.is_stick_phase(phase)) ++summary.stick_steps;
    if (phase != state.phase) {
      arc.add_sample(state.t, state.jump_index, state.phase, state.x);
      change_label.assign(phase_names[state.phase]).append("->").append(phase_names[phase]);
      const std::size_t label = arc.add_label(change_label);
      arc.add_event(state.t, state.jump_index, state.phase, phase, label, state.x, state.x);
      ++state.jump_index;
      ++summary.phase_changes;
      state.phase = phase;
      arc.add_sample(state.t, state.jump_index, state.phase, state.x);
    } else if (k % options.record_every == 0 || k == step_count) {
      arc.add_sample(state.t, state.jump_index, state.phase, state.x);
    }
  }
  summary.t_final = state.t;
  summary.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return summary;
}

MoreauSummary simulate_moreau(const LureSystem& system, const DiagonalMap& rho, MoreauState& state,
                              const MoreauOptions& options, HybridArc& arc) {
  const auto wall_start = std::chrono::steady_clock::now();
  MoreauStepper stepper(system, rho, options);
  MoreauSummary summary = stepper.advance_to(options.t_end, state, arc);
  summary.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return summary;
}

}  // namespace hysim
