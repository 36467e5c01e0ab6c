// Time-stepping for linear complementarity systems (complementarity_stepping.hpp): the step
// operator per step size, the step's LCP and its checks, and the recording of pair switches.
#include "hysim/solvers/complementarity_stepping.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <unordered_map>

#include "hysim/core/complementarity/lemke.hpp"
#include "hysim/core/errors.hpp"
#include "step_schedule.hpp"

namespace hysim {

namespace {

// For the LCP of a state alone (lambda at x0): w = D lambda + C x0 + f0 + F u(t0).
Vector offset_at(const LinearComplementaritySystem& sys, const Vector& x, const Vector& u) {
  Vector q = sys.C * x;
  if (sys.f0.size()) q += sys.f0;
  if (sys.F.size()) q += sys.F * u;
  return q;
}

Vector input_at(const InputSignal& input, int m, double t) {
  Vector u = Vector::Zero(m);
  if (input && m > 0) input(t, u);
  return u;
}

}  // namespace

std::string ComplementarityStepOptions::validate() const {
  std::string problems;
  auto complain = [&](std::string what) { problems += (problems.empty() ? "" : "\n") + what; };
  if (!std::isfinite(t_end)) complain(fmt::format("ComplementarityStepOptions: t_end = {} is not finite", t_end));
  if (!(h > 0.0) || !std::isfinite(h)) complain(fmt::format("ComplementarityStepOptions: h must be finite and > 0, got {}", h));
  if (!(theta >= 0.5 && theta <= 1.0)) complain(fmt::format("ComplementarityStepOptions: theta must be in [0.5, 1], got {}", theta));
  if (record_every < 0)
    complain(fmt::format("ComplementarityStepOptions: record_every must be >= 1, or 0 for events only, got {}", record_every));
  if (max_steps < 1) complain(fmt::format("ComplementarityStepOptions: max_steps must be >= 1, got {}", max_steps));
  if (!(lcp_tolerance > 0.0 && lcp_tolerance < 1e-2))
    complain(fmt::format("ComplementarityStepOptions: lcp_tolerance must be in (0, 1e-2), got {}", lcp_tolerance));
  if (!(progress_interval_s > 0.0))
    complain(fmt::format("ComplementarityStepOptions: progress_interval_s must be > 0, got {}", progress_interval_s));
  return problems;
}

std::string ComplementaritySummary::brief_report() const {
  return fmt::format(
      "complementarity time-stepping (theta = {}, h = {}): {} at t = {} - {}; {} steps, {} pair switches, {} steps solved by the previous "
      "step's pairs, {} Lemke pivots, max LCP residual {:.3g}, step matrix {}, {:.3g} s",
      theta_used, h_used, to_string(termination), t_final, message, steps, switches, warm_starts, lcp_pivots, max_lcp_residual,
      step_matrix_monotone ? "monotone" : "not monotone", wall_time_s) + (warning.empty() ? "" : "; warning: " + warning);
}

ComplementarityState make_complementarity_state(const LinearComplementaritySystem& system, const Vector& x0, double t0, InputSignal input,
                                                double input_time_scale) {
  system.validate();
  const int n = system.state_dim(), k = system.pair_count();
  if (x0.size() != n)
    throw ArgumentError(fmt::format("make_complementarity_state: x0 has {} entries, the system has {} states", x0.size(), n));
  if (!x0.allFinite() || !std::isfinite(t0)) throw ArgumentError("make_complementarity_state: t0 and x0 must be finite");
  check_input_time_scale(input_time_scale, "make_complementarity_state");
  ComplementarityState s;
  s.t = t0;
  s.x = x0;
  s.lambda = Vector::Zero(k);
  s.on.assign(static_cast<std::size_t>(k), 0);
  // The pairs' phases at the start: the multipliers the algebraic relation gives at x0.
  const Vector q = offset_at(system, x0, input_at(input, system.input_dim(), t0));
  LemkeSolver lemke(k);
  Vector w(k);
  std::vector<char> basis(static_cast<std::size_t>(k), 0);
  const LcpReport r = lemke.solve(system.D.data(), system.D.outerStride(), k, q.data(), s.lambda.data(), w.data(), basis.data());
  if (r.status != LcpStatus::solved)
    throw ArgumentError(fmt::format("make_complementarity_state: at x0 the relation 0 <= C x0 + D lambda + f0 + F u ⊥ lambda >= 0 has no "
                                    "solution found ({}): x0 is not a state the system can be in",
                                    to_string(r.status)));
  for (int i = 0; i < k; ++i) s.on[static_cast<std::size_t>(i)] = static_cast<char>(system.pair_on(i, s.lambda[i]));
  s.input = std::move(input);
  s.input_time_scale = input_time_scale;
  return s;
}

// The step's matrices for one step size.
struct StepOperator {
  double h = -1.0;
  Matrix propagate;  // Wh^{-1} (I + h (1 - theta) A)
  Matrix drive;      // h Wh^{-1}
  Matrix response;   // h Wh^{-1} B: the state's response to lambda
  Matrix M;          // D + C response

