#include "hysim/solvers/moreau.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <vector>

#include "hysim/core/errors.hpp"
#include "hysim/core/set_valued/moreau_step_problem.hpp"
#include "hysim/core/set_valued/theta_split_map.hpp"
#include "moreau_sparse_step.hpp"
#include "step_schedule.hpp"

namespace hysim {
namespace {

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
  detail::multiply(system.H, x, v);
  if (system.D.size() != 0) v.noalias() += system.D * u;
}

// NaN and +-inf times 0 are NaN; finite entries give exactly 0. One pass, no branches.
// On a Vector itself: a Ref made per call (its copy buffer released on return) costs more than the
// loop for the few entries of a small system.
bool all_finite(const Vector& x) {
  const double* p = x.data();
  double zero = 0.0;
  for (Eigen::Index i = 0; i < x.size(); ++i) zero += p[i] * 0.0;
  return zero == 0.0;
}

// The sparse path's stand-in for a MoreauStepOperator: the step size and the rows of H whose
// stuck value is imposed (its factorizations live in the SparseStepper).
MoreauStepOperator step_size_only(const LureSystem& system, double h, double theta) {
  MoreauStepOperator op;
  op.h = h;
  op.theta = theta;
  op.exact_entry = single_entry_rows(system.H);
  return op;
}

}  // namespace

bool MoreauState::any_pending() const {
  return std::any_of(pending_point.begin(), pending_point.end(), [](int p) { return p >= 0; });
}

MoreauState make_moreau_state(const LureInclusion& inclusion, const Vector& x0, double t0, InputSignal input,
                              double input_time_scale) {
  inclusion.validate();
  check_input_time_scale(input_time_scale, "make_moreau_state");
  const LureSystem& system = inclusion.system;
  const DiagonalMap& rho = inclusion.map;
  if (x0.size() != system.state_dim())
    throw ArgumentError(fmt::format("make_moreau_state: x0 has {} entries but the system's state_dim is {}", x0.size(),
                                    system.state_dim()));
  for (Eigen::Index i = 0; i < x0.size(); ++i)
    if (!std::isfinite(x0[i])) throw ArgumentError(fmt::format("make_moreau_state: x0[{}] = {} is not finite", i, x0[i]));
  if (!std::isfinite(t0)) throw ArgumentError(fmt::format("make_moreau_state: t0 = {} is not finite", t0));
  const int l = rho.dimension();
  MoreauState state;
  state.t = t0;
  state.x = x0;
  state.input = std::move(input);
  state.input_time_scale = input_time_scale;
  Vector u(system.input_dim()), v(l);
  evaluate_input(state.input, t0, u);
  feedback_argument(system, x0, u, v);
  state.lambda.resize(l);
  rho.selection(v, state.lambda);
  state.regions.assign(static_cast<std::size_t>(l), 0);
  rho.regions(v, state.regions);
  state.pending_point.assign(static_cast<std::size_t>(l), -1);
  state.pending_x = x0;

  // l = 1 starting on a set-valued point: the phase is the one the state is about to be in, by the
  // rule every paradigm shares (ScalarSetValuedMap::initial_region) with the multiplier that holds
  // v still, H (A x + B u) / (H G).
  const ScalarSetValuedMap& map = rho.component(0);
  const double HG = (system.H * system.G)(0, 0);
  if (l == 1 && map.is_set_valued_at(v[0]) && HG > 0.0) {
    Vector xdot = system.A * x0;
    if (system.input_dim() > 0) xdot += system.B * u;
    const double required = (system.H * xdot)(0) / HG;
    const Interval set = map.value(v[0]);
    state.regions[0] = map.initial_region(v[0], required);
    state.lambda[0] = std::clamp(required, set.lower, set.upper);
  }
  return state;
}

namespace detail {
struct StepFailure {
  Termination kind = Termination::reached_end_time;
  std::string message;
};
}  // namespace detail

namespace {
// For theta < 1 and the split law: each splittable component rho_i becomes its ThetaSplitMap
// (sigma_i + theta phi_i, what the step resolves implicitly); the others stay fully implicit. For
// theta = 1 the split changes nothing, and the implicit law has none: the map is rho itself.
DiagonalMap step_problem_map(const DiagonalMap& rho, double theta, MoreauLaw law) {
  if (theta == 1.0 || law == MoreauLaw::implicit) return rho;
  std::vector<std::shared_ptr<const ScalarSetValuedMap>> components;
  for (int i = 0; i < rho.dimension(); ++i) {
    const auto& original = rho.component_ptr(i);
    if (ThetaSplitMap::splittable(*original)) {
      components.push_back(std::make_shared<const ThetaSplitMap>(original, theta));
    } else {
      components.push_back(original);
    }
  }
  return DiagonalMap(std::move(components));
}
}  // namespace

