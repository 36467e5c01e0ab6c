// Moreau–Jean time-stepping (moreau_jean.hpp): the step, the contact solve and its checks, and
// the recording of impacts and contact phases.
#include "hysim/solvers/moreau_jean.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iterator>
#include <optional>
#include <unordered_map>

#include "hysim/core/errors.hpp"
#include "hysim/core/complementarity/lcp.hpp"
#include "step_schedule.hpp"
#include "hysim/core/complementarity/lemke.hpp"

namespace hysim {

Vector MoreauJeanState::x() const {
  Vector x(q.size() + v.size());
  x << q, v;
  return x;
}

namespace {

// (t0, q0, v0) with every contact free and no impulse: the start of a run of either description.
MoreauJeanState free_state(double t0, const Vector& q0, const Vector& v0, int contacts) {
  MoreauJeanState s;
  s.t = t0;
  s.q = q0;
  s.v = v0;
  s.impulse = Vector::Zero(contacts);
  s.tangential_impulse = Vector::Zero(contacts);
  s.phases.assign(static_cast<std::size_t>(contacts), ContactPhase::free);
  return s;
}

}  // namespace

MoreauJeanState make_moreau_jean_state(const LinearMechanicalSystem& system, const Vector& q0, const Vector& v0, double t0,
                                       InputSignal input, double input_time_scale) {
  system.validate();
  const int n = system.dofs();
  if (q0.size() != n || v0.size() != n)
    throw ArgumentError(fmt::format("make_moreau_jean_state: q0 has {} and v0 {} entries, the system has {} dofs", q0.size(), v0.size(), n));
  if (!q0.allFinite() || !v0.allFinite() || !std::isfinite(t0))
    throw ArgumentError("make_moreau_jean_state: t0, q0 and v0 must be finite");
  check_input_time_scale(input_time_scale, "make_moreau_jean_state");
  const Vector g = system.gaps(q0);
  const double allowed = 1e-9 * std::max(1.0, system.g0.cwiseAbs().maxCoeff());
  for (int i = 0; i < system.contacts(); ++i)
    if (g[i] < -allowed)
      throw ArgumentError(fmt::format("make_moreau_jean_state: the initial state penetrates contact {} (gap {:.6g} < 0)",
                                      system.contact_name(i), g[i]));
  MoreauJeanState s = free_state(t0, q0, v0, system.contacts());
  s.input = std::move(input);
  s.input_time_scale = input_time_scale;
  return s;
}

std::string_view to_string(MoreauJeanLaw law) {
  switch (law) {
    case MoreauJeanLaw::dissipative: return "dissipative";
    case MoreauJeanLaw::newton: return "newton";
  }
  return "unknown";
}

std::string MoreauJeanOptions::validate() const {
  std::string problems;
  auto complain = [&](std::string what) { problems += (problems.empty() ? "" : "\n") + what; };
  if (!std::isfinite(t_end)) complain(fmt::format("MoreauJeanOptions: t_end = {} is not finite", t_end));
  if (!(h > 0.0) || !std::isfinite(h)) complain(fmt::format("MoreauJeanOptions: h must be finite and > 0, got {}", h));
  if (!(theta >= 0.5 && theta <= 1.0)) complain(fmt::format("MoreauJeanOptions: theta must be in [0.5, 1], got {}", theta));
  if (!(gamma >= 0.0 && gamma <= 1.0)) complain(fmt::format("MoreauJeanOptions: gamma must be in [0, 1], got {}", gamma));
  if (law != MoreauJeanLaw::dissipative && law != MoreauJeanLaw::newton)
    complain(fmt::format("MoreauJeanOptions: law = {} is not dissipative or newton", static_cast<int>(law)));
  if (record_every < 0) complain(fmt::format("MoreauJeanOptions: record_every must be >= 1, or 0 for events only, got {}", record_every));
  if (max_steps < 1) complain(fmt::format("MoreauJeanOptions: max_steps must be >= 1, got {}", max_steps));
  if (!(lcp_tolerance > 0.0 && lcp_tolerance < 1e-2))
    complain(fmt::format("MoreauJeanOptions: lcp_tolerance must be in (0, 1e-2), got {}", lcp_tolerance));
  if (!(progress_interval_s > 0.0)) complain(fmt::format("MoreauJeanOptions: progress_interval_s must be > 0, got {}", progress_interval_s));
  return problems;
}

std::string MoreauJeanSummary::brief_report() const {
  return fmt::format(
      "Moreau-Jean (theta = {}, gamma = {}, h = {}{}): {} at t = {} - {}; {} steps, {} impacts, {} contact phase changes, {} steps with "
      "contacts active, min gap {:.3g}, max contact residual {:.3g}, {} pivots, {:.3g} s",
      theta_used, gamma_used, h_used, law_used == MoreauJeanLaw::newton ? ", Newton's law on separating contacts" : "", to_string(termination), t_final, message, steps, impacts, phase_changes, contact_steps, min_gap,
      max_lcp_residual, lcp_pivots, wall_time_s);
}

struct MoreauJeanStepper::Impl {
  LinearMechanicalSystem sys;
  MoreauJeanOptions opt;
  int n = 0, c = 0, m = 0;
  Vector restitution;

  // The step operator, for the step size h_factored.
  double h_factored = -1.0;
  Eigen::LLT<Matrix> mhat;
  Matrix minv_w;      // Mhat^{-1} W (n x c)
  Matrix delassus;    // W^T Mhat^{-1} W (c x c)
  bool has_C = false, has_K = false, has_f0 = false, has_F = false;