  void form(const LinearComplementaritySystem& sys, double step, double theta) {
    h = step;
    const Eigen::Index n = sys.A.rows();
    const Matrix Wh = Matrix::Identity(n, n) - step * theta * sys.A;
    // Judged by the inverse's own residual, not by a rank test on Wh's entries: a circuit whose
    // time scales are far apart (L = 1e-300 beside C = 1e-6) has entries 1e290 apart and is still
    // inverted to working precision.
    const Matrix inverse = Eigen::PartialPivLU<Matrix>(Wh).inverse();
    const double residual = (Wh * inverse - Matrix::Identity(n, n)).cwiseAbs().maxCoeff();
    if (!inverse.allFinite() || !(residual <= 1e-8))
      throw ModelError(fmt::format("ComplementarityStepper: I - h theta A cannot be inverted to working precision for h = {}, theta = {} "
                                   "(|(I - h theta A) X - I| = {:.3g} for its computed inverse X): A has an eigenvalue near 1 / (h theta), "
                                   "take another h",
                                   step, theta, residual));
    propagate = inverse * (Matrix::Identity(n, n) + step * (1.0 - theta) * sys.A);
    drive = step * inverse;
    response = drive * sys.B;
    M = sys.D + sys.C * response;
  }
};

struct ComplementarityStepper::Impl {
  LinearComplementaritySystem sys;
  ComplementarityStepOptions opt;
  int n = 0, k = 0, m = 0;
  StepOperator regular, shortened;
  bool monotone = false;
  double fastest_rate = 0.0;  // the spectral radius of A
  LemkeSolver lemke;

  // Work space of a step, sized once.
  Vector u_now, u_next, u_bar, drift, x_free, q, lambda, w, x_next;
  std::vector<char> basis, on_next;
  std::string failure;

  // Recording (advance_to only).
  HybridArc* arc = nullptr;
  ComplementaritySummary* summary = nullptr;
  std::unordered_map<std::string, ModeId> modes;
  std::string mode_name, combined_label;
  ModeId mode = 0;
  std::vector<std::size_t> label_on, label_off;
  int since_sample = 0;

  Impl(const LinearComplementaritySystem& system, const ComplementarityStepOptions& options)
      : sys(system), opt(options), n(system.state_dim()), k(system.pair_count()), m(system.input_dim()), lemke(system.pair_count(), options.lcp_tolerance) {
    regular.form(sys, opt.h, opt.theta);
    const Eigen::SelfAdjointEigenSolver<Matrix> symmetric_part(regular.M + regular.M.transpose(), Eigen::EigenvaluesOnly);
    monotone = symmetric_part.eigenvalues().minCoeff() >= -1e-12 * std::max(1.0, regular.M.cwiseAbs().maxCoeff());
    fastest_rate = Eigen::EigenSolver<Matrix>(sys.A, false).eigenvalues().cwiseAbs().maxCoeff();
    u_now = u_next = u_bar = Vector::Zero(m);
    drift = x_free = x_next = Vector::Zero(n);
    q = lambda = w = Vector::Zero(k);
    basis.assign(static_cast<std::size_t>(k), 0);
    on_next.assign(static_cast<std::size_t>(k), 0);
  }