// Everything a run needs that does not change between runs: the checked model, the step
// operator for h (and one for another step size), the step solver and its work vectors.
struct MoreauStepper::Impl {
  LureSystem system;
  DiagonalMap rho;
  MoreauOptions options;
  DiagonalMap step_map;                   // what the step problem resolves (see step_problem_map)
  std::vector<const ThetaSplitMap*> split;  // per component: its split, or null (fully implicit)
  bool splitting = false;                 // some component's smooth part goes by the theta-rule
  bool sparse_path;  // see "Linear algebra" in moreau.hpp; then the step operators carry only h and exact_entry
  MoreauStepOperator regular;
  MoreauStepOperator other;  // valid when other.h > 0
  MoreauStepSolver step_solver;
  std::unique_ptr<detail::SparseStepper> sparse;  // set iff sparse_path
  Vector u_previous, u_next, u_theta, x_free, v_free, v, x_new, lambda_new;
  Vector v_now, smooth_now;  // splitting: v_k and phi(v_k), the explicit part of the step
  std::vector<int> regions_new;
  std::vector<const ScalarSetValuedMap*> components;  // rho's, without DiagonalMap's bounds check and shared_ptr per step
  NullSink null_sink;
  MoreauSummary summary_, blank_summary_;  // advance()'s result, and what it starts from

  Impl(LureSystem system_, DiagonalMap rho_, const MoreauOptions& options_)
      : system(std::move(system_)), rho(std::move(rho_)), options(options_),
        step_map(step_problem_map(rho, options.theta, options.law)),
        sparse_path(options.linear_algebra == MoreauLinearAlgebra::sparse ||
                    (options.linear_algebra == MoreauLinearAlgebra::automatic && detail::sparse_step_pays(system))),
        regular(sparse_path ? step_size_only(system, options.h, options.theta)
                            : make_moreau_step_operator(system, options.h, options.theta, "simulate_moreau")),
        step_solver(step_map, options.newton_max_iterations, options.newton_tolerance) {
    if (sparse_path)
      sparse = std::make_unique<detail::SparseStepper>(system, step_map, options.h, options.theta,
                                                       options.newton_max_iterations, options.newton_tolerance);
    const int n = system.state_dim(), l = rho.dimension(), m = system.input_dim();
    split.assign(static_cast<std::size_t>(l), nullptr);
    for (int i = 0; i < l; ++i)
      if (step_map.component_ptr(i) != rho.component_ptr(i)) {
        split[static_cast<std::size_t>(i)] = static_cast<const ThetaSplitMap*>(&step_map.component(i));
        splitting = true;
      }
    v_now.setZero(l), smooth_now.setZero(l);
    u_previous.setZero(m), u_next.setZero(m), u_theta.setZero(m);
    x_free.setZero(n), x_new.setZero(n), v_free.setZero(l), v.setZero(l), lambda_new.setZero(l);
    regions_new.assign(static_cast<std::size_t>(l), 0);
    for (int i = 0; i < l; ++i) components.push_back(&rho.component(i));
  }

  const MoreauStepOperator& operator_for(double h) {
    if (std::abs(h - options.h) <= 1e-12 * options.h) return regular;
    if (other.h != h)
      other = sparse_path ? step_size_only(system, h, options.theta)
                          : make_moreau_step_operator(system, h, options.theta, "simulate_moreau");
    if (sparse) sparse->prepare(h);
    return other;
  }

  void check_state(const MoreauState& state, const char* caller) const;
  // One step from state.t to t_next with inputs u(state.t) = u_now, u(t_next) = u_step_end. On
  // failure the state is unchanged and report.ok is false; message says why.
  // The inputs by their storage (size input_dim): a Ref per argument and step would be made and
  // released in the loop of advance().
  MoreauStepReport take_step(const MoreauStepOperator& op, double t_next, MoreauState& state, const double* u_now_data,
                             const double* u_step_end_data, MoreauSink& sink, detail::StepFailure* failure);
  void report(MoreauSink& sink, MoreauState& state, int component, int from, int to, double t, ConstVectorRef x);
  int track_phases(MoreauState& state, MoreauSink& sink);
  int settle_pending(MoreauState& state, MoreauSink& sink);
  MoreauSummary advance(double t_end, MoreauState& state, MoreauSink& sink);
};