  // Work storage, sized once.
  Vector rhs, v_free, v_next, q_next, gaps, U_k, U_next, u_k, u_next, u_bar, P, b_act, z_act, w_act, x_minus, x_plus;
  Matrix D_act;
  std::vector<int> active;
  std::vector<char> basis;
  std::vector<ContactPhase> new_phases;
  std::vector<char> rebound;
  std::vector<int> single_coordinate;  // per contact: the one q_j its gap depends on, or -1
  std::vector<double> w_norm;          // per contact: |w_i|_1
  // Contacts touch few coordinates (a chain: two each): their gradients, and Mhat^{-1} w_i when
  // Mhat is diagonal, are kept as their non-zeros, so that a step costs O(non-zeros), not O(n c).
  std::vector<std::vector<std::pair<int, double>>> w_nonzeros, minv_w_nonzeros;
  bool mhat_diagonal = false;
  Vector mhat_inverse;     // 1 / diag(Mhat), when diagonal
  Vector free_increment;   // h Mhat^{-1} f0, when f0 is the only force (no C, K, input)
  LcpSolver lcp;
  std::string failure;

  // Coulomb friction (contacts with mu > 0): the frictional step LCP over the active contacts,
  // unknowns (P_N, beta+, beta-, lambda) with P_T = beta+ - beta- and lambda the sliding speed,
  // solved by Lemke's method (its matrix is copositive-plus, not symmetric).
  bool frictional = false;
  Vector mu;
  Matrix minv_wt;        // Mhat^{-1} Wt (n x c)
  Matrix d_nt, d_tt;     // W^T Mhat^{-1} Wt, Wt^T Mhat^{-1} Wt
  LemkeSolver lemke{1};
  Matrix M_f;
  Vector q_f, z_f, w_f, P_t, U_t_free;
  std::vector<char> basis_f;
  std::vector<int> active_f;           // the active contacts with friction
  std::vector<int> single_tangent;     // per contact: the one q_j its tangent moves, or -1
  std::vector<double> wt_norm;
  std::vector<std::size_t> label_transition;  // per contact, 3 x 3: the label of from -> to

  // A Lagrangian system (lagrangian_system.hpp): sys is its linearisation for each step, M and
  // f0 at the theta-point, W = W(q_k), g0 = g(q_k) - W^T q_k, re-formed by relinearize() before
  // the step, which then runs as for the linear description.
  std::optional<LagrangianSystem> lagrangian;
  Vector f_work, q_theta, v_theta, gap_work;
  Matrix mh;  // Mhat, formed in place

  // Recording.
  HybridArc* arc = nullptr;
  std::vector<std::size_t> label_impact, label_close, label_open;
  ModeId mode = 0;
  std::string mode_name;  // reused buffer
  std::unordered_map<std::string, ModeId> modes;
  long since_sample = 0;
  MoreauJeanSummary* summary = nullptr;

  Impl(const LinearMechanicalSystem& s, const MoreauJeanOptions& o) : sys(s), opt(o), lcp(std::max(1, static_cast<int>(s.W.cols())), o.lcp_tolerance) {
    n = sys.dofs();
    c = sys.contacts();
    m = sys.input_dim();
    restitution = sys.restitution;
    has_C = sys.C.size() != 0;
    has_K = sys.K.size() != 0;
    has_f0 = sys.f0.size() != 0;
    has_F = sys.F.size() != 0;
    for (Vector* w : {&rhs, &v_free, &v_next, &q_next, &x_minus, &x_plus}) w->setZero(n);
    x_minus.setZero(2 * n);
    x_plus.setZero(2 * n);
    for (Vector* w : {&gaps, &U_k, &U_next, &P, &b_act, &z_act, &w_act}) w->setZero(c);
    for (Vector* w : {&u_k, &u_next, &u_bar}) w->setZero(m);
    D_act.setZero(c, c);
    minv_w.setZero(n, c);
    delassus.setZero(c, c);
    active.assign(static_cast<std::size_t>(c), 0);
    basis.assign(static_cast<std::size_t>(c), 0);
    new_phases.assign(static_cast<std::size_t>(c), ContactPhase::free);
    rebound.assign(static_cast<std::size_t>(c), 0);
    single_coordinate.assign(static_cast<std::size_t>(c), -1);
    w_norm.assign(static_cast<std::size_t>(c), 0.0);
    for (int i = 0; i < c; ++i) w_norm[static_cast<std::size_t>(i)] = sys.W.col(i).cwiseAbs().sum();
    w_nonzeros.resize(static_cast<std::size_t>(c));
    minv_w_nonzeros.resize(static_cast<std::size_t>(c));
    for (int i = 0; i < c; ++i)
      for (int j = 0; j < n; ++j)
        if (sys.W(j, i) != 0.0) w_nonzeros[static_cast<std::size_t>(i)].emplace_back(j, sys.W(j, i));
    for (int i = 0; i < c; ++i) {
      Eigen::Index j = 0;
      if ((sys.W.col(i).array() != 0.0).count() == 1) {
        sys.W.col(i).cwiseAbs().maxCoeff(&j);
        single_coordinate[static_cast<std::size_t>(i)] = static_cast<int>(j);
      }
    }
    frictional = sys.has_friction();
    if (frictional) {
      mu = sys.friction;
      lemke = LemkeSolver(4 * c, o.lcp_tolerance);
      M_f.setZero(4 * c, 4 * c);
      for (Vector* w : {&q_f, &z_f, &w_f}) w->setZero(4 * c);
      basis_f.assign(static_cast<std::size_t>(4 * c), 0);
      active_f.assign(static_cast<std::size_t>(c), 0);
      U_t_free.setZero(c);
      single_tangent.assign(static_cast<std::size_t>(c), -1);
      wt_norm.assign(static_cast<std::size_t>(c), 0.0);
      for (int i = 0; i < c; ++i) {
        wt_norm[static_cast<std::size_t>(i)] = sys.Wt.col(i).cwiseAbs().sum();
        Eigen::Index j = 0;
        if ((sys.Wt.col(i).array() != 0.0).count() == 1) {
          sys.Wt.col(i).cwiseAbs().maxCoeff(&j);
          single_tangent[static_cast<std::size_t>(i)] = static_cast<int>(j);
        }
      }
    }
    P_t.setZero(c);
    if (!factorize(opt.h))
      throw ModelError(fmt::format("MoreauJeanStepper: M + h theta C + h^2 theta^2 K is not positive definite at h = {}", opt.h));
  }