  // One step to t_next with the operator op; the state is changed only on success.
  bool step(ComplementarityState& s, const StepOperator& op, double t_next, ComplementarityStepReport& report) {
    failure.clear();
    if (m > 0 && s.input) {
      s.input(s.t, u_now);
      s.input(t_next, u_next);
      u_bar = opt.theta * u_next + (1.0 - opt.theta) * u_now;
    }
    drift.setZero();
    if (sys.e0.size()) drift += sys.e0;
    if (sys.E.size()) drift.noalias() += sys.E * u_bar;
    x_free.noalias() = op.propagate * s.x;
    x_free.noalias() += op.drive * drift;
    q.noalias() = sys.C * x_free;
    if (sys.f0.size()) q += sys.f0;
    if (sys.F.size()) q.noalias() += sys.F * u_next;
    for (int i = 0; i < k; ++i) basis[static_cast<std::size_t>(i)] = static_cast<char>(s.lambda[i] > 0.0);
    const LcpReport r = lemke.solve(op.M.data(), op.M.outerStride(), k, q.data(), lambda.data(), w.data(), basis.data());
    report.pivots = r.pivots;
    report.residual = r.residual;
    if (r.status != LcpStatus::solved) {
      const char* why = r.status == LcpStatus::ray
                            ? (monotone ? "Lemke's method ended on a ray, and the step matrix is monotone, so the step has no solution"
                                        : "Lemke's method ended on a ray; the step matrix is not monotone, so this does not prove that "
                                          "no solution exists")
                            : "the step's LCP was not solved";
      return fail(s, t_next, fmt::format("{} ({}, residual {:.3g})", why, to_string(r.status), r.residual), report);
    }
    x_next = x_free;
    x_next.noalias() += op.response * lambda;
    if (!x_next.allFinite()) return fail(s, t_next, "the state is not finite", report);
    if (summary && r.pivots == 0) ++summary->warm_starts;
    for (int i = 0; i < k; ++i) on_next[static_cast<std::size_t>(i)] = static_cast<char>(sys.pair_on(i, lambda[i]));
    // Pairs that switch in the same step switch together (the four diodes of a bridge at a zero
    // of v): one event, labelled by every switch, so the arc never shows a mode it did not visit.
    int changed = 0, only = -1;
    for (int i = 0; i < k; ++i)
      if (on_next[static_cast<std::size_t>(i)] != s.on[static_cast<std::size_t>(i)]) ++changed, only = i;
    if (changed > 0) {
      if (arc) record_switch(s, changed == 1 ? only : -1, t_next);
      s.on = on_next;
      ++s.jump_index;
      report.switches = changed;
    }
    s.t = t_next;
    s.x = x_next;
    s.lambda = lambda;
    return true;
  }

  bool fail(const ComplementarityState& s, double t_next, const std::string& why, ComplementarityStepReport& report) {
    std::string on_pairs;
    for (int i = 0; i < k; ++i)
      if (s.on[static_cast<std::size_t>(i)]) on_pairs += (on_pairs.empty() ? "" : ", ") + sys.pair_name(i);
    failure = fmt::format("step from t = {} to {} (step {}): {}; pairs on before the step: {}", s.t, t_next, summary ? summary->steps + 1 : 0,
                          why, on_pairs.empty() ? "none" : on_pairs);
    report.ok = false;
    if (summary) summary->termination = Termination::solver_failure;
    return false;
  }