void MoreauStepper::Impl::check_state(const MoreauState& state, const char* caller) const {
  const int n = system.state_dim(), l = rho.dimension();
  if (state.x.size() != n)
    throw ArgumentError(fmt::format("{}: state.x has {} entries but the system's state_dim is {}", caller, state.x.size(), n));
  if (!all_finite(state.x) || !std::isfinite(state.t))
    throw ArgumentError(fmt::format("{}: the state (t = {}, x = [{}]) is not finite", caller, state.t,
                                    fmt::join(state.x.data(), state.x.data() + n, ", ")));
  if (state.lambda.size() != l || state.regions.size() != static_cast<std::size_t>(l) ||
      state.pending_point.size() != static_cast<std::size_t>(l) || state.pending_x.size() != n)
    throw ArgumentError(fmt::format("{}: the state is not sized for this map (l = {}); make it with make_moreau_state", caller, l));
  for (int i = 0; i < l; ++i) {
    const int r = state.regions[static_cast<std::size_t>(i)];
    if (r < 0 || r >= rho.component(i).region_count())
      throw ArgumentError(fmt::format("{}: state.regions[{}] = {} but component {} has {} regions", caller, i, r, i,
                                      rho.component(i).region_count()));
  }
}

void MoreauStepper::Impl::report(MoreauSink& sink, MoreauState& state, int component, int from, int to, double t,
                                 ConstVectorRef x) {
  state.regions[static_cast<std::size_t>(component)] = to;
  const MoreauPhaseChange change{t, component, from, to, state.jump_index, Eigen::Map<const Vector>(x.data(), x.size())};
  ++state.jump_index;
  sink.on_phase_change(change, state);
}

// The reversal rule of moreau.hpp: first decide the arrivals held back on the previous step,
// then report this step's changes, holding back arrivals at a point from a branch.
int MoreauStepper::Impl::track_phases(MoreauState& state, MoreauSink& sink) {
  const int l = rho.dimension();
  int changes = 0;
  for (int i = 0; i < l; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const int point = state.pending_point[k];
    if (point < 0) continue;
    state.pending_point[k] = -1;
    const int branch = state.regions[k];
    const int across = 2 * point - branch;  // the branch on the other side of the point
    report(sink, state, i, branch, regions_new[k] == across ? across : point, state.pending_t, state.pending_x);
    ++changes;
  }
  bool held = false;
  for (int i = 0; i < l; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const int from = state.regions[k], to = regions_new[k];
    if (from == to) continue;
    const bool arrival = !ScalarSetValuedMap::is_stick_region(from) && ScalarSetValuedMap::is_stick_region(to) &&
                         std::abs(to - from) == 1;
    if (arrival) {
      state.pending_point[k] = to;
      held = true;
    } else {
      report(sink, state, i, from, to, state.t, state.x);
      ++changes;
    }
  }
  if (held) {
    state.pending_t = state.t;
    state.pending_x = state.x;
  }
  return changes;
}