  // The linearisation of the Lagrangian system for the step from s (see above). The smooth part
  // is the explicit midpoint rule: M and f at the theta-point (q_k + theta h v_k, with the
  // velocity predicted by theta h M^{-1} f(t_k, q_k, v_k)), so that it is second order between
  // contacts (theta = 1/2) where f depends on v or M on q; W and g at q_k.
  // False (and the step fails, naming the function) for a value that is not finite or an M that
  // is not positive definite there.
  bool relinearize(const MoreauJeanState& s, double h, MoreauJeanStepReport& report) {
    const LagrangianSystem& l = *lagrangian;
    l.gradients(s.q, sys.W);
    l.gaps(s.q, gap_work);
    if (!sys.W.allFinite() || !gap_work.allFinite())
      return fail(s, 0, fmt::format("the {} of the Lagrangian system are not finite at the step's start", sys.W.allFinite() ? "gaps" : "gradients"),
                  report, Termination::non_finite_state);
    if (frictional) {
      l.tangents(s.q, sys.Wt);
      if (!sys.Wt.allFinite()) return fail(s, 0, "the tangents of the Lagrangian system are not finite at the step's start", report,
                                           Termination::non_finite_state);
      for (int i = 0; i < c; ++i) {
        wt_norm[static_cast<std::size_t>(i)] = sys.Wt.col(i).cwiseAbs().sum();
        int count = 0, last = -1;
        for (int j = 0; j < n; ++j)
          if (sys.Wt(j, i) != 0.0) ++count, last = j;
        single_tangent[static_cast<std::size_t>(i)] = count == 1 ? last : -1;
      }
    }
    sys.g0 = gap_work;
    sys.g0.noalias() -= sys.W.transpose() * s.q;
    for (int i = 0; i < c; ++i) {
      auto& nz = w_nonzeros[static_cast<std::size_t>(i)];
      nz.clear();
      int count = 0, last = -1;
      for (int j = 0; j < n; ++j)
        if (sys.W(j, i) != 0.0) nz.emplace_back(j, sys.W(j, i)), ++count, last = j;
      single_coordinate[static_cast<std::size_t>(i)] = count == 1 ? last : -1;
      w_norm[static_cast<std::size_t>(i)] = sys.W.col(i).cwiseAbs().sum();
    }
    const double th = opt.theta * h;
    q_theta = s.q + th * s.v;
    l.mass(q_theta, sys.M);
    if (!sys.M.allFinite()) return fail(s, 0, "the mass matrix M(q) is not finite at the step's theta-point", report, Termination::non_finite_state);
    h_factored = -1.0;  // M and W changed
    if (!factorize(h)) return fail(s, 0, "the mass matrix M(q) is not positive definite at the step's theta-point", report);
    if (l.force) {
      l.force(s.t, s.q, s.v, f_work);
      mhat.solveInPlace(f_work);
      v_theta = s.v + th * f_work;
      l.force(s.t + th, q_theta, v_theta, f_work);
      if (!f_work.allFinite()) return fail(s, 0, "the force f(t, q, v) is not finite", report, Termination::non_finite_state);
    } else {
      f_work.setZero();
    }
    sys.f0 = f_work;
    return true;
  }

  // False if Mhat is not positive definite (for the linear description, checked by validate(),
  // that cannot happen; a Lagrangian system's M(q) may fail it at some q).
  bool factorize(double h) {
    if (h == h_factored) return true;
    mh = sys.M;
    if (has_C) mh += h * opt.theta * sys.C;
    if (has_K) mh += h * h * opt.theta * opt.theta * sys.K;
    mhat.compute(mh);
    if (mhat.info() != Eigen::Success) return false;
    minv_w = mhat.solve(sys.W);
    delassus.noalias() = sys.W.transpose() * minv_w;
    mhat_diagonal = mh.isDiagonal(0.0);
    if (mhat_diagonal) {
      mhat_inverse = mh.diagonal().cwiseInverse();
      for (int i = 0; i < c; ++i) {
        auto& nz = minv_w_nonzeros[static_cast<std::size_t>(i)];
        nz.clear();
        for (const auto& [j, w] : w_nonzeros[static_cast<std::size_t>(i)]) nz.emplace_back(j, w * mhat_inverse[j]);
      }
    }
    free_increment.setZero(n);
    if (has_f0 && !lagrangian) free_increment = h * mhat.solve(sys.f0);
    if (frictional) {
      minv_wt = mhat.solve(sys.Wt);
      d_nt.noalias() = sys.W.transpose() * minv_wt;
      d_tt.noalias() = sys.Wt.transpose() * minv_wt;
    }
    h_factored = h;
    return true;
  }