  // The event of the step ending at t_next: `pair` the one pair that switched, or -1 for several
  // (on_next holds the new phases, s.on the old ones).
  void record_switch(const ComplementarityState& s, int pair, double t_next) {
    const ModeId from = mode;
    const ModeId to = mode_of(on_next);
    std::size_t label = 0;
    if (pair >= 0) {
      label = on_next[static_cast<std::size_t>(pair)] ? label_on[static_cast<std::size_t>(pair)] : label_off[static_cast<std::size_t>(pair)];
    } else {
      combined_label.clear();
      for (int i = 0; i < k; ++i) {
        const auto ui = static_cast<std::size_t>(i);
        if (on_next[ui] == s.on[ui]) continue;
        if (!combined_label.empty()) combined_label += ',';
        combined_label += arc->labels()[on_next[ui] ? label_on[ui] : label_off[ui]];
      }
      label = arc->add_label(combined_label);
    }
    arc->add_sample(t_next, s.jump_index, from, x_next);
    arc->add_event(t_next, s.jump_index, from, to, label, x_next, x_next);
    arc->add_sample(t_next, s.jump_index + 1, to, x_next);
    mode = to;
  }

  ModeId mode_of(const std::vector<char>& on) {
    sys.append_mode_name(on, mode_name);
    if (const auto it = modes.find(mode_name); it != modes.end()) return it->second;
    const ModeId id = arc->add_mode(mode_name);
    modes.emplace(mode_name, id);
    return id;
  }

  void start_recording(HybridArc& a, const ComplementarityState& s) {
    if (a.empty() && a.events().empty() && a.state_dim() != n) a.reset({}, n);
    if (a.state_dim() != n)
      throw ArgumentError(fmt::format("ComplementarityStepper::advance_to: the arc holds states of dimension {}, the system has {}",
                                      a.state_dim(), n));
    arc = &a;
    label_on.resize(static_cast<std::size_t>(k));
    label_off.resize(static_cast<std::size_t>(k));
    for (int i = 0; i < k; ++i) {
      label_on[static_cast<std::size_t>(i)] = a.add_label(sys.switch_label(i, true));
      label_off[static_cast<std::size_t>(i)] = a.add_label(sys.switch_label(i, false));
    }
    modes.clear();
    mode = mode_of(s.on);
    since_sample = 0;
    if (a.empty() || a.time(a.size() - 1) != s.t) a.add_sample(s.t, s.jump_index, mode, s.x);
  }