// Reports every held-back arrival as a stick (the end of an advance_to).
int MoreauStepper::Impl::settle_pending(MoreauState& state, MoreauSink& sink) {
  int changes = 0;
  for (int i = 0; i < rho.dimension(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    const int point = state.pending_point[k];
    if (point < 0) continue;
    state.pending_point[k] = -1;
    report(sink, state, i, state.regions[k], point, state.pending_t, state.pending_x);
    ++changes;
  }
  return changes;
}

MoreauStepReport MoreauStepper::Impl::take_step(const MoreauStepOperator& op, double t_next, MoreauState& state,
                                               const double* u_now_data, const double* u_step_end_data, MoreauSink& sink,
                                               detail::StepFailure* failure) {
  const int l = rho.dimension(), m = system.input_dim();
  const Eigen::Map<const Vector> u_now(u_now_data, m), u_step_end(u_step_end_data, m);
  MoreauStepReport out;
  if (sparse) {  // the same, by band solves (moreau_sparse_step.hpp), the Newton start included
    if (m > 0) u_theta = options.theta * u_step_end + (1.0 - options.theta) * u_now;
    lambda_new = state.lambda;  // as below: the Newton start, in the step map's terms
    if (splitting) {
      sparse->feedback(state.x, u_now, v_now);
      for (int i = 0; i < l; ++i) {
        const ThetaSplitMap* s = split[static_cast<std::size_t>(i)];
        smooth_now[i] = s ? s->smooth_part(v_now[i]) : 0.0;
      }
      lambda_new -= (1.0 - options.theta) * smooth_now;
      v_now = (1.0 - options.theta) * smooth_now;  // the explicit multiplier
      sparse->predict(op.h, state.x, lambda_new, u_theta, u_step_end, v_now, x_free, v_free);
    } else {
      sparse->predict(op.h, state.x, lambda_new, u_theta, u_step_end, Vector::ConstMapType(nullptr, 0), x_free, v_free);
    }
  } else if (!splitting) {
    const double theta = options.theta;
    for (int j = 0; j < m; ++j) u_theta[j] = theta * u_step_end[j] + (1.0 - theta) * u_now[j];
    detail::predict(op, system, state.x.data(), u_theta.data(), u_step_end.data(), x_free.data(), v_free.data());
  } else {
    detail::multiply(op.propagate, state.x, x_free);
    if (m > 0) {
      u_theta = options.theta * u_step_end + (1.0 - options.theta) * u_now;
      detail::multiply(op.input_gain, u_theta, x_new);
      x_free += x_new;
    }
    if (splitting) {  // the theta-rule's explicit part: x_free -= (1 - theta) h W G phi(v_k)
      feedback_argument(system, state.x, u_now, v_now);
      for (int i = 0; i < l; ++i) {
        const ThetaSplitMap* s = split[static_cast<std::size_t>(i)];
        smooth_now[i] = s ? s->smooth_part(v_now[i]) : 0.0;
      }
      detail::multiply(op.WG, smooth_now, x_new);
      x_free -= (1.0 - options.theta) * x_new;
    }
    feedback_argument(system, x_free, u_step_end, v_free);
  }
  if (!all_finite(v_free)) {  // a NaN input, or overflow (a non-finite x_free is caught in x_new below)
    out.ok = false;
    if (failure) *failure = {Termination::non_finite_state, fmt::format("the predicted state or the input u({}) is not finite", t_next)};
    return out;
  }
  // The Newton start, in the step map's terms when splitting; a substitution (triangular M) only
  // reads the multipliers it has already written.
  if (sparse || op.structure == MoreauStepStructure::coupled) {
    lambda_new = state.lambda;
    if (splitting) lambda_new -= (1.0 - options.theta) * smooth_now;
  }
  const MoreauStepSolverReport result = sparse ? sparse->solve(op.h, x_free, v_free, u_step_end, lambda_new, v, x_new)
                                           : step_solver.solve(op, v_free.data(), v.data(), lambda_new.data());
  out.iterations = result.iterations;
  out.residual = result.residual;
  if (!result.converged) {
    out.ok = false;
    if (failure)
      *failure = {Termination::solver_failure,
                  fmt::format("the semismooth Newton solve of the step problem did not converge at t = {} (residual {:.3g})",
                              t_next, result.residual)};
    return out;
  }
  if (!sparse) detail::correct(op, x_free.data(), lambda_new.data(), x_new.data());
  bool any_stuck = false;
  for (int i = 0; i < l; ++i) {
    const int region = components[static_cast<std::size_t>(i)]->region(v[i]);
    regions_new[static_cast<std::size_t>(i)] = region;
    any_stuck = any_stuck || ScalarSetValuedMap::is_stick_region(region);
  }
  if (any_stuck) detail::impose_stuck(op, system, regions_new.data(), v.data(), u_step_end.data(), x_new.data());
  // Report the multiplier of rho itself: lambda + (1 - theta) phi(v_{k+1}) lies in
  // sigma(v) + phi(v) = rho(v_{k+1}), as for theta = 1.
  for (int i = 0; i < l && splitting; ++i)
    if (const ThetaSplitMap* s = split[static_cast<std::size_t>(i)]) lambda_new[i] += (1.0 - options.theta) * s->smooth_part(v[i]);
  if (!all_finite(x_new) || !all_finite(lambda_new)) {
    out.ok = false;
    if (failure) *failure = {Termination::non_finite_state, fmt::format("the state became non-finite at t = {}", t_next)};
    return out;
  }
  state.x.swap(x_new);
  state.lambda.swap(lambda_new);
  state.t = t_next;
  // Most steps neither change a phase nor have an arrival held back to decide.
  bool quiet = true;
  for (int i = 0; i < l && quiet; ++i) {
    const auto k = static_cast<std::size_t>(i);
    quiet = state.pending_point[k] < 0 && state.regions[k] == regions_new[k];
  }
  out.jumps = quiet ? 0 : track_phases(state, sink);
  return out;
}

MoreauStepper::MoreauStepper(const LureInclusion& inclusion, const MoreauOptions& options) {
  if (const std::string problems = options.validate(); !problems.empty()) throw ArgumentError(problems);
  inclusion.validate();
  require_monotone(inclusion.map, options.monotonicity, "simulate_moreau", "the Moreau scheme");
  impl_ = std::make_unique<Impl>(inclusion.system, inclusion.map, options);
  inclusion_ = inclusion;
}

MoreauStepper::~MoreauStepper() = default;
MoreauStepper::MoreauStepper(MoreauStepper&&) noexcept = default;
MoreauStepper& MoreauStepper::operator=(MoreauStepper&&) noexcept = default;


const MoreauOptions& MoreauStepper::options() const { return impl_->options; }

MoreauLinearAlgebraInfo MoreauStepper::linear_algebra() const {
  MoreauLinearAlgebraInfo info;
  if (const detail::SparseStepper* sparse = impl_->sparse.get()) {
    info.sparse = true;
    info.lower_bandwidth = sparse->augmented_lower_bandwidth();
    info.upper_bandwidth = sparse->augmented_upper_bandwidth();
    info.newton_factorizations = sparse->newton_factorizations();
  }
  return info;
}

namespace {
// The input contract (input.hpp): a fixed step cannot carry out a declared time scale shorter than it.
// Every entry point checks it, the single steps too: an online loop must not be let through what
// advance_to refuses. Two comparisons when it holds, so the step stays allocation-free.
void refuse_step_over_input(const MoreauState& state, double h, const char* caller) {
  detail::refuse_step_over_input(h, state.input_time_scale, caller);
}
}  // namespace

MoreauSummary MoreauStepper::advance_to(double t_end, MoreauState& state, MoreauSink& sink) {
  refuse_step_over_input(state, impl_->options.h, "simulate_moreau");
  return impl_->advance(t_end, state, sink);
}

MoreauSummary MoreauStepper::advance_to(double t_end, MoreauState& state, HybridArc& arc) {
  const MoreauOptions& options = impl_->options;
  refuse_step_over_input(state, options.h, "simulate_moreau");
  ArcRecorder recorder(arc, impl_->rho, impl_->system.state_dim(), options.record_every);
  if (std::isfinite(t_end) && t_end > state.t) {
    const double steps = std::min((t_end - state.t) / options.h, static_cast<double>(options.max_steps));
    recorder.reserve(static_cast<long>(steps) + 1, 256);
  }
  return impl_->advance(t_end, state, recorder);
}

MoreauStepReport MoreauStepper::step(MoreauState& state) {
  Impl& impl = *impl_;
  refuse_step_over_input(state, impl.options.h, "MoreauStepper::step");
  const double t_next = state.t + impl.options.h;
  evaluate_input(state.input, state.t, impl.u_previous);
  evaluate_input(state.input, t_next, impl.u_next);
  return impl.take_step(impl.regular, t_next, state, impl.u_previous.data(), impl.u_next.data(), impl.null_sink, nullptr);
}

MoreauStepReport MoreauStepper::step(MoreauState& state, ConstVectorRef u_now, ConstVectorRef u_next) {
  Impl& impl = *impl_;
  refuse_step_over_input(state, impl.options.h, "MoreauStepper::step");
  return impl.take_step(impl.regular, state.t + impl.options.h, state, u_now.data(), u_next.data(), impl.null_sink, nullptr);
}

MoreauStepReport MoreauStepper::step_to(double t_next, MoreauState& state) {
  Impl& impl = *impl_;
  if (!(t_next > state.t) || !std::isfinite(t_next))
    throw ArgumentError(fmt::format("MoreauStepper::step_to: t_next = {} must be finite and after state.t = {}", t_next, state.t));
  refuse_step_over_input(state, t_next - state.t, "MoreauStepper::step_to");
  evaluate_input(state.input, state.t, impl.u_previous);
  evaluate_input(state.input, t_next, impl.u_next);
  return impl.take_step(impl.operator_for(t_next - state.t), t_next, state, impl.u_previous.data(), impl.u_next.data(), impl.null_sink,
                        nullptr);
}

MoreauSummary MoreauStepper::Impl::advance(double t_end, MoreauState& state, MoreauSink& sink) {
  using Clock = std::chrono::steady_clock;
  const auto wall_start = Clock::now();
  check_state(state, "simulate_moreau");
  if (!std::isfinite(t_end)) throw ArgumentError(fmt::format("simulate_moreau: t_end = {} is not finite", t_end));
  if (t_end < state.t)
    throw ArgumentError(fmt::format("simulate_moreau: t_end = {} is before the state's time t = {}", t_end, state.t));

  // The time-steppers' one step schedule: full steps of h, the last one landing on t_end.
  const detail::StepSchedule schedule(state.t, t_end, options.h, options.max_steps, "simulate_moreau");
  const long step_count = schedule.count();
  const MoreauStepOperator& last = operator_for(schedule.last_step());

  sink.on_start(state);
  evaluate_input(state.input, state.t, u_previous);
  // A constant input (constant_input()) is read once: u_next then keeps that value for every step.
  const bool constant_input = state.input && state.input.target<ConstantInput>() != nullptr;
  if (constant_input) evaluate_input(state.input, state.t, u_next);

  // Filled in place and copied out: a fresh MoreauSummary's default message is longer than the
  // short-string buffer, and building one would be advance_to's only allocation.
  summary_ = blank_summary_;
  MoreauSummary& summary = summary_;
  summary.h_used = options.h;
  summary.theta_used = options.theta;
  summary.law_used = options.law;
  summary.termination = Termination::reached_end_time;
  summary.message = "reached t_end";
  auto next_progress = wall_start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options.progress_interval_s));
  detail::StepFailure failure;
  for (long k = 1; k <= step_count; ++k) {
    const bool final_step = (k == step_count);
    const MoreauStepOperator& op = final_step ? last : regular;
    const double t_next = schedule.time(k);
    if (!constant_input) evaluate_input(state.input, t_next, u_next);
    const MoreauStepReport step = take_step(op, t_next, state, u_previous.data(), u_next.data(), sink, &failure);
    summary.newton_iterations += (op.structure == MoreauStepStructure::coupled) ? step.iterations : 0;
    summary.max_step_residual = std::max(summary.max_step_residual, step.residual);
    if (!step.ok) {
      summary.termination = failure.kind;
      summary.message = failure.message;
      summary.jumps += settle_pending(state, sink);
      sink.on_step(state, true);
      break;
    }
    u_previous.swap(u_next);
    ++summary.steps;
    summary.jumps += step.jumps;
    for (int i = 0; i < rho.dimension(); ++i)
      if (ScalarSetValuedMap::is_stick_region(regions_new[static_cast<std::size_t>(i)])) {
        ++summary.stick_steps;
        break;
      }
    if (final_step) summary.jumps += settle_pending(state, sink);
    sink.on_step(state, final_step);
    if (options.progress && (k & 1023) == 0 && Clock::now() >= next_progress) {
      options.progress(state.t, summary.jumps, summary.steps);
      next_progress = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options.progress_interval_s));
    }
  }
  if (step_count == 0) sink.on_step(state, true);
  summary.t_final = state.t;
  summary.wall_time_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
  return summary;
}

MoreauSummary simulate_moreau(const LureInclusion& inclusion, MoreauState& state, const MoreauOptions& options,
                              HybridArc& arc) {
  const auto wall_start = std::chrono::steady_clock::now();
  MoreauStepper stepper(inclusion, options);
  MoreauSummary summary = stepper.advance_to(options.t_end, state, arc);
  summary.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return summary;
}

MoreauSummary simulate_moreau(const LureInclusion& inclusion, MoreauState& state, const MoreauOptions& options,
                              MoreauSink& sink) {
  const auto wall_start = std::chrono::steady_clock::now();
  MoreauStepper stepper(inclusion, options);
  MoreauSummary summary = stepper.advance_to(options.t_end, state, sink);
  summary.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return summary;
}

}  // namespace hysim