  // w_i^T x over the non-zeros of w_i.
  double w_dot(int i, const Vector& x) const {
    double sum = 0.0;
    for (const auto& [j, w] : w_nonzeros[static_cast<std::size_t>(i)]) sum += w * x[j];
    return sum;
  }

  // x += z Mhat^{-1} w_i (over its non-zeros when Mhat is diagonal).
  void add_minv_w(int i, double z, Vector& x) const {
    if (mhat_diagonal) {
      for (const auto& [j, w] : minv_w_nonzeros[static_cast<std::size_t>(i)]) x[j] += z * w;
    } else {
      x.noalias() += minv_w.col(i) * z;
    }
  }

  void read_input(const InputSignal& input, double t, Vector& u) {
    if (m == 0) return;
    if (input) input(t, u);
    else u.setZero();
  }

  // One step of size h from state; on success the state is advanced and the events recorded.
  // t_next: the step's end time as the caller counts it (t_start + k h), so that events and
  // samples carry the same time.
  bool step(MoreauJeanState& s, double h, double t_next, MoreauJeanStepReport& report) {
    failure.clear();
    if (lagrangian && !relinearize(s, h, report)) return false;
    if (!factorize(h))
      throw ModelError(fmt::format("MoreauJeanStepper: M + h theta C + h^2 theta^2 K is not positive definite at h = {}", h));
    const double theta = opt.theta;
    // The free velocity: v_free = v_k + Mhat^{-1} h (f0 + F ubar - C v_k - K (q_k + h theta v_k)).
    if (!has_F && !has_C && !has_K && !lagrangian) {
      v_free = s.v + free_increment;  // a constant force alone: its increment is computed once per h
    } else {
      rhs.setZero();
      if (has_f0) rhs += sys.f0;
      if (has_F) {
        read_input(s.input, s.t, u_k);
        read_input(s.input, s.t + h, u_next);
        u_bar = theta * u_next + (1.0 - theta) * u_k;
        rhs.noalias() += sys.F * u_bar;
      }
      if (has_C) rhs.noalias() -= sys.C * s.v;
      if (has_K) {
        q_next = s.q + (h * theta) * s.v;  // scratch
        rhs.noalias() -= sys.K * q_next;
      }
      rhs *= h;
      if (mhat_diagonal) rhs.array() *= mhat_inverse.array();
      else mhat.solveInPlace(rhs);
      v_free = s.v + rhs;
    }

    // The active contacts: predicted gap g + gamma h U <= 0.
    for (int i = 0; i < c; ++i) {
      gaps[i] = w_dot(i, s.q) + sys.g0[i];
      U_k[i] = w_dot(i, s.v);
    }
    int k = 0;
    for (int i = 0; i < c; ++i)
      if (gaps[i] + opt.gamma * h * U_k[i] <= 0.0) active[static_cast<std::size_t>(k++)] = i;
    report.active = k;
    P.setZero();
    P_t.setZero();
    v_next = v_free;
    int kf = 0;
    if (frictional)
      for (int a = 0; a < k; ++a)
        if (mu[active[static_cast<std::size_t>(a)]] > 0.0) active_f[static_cast<std::size_t>(kf++)] = active[static_cast<std::size_t>(a)];
    if (kf > 0) {
      if (!solve_with_friction(s, k, kf, report)) return false;
    } else if (k > 0) {
      bool coupled = false;
      for (int a = 0; a < k; ++a) {
        const int i = active[static_cast<std::size_t>(a)];
        // The law's coefficient: e_i for an approaching contact; for one that is active while it
        // separates (penetrated, moving out), 1 under the dissipative law (see the header).
        const double e = U_k[i] > 0.0 && opt.law == MoreauJeanLaw::dissipative ? 1.0 : restitution[i];
        b_act[a] = w_dot(i, v_free) + e * U_k[i];
        for (int bb = 0; bb < k; ++bb) {
          const int j = active[static_cast<std::size_t>(bb)];
          D_act(a, bb) = delassus(i, j);
          if (a != bb && std::abs(delassus(i, j)) > 1e-14 * std::max(delassus(i, i), delassus(j, j))) coupled = true;
        }
      }
      if (!coupled) {
        // Uncoupled contacts: each its own scalar LCP, P_i = max(0, -b_i / D_ii).
        for (int a = 0; a < k; ++a) z_act[a] = std::max(0.0, -b_act[a] / D_act(a, a));
        if (!z_act.head(k).allFinite()) return fail(s, k, "the contact impulses are not finite", report);
      } else {
        for (int a = 0; a < k; ++a) basis[static_cast<std::size_t>(a)] = s.impulse[active[static_cast<std::size_t>(a)]] > 0.0;
        const LcpReport r = lcp.solve(D_act.data(), D_act.outerStride(), k, b_act.data(), z_act.data(), w_act.data(), basis.data());
        report.pivots = r.pivots;
        report.residual = r.residual;
        if (r.status != LcpStatus::solved)
          return fail(s, k,
                      fmt::format("the contact problem (LCP of {} contacts) was not solved: {}, residual {:.3g}, {} pivots{}", k,
                                  to_string(r.status), r.residual, r.pivots,
                                  r.status == LcpStatus::singular
                                      ? fmt::format(" (contact {} depends on the others: their gradients, the columns of W, are dependent)",
                                                    sys.contact_name(active[static_cast<std::size_t>(std::max(0, r.failed_index))]))
                                      : ""),
                      report);
      }
      for (int a = 0; a < k; ++a) {
        const int i = active[static_cast<std::size_t>(a)];
        P[i] = z_act[a];
        if (z_act[a] != 0.0) add_minv_w(i, z_act[a], v_next);
      }
    }
    q_next = s.q + h * ((1.0 - theta) * s.v + theta * v_next);
    if (!q_next.allFinite() || !v_next.allFinite()) return fail(s, k, "the state is not finite", report, Termination::non_finite_state);

    // Phases: in contact when P > 0 and the contact velocity stays at 0; a rebound otherwise.
    for (int i = 0; i < c; ++i) {
      new_phases[static_cast<std::size_t>(i)] = ContactPhase::free;
      rebound[static_cast<std::size_t>(i)] = 0;
    }
    const double velocity_scale = std::max(s.v.cwiseAbs().maxCoeff(), v_next.cwiseAbs().maxCoeff());
    for (int a = 0; a < k; ++a) {
      const int i = active[static_cast<std::size_t>(a)];
      if (!(P[i] > 0.0)) continue;
      const double U = w_dot(i, v_next);
      // Rounding in U is relative to the velocities it is made of, not to U itself (a contact of
      // a body moving with its neighbour has U = 0 from two large velocities).
      const double scale = std::max({std::abs(U_k[i]), std::abs(b_act[a]), w_norm[static_cast<std::size_t>(i)] * velocity_scale});
      // A rebound slower than a thousandth of what one step of the forces gives the contact
      // (h a_n = |w_i^T (v_free - v_k)|) flies for less than a step: the scheme cannot resolve it,
      // and counting it would let a resting contact bounce geometrically for ever (measured: the
      // ball at h = 1e-2 still "bouncing" at 1e-10 m/s after 12 s). It is rest.
      const double per_step = std::abs(w_dot(i, v_free) - U_k[i]);
      const double tolerance = std::max(1e-9 * scale, 1e-3 * per_step);
      if (U > tolerance) {
        rebound[static_cast<std::size_t>(i)] = 1;
      } else if (U >= -tolerance) {
        new_phases[static_cast<std::size_t>(i)] = ContactPhase::contact;
        // A contact along one coordinate at rest is at rest exactly: U = w_ij v_j = 0 means
        // v_j = 0 (the complementarity holds to rounding, which leaves |v_j| ~ 1e-17 oscillating).
        // (Not under MoreauJeanLaw::newton, which reproduces Siconos' steps as they are.)
        // The position follows the velocity it was updated with: q_j = q_k,j + h (1 - theta) v_k,j
        // (else the rounding of the unsnapped v leaves a gap of +1e-24 that deactivates the
        // contact at the next step and lets it fall through: measured on the oscillator held on
        // its stop at h = 2e-4).
        if (const int j = single_coordinate[static_cast<std::size_t>(i)]; j >= 0 && opt.law == MoreauJeanLaw::dissipative) {
          v_next[j] = 0.0;
          q_next[j] = s.q[j] + h * (1.0 - theta) * s.v[j];
        }
        // With friction, held is sticking (U_T = 0 to rounding) or sliding; a sticking contact
        // along one coordinate is at rest there exactly, as above.
        if (frictional && mu[i] > 0.0) {
          const double U_t = sys.Wt.col(i).dot(v_next);
          const double tangential_scale = std::max(std::abs(U_t_free[i]), wt_norm[static_cast<std::size_t>(i)] * velocity_scale);
          if (std::abs(U_t) > 1e-9 * tangential_scale) {
            new_phases[static_cast<std::size_t>(i)] = ContactPhase::slip;
          } else if (const int j = single_tangent[static_cast<std::size_t>(i)]; j >= 0 && opt.law == MoreauJeanLaw::dissipative) {
            v_next[j] = 0.0;
            q_next[j] = s.q[j] + h * (1.0 - theta) * s.v[j];
          }
        }
      }  // U < 0: a separating contact turned back into the obstacle (the dissipative law): free
    }
    if (lagrangian) {
      lagrangian->gaps(q_next, gap_work);  // the gaps themselves, not their linearisation
      if (summary) summary->min_gap = std::min(summary->min_gap, gap_work.minCoeff());
    } else {
      for (int i = 0; i < c; ++i) {
        const double g = w_dot(i, q_next) + sys.g0[i];
        if (summary && g < summary->min_gap) summary->min_gap = g;
      }
    }

    // Advance and record.
    bool first_event = true;
    for (int i = 0; i < c; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      const bool changed = new_phases[ui] != s.phases[ui];
      if (!rebound[ui] && !changed) continue;
      const ContactPhase previous = s.phases[ui];
      s.phases[ui] = new_phases[ui];
      if (arc) record_event(s, i, t_next, first_event, rebound[ui] != 0, changed, previous);
      ++s.jump_index;
      ++report.jumps;
      if (summary) (rebound[ui] ? summary->impacts : summary->phase_changes) += 1;
      first_event = false;
    }
    s.t = t_next;
    s.q = q_next;
    s.v = v_next;
    s.impulse = P;
    s.tangential_impulse = P_t;
    return true;
  }