  void sample(const ComplementarityState& s, bool last) {
    ++since_sample;
    if (!last && !(opt.record_every > 0 && since_sample >= opt.record_every)) return;
    since_sample = 0;
    const std::size_t size = arc->size();
    if (size > 0 && arc->time(size - 1) == s.t && arc->jump_index(size - 1) == s.jump_index) return;
    arc->add_sample(s.t, s.jump_index, mode, s.x);
  }
};

ComplementarityStepper::ComplementarityStepper(const LinearComplementaritySystem& system, const ComplementarityStepOptions& options) {
  system.validate();
  if (const std::string problems = options.validate(); !problems.empty()) throw ArgumentError(problems);
  impl_ = std::make_unique<Impl>(system, options);
}
ComplementarityStepper::~ComplementarityStepper() = default;
ComplementarityStepper::ComplementarityStepper(ComplementarityStepper&&) noexcept = default;
ComplementarityStepper& ComplementarityStepper::operator=(ComplementarityStepper&&) noexcept = default;

const std::string& ComplementarityStepper::last_failure() const { return impl_->failure; }
const Matrix& ComplementarityStepper::step_matrix() const { return impl_->regular.M; }
const LinearComplementaritySystem& ComplementarityStepper::system() const { return impl_->sys; }
const ComplementarityStepOptions& ComplementarityStepper::options() const { return impl_->opt; }

namespace {

void check_state(const ComplementarityStepper& stepper, const ComplementarityState& s, const char* caller) {
  const LinearComplementaritySystem& sys = stepper.system();
  if (s.x.size() != sys.state_dim() || s.lambda.size() != sys.pair_count() || static_cast<int>(s.on.size()) != sys.pair_count())
    throw ArgumentError(fmt::format("{}: the state is not of this system ({} states, {} pairs): make it with make_complementarity_state",
                                    caller, sys.state_dim(), sys.pair_count()));
  if (!s.x.allFinite() || !std::isfinite(s.t)) throw ArgumentError(fmt::format("{}: the state's t and x must be finite", caller));
  detail::refuse_step_over_input(stepper.options().h, s.input_time_scale, caller);
}

}  // namespace

ComplementarityStepReport ComplementarityStepper::step(ComplementarityState& state) {
  check_state(*this, state, "ComplementarityStepper::step");
  ComplementarityStepReport report;
  impl_->arc = nullptr;
  impl_->summary = nullptr;
  impl_->step(state, impl_->regular, state.t + impl_->opt.h, report);
  return report;
}

ComplementaritySummary ComplementarityStepper::advance_to(double t_end, ComplementarityState& state, HybridArc& arc) {
  check_state(*this, state, "ComplementarityStepper::advance_to");
  Impl& im = *impl_;
  const detail::StepSchedule schedule(state.t, t_end, im.opt.h, im.opt.max_steps, "ComplementarityStepper::advance_to");
  const double last_h = schedule.last_step();
  if (std::abs(last_h - im.opt.h) > 1e-12 * im.opt.h && im.shortened.h != last_h) im.shortened.form(im.sys, last_h, im.opt.theta);
  ComplementaritySummary summary;
  summary.h_used = im.opt.h;
  summary.theta_used = im.opt.theta;
  summary.step_matrix_monotone = im.monotone;
  summary.fastest_rate = im.fastest_rate;
  if (im.fastest_rate * im.opt.h > 1.0)
    summary.warning = fmt::format("h = {:.3g} is longer than the fastest time scale of A, 1 / rho(A) = {:.3g} (h rho(A) = {:.3g}): the "
                                  "steps do not resolve that motion; the result is the scheme's, not the circuit's (take h <= {:.3g})",
                                  im.opt.h, 1.0 / im.fastest_rate, im.fastest_rate * im.opt.h, 0.1 / im.fastest_rate);
  summary.termination = Termination::reached_end_time;
  summary.message = "reached t_end";
  im.summary = &summary;
  im.start_recording(arc, state);
  if (im.opt.record_every > 0) {
    const auto kept = static_cast<std::size_t>(schedule.count() / im.opt.record_every) + 4;
    arc.reserve(arc.size() + kept, arc.events().size() + 16);
  }
  const auto start = std::chrono::steady_clock::now();
  detail::ProgressThrottle progress(im.opt.progress_interval_s);
  for (long step = 1; step <= schedule.count(); ++step) {
    const bool last = step == schedule.count();
    const StepOperator& op = last && std::abs(last_h - im.opt.h) > 1e-12 * im.opt.h ? im.shortened : im.regular;
    ComplementarityStepReport report;
    if (!im.step(state, op, schedule.time(step), report)) {
      summary.message = im.failure;
      break;
    }
    ++summary.steps;
    summary.switches += report.switches;
    summary.lcp_pivots += report.pivots;
    summary.max_lcp_residual = std::max(summary.max_lcp_residual, report.residual);
    im.sample(state, last);
    if (im.opt.progress) progress.step(summary.steps, [&] { im.opt.progress(state.t, summary.switches, summary.steps); });
  }
  summary.t_final = state.t;
  summary.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  im.summary = nullptr;
  im.arc = nullptr;
  return summary;
}

ComplementaritySummary simulate_complementarity(const LinearComplementaritySystem& system, ComplementarityState& state,
                                                const ComplementarityStepOptions& options, HybridArc& arc) {
  ComplementarityStepper stepper(system, options);
  return stepper.advance_to(options.t_end, state, arc);
}

}  // namespace hysim