  // The step's contact problem with friction on kf of its k active contacts (active_f): the LCP
  //   w_N  = D_NN P_N + D_NT (b+ - b-) + b_N          >= 0  ⊥  P_N >= 0
  //   w_+  = D_TN P_N + D_TT (b+ - b-) + U_T + l      >= 0  ⊥  b+  >= 0
  //   w_-  = -D_TN P_N - D_TT (b+ - b-) - U_T + l     >= 0  ⊥  b-  >= 0
  //   w_l  = mu P_N - b+ - b-                          >= 0  ⊥  l   >= 0
  // (U_T the free sliding velocity; l is the sliding speed |U_T,k+1| and P_T = b+ - b-), so
  // |P_T| <= mu P_N, and P_T = -mu P_N sign(U_T,k+1) when sliding: Coulomb's law at the velocity
  // level (exact for planar contacts). Then v_next = v_free + Mhat^{-1} (W P_N + Wt P_T).
  bool solve_with_friction(const MoreauJeanState& s, int k, int kf, MoreauJeanStepReport& report) {
    const int N = k + 3 * kf;
    const int bp = k, bm = k + kf, sl = k + 2 * kf;  // first rows of b+, b-, l
    M_f.topLeftCorner(N, N).setZero();
    for (int a = 0; a < k; ++a) {
      const int i = active[static_cast<std::size_t>(a)];
      const double e = U_k[i] > 0.0 && opt.law == MoreauJeanLaw::dissipative ? 1.0 : restitution[i];
      b_act[a] = w_dot(i, v_free) + e * U_k[i];
      q_f[a] = b_act[a];
      for (int bb = 0; bb < k; ++bb) M_f(a, bb) = delassus(i, active[static_cast<std::size_t>(bb)]);
      for (int f = 0; f < kf; ++f) {
        const double d = d_nt(i, active_f[static_cast<std::size_t>(f)]);
        M_f(a, bp + f) = d;
        M_f(a, bm + f) = -d;
      }
      basis_f[static_cast<std::size_t>(a)] = s.impulse[i] > 0.0;
    }
    for (int f = 0; f < kf; ++f) {
      const int i = active_f[static_cast<std::size_t>(f)];
      U_t_free[i] = sys.Wt.col(i).dot(v_free);
      for (int a = 0; a < k; ++a) {
        const double d = d_nt(active[static_cast<std::size_t>(a)], i);  // t_i^T Mhat^{-1} w_a
        M_f(bp + f, a) = d;
        M_f(bm + f, a) = -d;
      }
      for (int g = 0; g < kf; ++g) {
        const double d = d_tt(i, active_f[static_cast<std::size_t>(g)]);
        M_f(bp + f, bp + g) = d;
        M_f(bp + f, bm + g) = -d;
        M_f(bm + f, bp + g) = -d;
        M_f(bm + f, bm + g) = d;
      }
      M_f(bp + f, sl + f) = 1.0;
      M_f(bm + f, sl + f) = 1.0;
      for (int a = 0; a < k; ++a)
        if (active[static_cast<std::size_t>(a)] == i) M_f(sl + f, a) = mu[i];
      M_f(sl + f, bp + f) = -1.0;
      M_f(sl + f, bm + f) = -1.0;
      q_f[bp + f] = U_t_free[i];
      q_f[bm + f] = -U_t_free[i];
      q_f[sl + f] = 0.0;
      const double previous = s.tangential_impulse[i];
      basis_f[static_cast<std::size_t>(bp + f)] = previous > 0.0;
      basis_f[static_cast<std::size_t>(bm + f)] = previous < 0.0;
      basis_f[static_cast<std::size_t>(sl + f)] = s.phases[static_cast<std::size_t>(i)] == ContactPhase::slip;
    }
    const LcpReport r = lemke.solve(M_f.data(), M_f.outerStride(), N, q_f.data(), z_f.data(), w_f.data(), basis_f.data());
    report.pivots = r.pivots;
    report.residual = r.residual;
    if (r.status != LcpStatus::solved)
      return fail(s, k, fmt::format("the contact problem with friction (LCP of {} unknowns for {} contacts, {} with friction) was not solved: "
                                    "{}, residual {:.3g}, {} pivots",
                                    N, k, kf, to_string(r.status), r.residual, r.pivots),
                  report);
    for (int a = 0; a < k; ++a) {
      const int i = active[static_cast<std::size_t>(a)];
      P[i] = z_f[a];
      if (z_f[a] != 0.0) add_minv_w(i, z_f[a], v_next);
    }
    for (int f = 0; f < kf; ++f) {
      const int i = active_f[static_cast<std::size_t>(f)];
      P_t[i] = z_f[bp + f] - z_f[bm + f];
      if (P_t[i] != 0.0) v_next.noalias() += minv_wt.col(i) * P_t[i];
    }
    return true;
  }

  bool fail(const MoreauJeanState& s, int k, const std::string& why, MoreauJeanStepReport& report,
            Termination termination = Termination::solver_failure) {
    std::string contacts;
    for (int a = 0; a < k; ++a) contacts += (a ? ", " : "") + sys.contact_name(active[static_cast<std::size_t>(a)]);
    failure = fmt::format("step from t = {} (step {}): {}; active contacts: {}", s.t, summary ? summary->steps + 1 : 0, why,
                          contacts.empty() ? "none" : contacts);
    report.ok = false;
    if (summary) summary->termination = termination;
    return false;
  }

  // The event of contact i in the step ending at t_next; s.phases already holds its new phase,
  // s.jump_index the count before it.
  void record_event(const MoreauJeanState& s, int i, double t_next, bool first, bool is_impact, bool changed, ContactPhase previous_phase) {
    const auto ui = static_cast<std::size_t>(i);
    x_plus << q_next, v_next;
    if (first) x_minus << q_next, s.v;
    else x_minus = x_plus;
    const ModeId from = mode;
    const ModeId to = changed ? mode_of(s.phases) : mode;
    const std::size_t label = is_impact ? label_impact[ui]
                                        : label_transition[9 * ui + 3 * static_cast<std::size_t>(previous_phase) +
                                                           static_cast<std::size_t>(s.phases[ui])];
    const std::size_t last = arc->size();
    if (last == 0 || arc->time(last - 1) != t_next || arc->jump_index(last - 1) != s.jump_index)
      arc->add_sample(t_next, s.jump_index, from, x_minus);
    arc->add_event(t_next, s.jump_index, from, to, label, x_minus, x_plus);
    arc->add_sample(t_next, s.jump_index + 1, to, x_plus);
    mode = to;
  }

  ModeId mode_of(const std::vector<ContactPhase>& phases) {
    append_contact_phase_name(sys, phases, mode_name);
    if (const auto it = modes.find(mode_name); it != modes.end()) return it->second;
    const ModeId id = arc->add_mode(mode_name);
    modes.emplace(mode_name, id);
    return id;
  }

  void start_recording(HybridArc& a, const MoreauJeanState& s) {
    if (a.empty() && a.events().empty() && a.state_dim() != 2 * n) a.reset({}, 2 * n);
    if (a.state_dim() != 2 * n)
      throw ArgumentError(fmt::format("MoreauJeanStepper::advance_to: the arc holds states of dimension {}, the system has {}",
                                      a.state_dim(), 2 * n));
    arc = &a;
    label_impact.resize(static_cast<std::size_t>(c));
    label_close.resize(static_cast<std::size_t>(c));
    label_open.resize(static_cast<std::size_t>(c));
    label_transition.assign(static_cast<std::size_t>(9 * c), 0);
    for (int i = 0; i < c; ++i) {
      label_impact[static_cast<std::size_t>(i)] = a.add_label(contact_event_label(sys, i, ContactEvent::impact));
      label_close[static_cast<std::size_t>(i)] = a.add_label(contact_event_label(sys, i, ContactEvent::closes));
      label_open[static_cast<std::size_t>(i)] = a.add_label(contact_event_label(sys, i, ContactEvent::opens));
      // Every phase change's label; those with "slip" only for contacts with friction.
      const int phases = frictional && mu[i] > 0.0 ? 3 : 2;
      for (int from = 0; from < phases; ++from)
        for (int to = 0; to < phases; ++to)
          if (from != to)
            label_transition[static_cast<std::size_t>(9 * i + 3 * from + to)] =
                a.add_label(contact_transition_label(sys, i, static_cast<ContactPhase>(from), static_cast<ContactPhase>(to)));
    }
    modes.clear();
    mode = mode_of(s.phases);
    since_sample = 0;
    if (a.empty() || a.time(a.size() - 1) != s.t) a.add_sample(s.t, s.jump_index, mode, s.x());
  }

  void sample(const MoreauJeanState& s, bool last) {
    ++since_sample;
    if (!last && !(opt.record_every > 0 && since_sample >= opt.record_every)) return;
    since_sample = 0;
    const std::size_t size = arc->size();
    if (size > 0 && arc->time(size - 1) == s.t && arc->jump_index(size - 1) == s.jump_index) return;
    x_plus << s.q, s.v;
    arc->add_sample(s.t, s.jump_index, mode, x_plus);
  }
};

MoreauJeanStepper::MoreauJeanStepper(const LinearMechanicalSystem& system, const MoreauJeanOptions& options) {
  system.validate();
  if (const std::string problems = options.validate(); !problems.empty()) throw ArgumentError(problems);
  impl_ = std::make_unique<Impl>(system, options);
}
MoreauJeanStepper::~MoreauJeanStepper() = default;
namespace {

// The linear skeleton a Lagrangian system's steps re-form: its sizes, restitution and names; M = I
// and W = 0 until the first step evaluates them.
LinearMechanicalSystem skeleton_of(const LagrangianSystem& l) {
  LinearMechanicalSystem s;
  s.M = Matrix::Identity(l.dofs, l.dofs);
  s.f0 = Vector::Zero(l.dofs);
  s.W = Matrix::Zero(l.dofs, l.contacts);
  s.g0 = Vector::Zero(l.contacts);
  s.restitution = l.restitution;
  s.contact_names = l.contact_names;
  if (l.friction.size() && (l.friction.array() > 0.0).any()) {
    s.friction = l.friction;
    s.Wt = Matrix::Zero(l.dofs, l.contacts);
  }
  return s;
}

}  // namespace

MoreauJeanStepper::MoreauJeanStepper(const LagrangianSystem& system, const MoreauJeanOptions& options) {
  system.validate();
  if (const std::string problems = options.validate(); !problems.empty()) throw ArgumentError(problems);
  impl_ = std::make_unique<Impl>(skeleton_of(system), options);
  Impl& im = *impl_;
  im.lagrangian = system;
  im.has_f0 = true;
  im.f_work.setZero(system.dofs);
  im.q_theta.setZero(system.dofs);
  im.v_theta.setZero(system.dofs);
  im.gap_work.setZero(system.contacts);
  for (auto& nz : im.w_nonzeros) nz.reserve(static_cast<std::size_t>(system.dofs));
  for (auto& nz : im.minv_w_nonzeros) nz.reserve(static_cast<std::size_t>(system.dofs));
}

bool MoreauJeanStepper::is_lagrangian() const { return impl_->lagrangian.has_value(); }

MoreauJeanStepper::MoreauJeanStepper(MoreauJeanStepper&&) noexcept = default;
MoreauJeanStepper& MoreauJeanStepper::operator=(MoreauJeanStepper&&) noexcept = default;

const std::string& MoreauJeanStepper::last_failure() const { return impl_->failure; }
const LinearMechanicalSystem& MoreauJeanStepper::system() const { return impl_->sys; }
const MoreauJeanOptions& MoreauJeanStepper::options() const { return impl_->opt; }

namespace {

void check_state(const MoreauJeanStepper& stepper, const MoreauJeanState& s, const char* caller) {
  const LinearMechanicalSystem& sys = stepper.system();
  if (s.q.size() != sys.dofs() || s.v.size() != sys.dofs() || s.impulse.size() != sys.contacts() ||
      s.tangential_impulse.size() != sys.contacts() ||
      static_cast<int>(s.phases.size()) != sys.contacts())
    throw ArgumentError(fmt::format("{}: the state is not of this system ({} dofs, {} contacts): make it with make_moreau_jean_state",
                                    caller, sys.dofs(), sys.contacts()));
  detail::refuse_step_over_input(stepper.options().h, s.input_time_scale, caller);
}

}  // namespace

MoreauJeanStepReport MoreauJeanStepper::step(MoreauJeanState& state) {
  check_state(*this, state, "MoreauJeanStepper::step");
  MoreauJeanStepReport report;
  impl_->arc = nullptr;
  impl_->summary = nullptr;
  impl_->step(state, impl_->opt.h, state.t + impl_->opt.h, report);
  return report;
}

MoreauJeanSummary MoreauJeanStepper::advance_to(double t_end, MoreauJeanState& state, HybridArc& arc) {
  check_state(*this, state, "MoreauJeanStepper::advance_to");
  if (!std::isfinite(t_end) || t_end < state.t)
    throw ArgumentError(fmt::format("MoreauJeanStepper::advance_to: t_end = {} must be finite and >= the state's t = {}", t_end, state.t));
  Impl& im = *impl_;
  const double h = im.opt.h;
  const detail::StepSchedule schedule(state.t, t_end, h, im.opt.max_steps, "MoreauJeanStepper::advance_to");
  MoreauJeanSummary summary;
  summary.h_used = h;
  summary.theta_used = im.opt.theta;
  summary.gamma_used = im.opt.gamma;
  summary.law_used = im.opt.law;
  summary.termination = Termination::reached_end_time;
  summary.message = "reached t_end";
  if (im.lagrangian) {
    im.lagrangian->gaps(state.q, im.gap_work);
    summary.min_gap = im.gap_work.minCoeff();
  } else {
    summary.min_gap = (im.sys.W.transpose() * state.q + im.sys.g0).minCoeff();
  }
  im.summary = &summary;
  im.start_recording(arc, state);
  if (im.opt.record_every > 0) {
    const auto kept = static_cast<std::size_t>(schedule.count() / im.opt.record_every) + 4;
    arc.reserve(arc.size() + kept, arc.events().size() + 16);
  }
  const auto start = std::chrono::steady_clock::now();
  detail::ProgressThrottle progress(im.opt.progress_interval_s);
  for (long k = 1; k <= schedule.count(); ++k) {
    const bool last = k == schedule.count();
    const double t_next = schedule.time(k);
    const double step = last ? schedule.last_step() : h;  // the last step lands on t_end
    MoreauJeanStepReport report;
    if (!im.step(state, step, t_next, report)) {
      summary.message = im.failure;
      break;
    }
    state.t = t_next;
    ++summary.steps;
    if (report.active > 0) ++summary.contact_steps;
    summary.lcp_pivots += report.pivots;
    summary.max_lcp_residual = std::max(summary.max_lcp_residual, report.residual);
    im.sample(state, last);
    if (im.opt.progress) progress.step(summary.steps, [&] { im.opt.progress(state.t, state.jump_index, summary.steps); });
  }
  summary.t_final = state.t;
  summary.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  im.summary = nullptr;
  im.arc = nullptr;
  return summary;
}

MoreauJeanSummary simulate_moreau_jean(const LagrangianSystem& system, MoreauJeanState& state, const MoreauJeanOptions& options,
                                       HybridArc& arc) {
  MoreauJeanStepper stepper(system, options);
  return stepper.advance_to(options.t_end, state, arc);
}

MoreauJeanState make_moreau_jean_state(const LagrangianSystem& system, const Vector& q0, const Vector& v0, double t0) {
  system.check_at(t0, q0, v0);
  if (!q0.allFinite() || !v0.allFinite() || !std::isfinite(t0)) throw ArgumentError("make_moreau_jean_state: t0, q0 and v0 must be finite");
  Vector g(system.contacts);
  system.gaps(q0, g);
  for (int i = 0; i < system.contacts; ++i)
    if (g[i] < -1e-9)
      throw ArgumentError(fmt::format("make_moreau_jean_state: the initial state penetrates contact {} (gap {:.6g} < 0)",
                                      system.contact_name(i), g[i]));
  return free_state(t0, q0, v0, system.contacts);
}

MoreauJeanSummary simulate_moreau_jean(const LinearMechanicalSystem& system, MoreauJeanState& state, const MoreauJeanOptions& options,
                                       HybridArc& arc) {
  MoreauJeanStepper stepper(system, options);
  return stepper.advance_to(options.t_end, state, arc);
}

}  // namespace hysim
