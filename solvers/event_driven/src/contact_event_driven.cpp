#include "hysim/solvers/contact_event_driven.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <Eigen/LU>
#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <string>
#include <unordered_map>
#include <utility>

#include "cvode_integrator.hpp"
#include "hysim/core/errors.hpp"

namespace hysim {
namespace {

// One contact: its map, its set-valued points and the ends of the set values there.
struct Contact {
  std::shared_ptr<const ScalarSetValuedMap> map;
  std::vector<double> points, lo, hi;
  std::vector<std::pair<int, double>> h_row;  // non-zeros of row i of H: v_i = sum h x_j (+ (D u)_i)
  std::vector<std::pair<int, double>> g_col;  // non-zeros of column i of G
  int region_count = 1;
};

constexpr double kTimeEps = 4.0 * std::numeric_limits<double>::epsilon();

bool is_stuck(int region) { return region % 2 == 1; }

}  // namespace

struct ContactEventDriven::Impl final : detail::CvodeProblem {
  LureSystem system;
  DiagonalMap rho;
  EventDrivenOptions options;
  int n = 0, m = 0, l = 0;
  Matrix A, B, G, D;  // D: l x m (zero if the system has none)
  bool has_D = false;
  Eigen::SparseMatrix<double> A_sparse;  // used for A x when A is mostly zeros (chains)
  bool use_sparse_A = false;
  Matrix HG;
  bool hg_diagonal = false;
  std::vector<Contact> contacts;
  int max_regions = 1;

  // The run's discrete state.
  std::vector<int> regions, stuck;  // stuck: indices of the stuck contacts, ascending
  const Eigen::PartialPivLU<Matrix>* factor = nullptr;  // of H_S G_S (general H G only)
  const InputSignal* input = nullptr;
  std::exception_ptr callback_error;

  // Work space, sized once.
  Vector u, v, lambda, w, rs, ls, x, x_minus, x_plus, x_out;
  Matrix Z, Z2;  // rows k: H_i J of stuck contact i = stuck[k], then (H_S G_S)^{-1} of them
  std::vector<int> directions;

  // Caches: filled on first visits only.
  std::string mode_key, stuck_key;
  std::unordered_map<std::string, std::unique_ptr<Eigen::PartialPivLU<Matrix>>> factors;
  std::unordered_map<std::string, std::size_t> mode_index;
  std::vector<std::string> mode_names;
  std::vector<long> arc_modes;  // solver mode -> ModeId in the current arc, -1 not yet
  std::vector<long> label_of;   // (i, from, to) -> solver label, -1 not yet
  std::vector<std::string> label_names;
  std::vector<long> arc_labels;  // solver label -> label in the current arc, -1 not yet
  std::vector<double> zeno_times;
  ContactRunStats stats;
  std::unique_ptr<detail::CvodeIntegrator> cvode;

  // Points `input` at a caller's signal for one call; never left dangling, exceptions included.
  struct InputScope {
    Impl& d;
    InputScope(Impl& impl, const InputSignal* signal) : d(impl) { d.input = signal; }
    ~InputScope() { d.input = nullptr; }
    InputScope(const InputScope&) = delete;
    InputScope& operator=(const InputScope&) = delete;
  };

  // ---- model ---------------------------------------------------------------------------------

  // lambda_i on slipping contact i's branch, continued by the set value's end beyond the branch.
  double branch_value(int i, double vi) const {
    const Contact& c = contacts[static_cast<std::size_t>(i)];
    const int b = regions[static_cast<std::size_t>(i)] / 2;  // branch b lies between points b - 1 and b
    if (b > 0 && vi <= c.points[static_cast<std::size_t>(b - 1)]) return c.hi[static_cast<std::size_t>(b - 1)];
    if (b < static_cast<int>(c.points.size()) && vi >= c.points[static_cast<std::size_t>(b)])
      return c.lo[static_cast<std::size_t>(b)];
    return c.map->value(vi).lower;
  }
  double branch_slope(int i, double vi) const {
    const Contact& c = contacts[static_cast<std::size_t>(i)];
    const int b = regions[static_cast<std::size_t>(i)] / 2;
    if (b > 0 && vi <= c.points[static_cast<std::size_t>(b - 1)]) return 0.0;
    if (b < static_cast<int>(c.points.size()) && vi >= c.points[static_cast<std::size_t>(b)]) return 0.0;
    return c.map->branch_slope(vi);
  }
  double point_of(int i, int region) const {
    return contacts[static_cast<std::size_t>(i)].points[static_cast<std::size_t>((region - 1) / 2)];
  }

  void eval_input(double t) {
    if (m == 0) return;
    if (input && *input) {
      (*input)(t, u);
      if (!u.allFinite())
        throw ArgumentError(fmt::format("contact event-driven run: the input u(t) is not finite at t = {}", t));
    } else {
      u.setZero();
    }
  }

  double velocity(int i, ConstVectorRef xs) const {
    double vi = 0.0;
    for (auto [j, h] : contacts[static_cast<std::size_t>(i)].h_row) vi += h * xs[j];
    if (has_D) vi += D.row(i).dot(u);
    return vi;
  }

  // v, lambda and w = xdot at (t, xs) in the current region vector.
  void evaluate(double t, ConstVectorRef xs) {
    eval_input(t);
    if (use_sparse_A)
      w.noalias() = A_sparse * xs;
    else
      w.noalias() = A * xs;
    if (m > 0) w.noalias() += B * u;
    for (int i = 0; i < l; ++i) {
      v[i] = velocity(i, xs);
      if (is_stuck(regions[static_cast<std::size_t>(i)])) continue;
      lambda[i] = branch_value(i, v[i]);
      for (auto [r, g] : contacts[static_cast<std::size_t>(i)].g_col) w[r] -= g * lambda[i];
    }
    const int k = static_cast<int>(stuck.size());
    if (k == 0) return;
    for (int a = 0; a < k; ++a) {
      double value = 0.0;
      for (auto [j, h] : contacts[static_cast<std::size_t>(stuck[static_cast<std::size_t>(a)])].h_row) value += h * w[j];
      rs[a] = value;
    }
    if (hg_diagonal) {
      for (int a = 0; a < k; ++a) ls[a] = rs[a] / HG(stuck[static_cast<std::size_t>(a)], stuck[static_cast<std::size_t>(a)]);
    } else {
      ls.head(k) = factor->solve(rs.head(k));
    }
    for (int a = 0; a < k; ++a) {
      const int i = stuck[static_cast<std::size_t>(a)];
      lambda[i] = ls[a];
      for (auto [r, g] : contacts[static_cast<std::size_t>(i)].g_col) w[r] -= g * ls[a];
    }
  }

  // ---- CVODE callbacks (no exception may cross CVODE's C frames) ------------------------------

  int rhs(double t, ConstVectorRef xs, VectorRef xdot) override {
    try {
      evaluate(t, xs);
      xdot = w;
      return 0;
    } catch (...) {
      callback_error = std::current_exception();
      return -1;
    }
  }

  int roots(double t, ConstVectorRef xs, Eigen::Ref<Eigen::VectorXd> g) override {
    try {
      evaluate(t, xs);
      for (int i = 0; i < l; ++i) {
        const Contact& c = contacts[static_cast<std::size_t>(i)];
        const int r = regions[static_cast<std::size_t>(i)];
        if (is_stuck(r)) {
          const auto p = static_cast<std::size_t>((r - 1) / 2);
          g[2 * i] = lambda[i] - c.lo[p];
          g[2 * i + 1] = lambda[i] - c.hi[p];
        } else {
          const int b = r / 2;
          g[2 * i] = b > 0 ? v[i] - c.points[static_cast<std::size_t>(b - 1)] : 1.0;
          g[2 * i + 1] = b < static_cast<int>(c.points.size()) ? v[i] - c.points[static_cast<std::size_t>(b)] : 1.0;
        }
      }
      return 0;
    } catch (...) {
      callback_error = std::current_exception();
      return -1;
    }
  }

  // J = P_S (A - sum_F rho_i'(v_i) G_i H_i), P_S = I - G_S (H_S G_S)^{-1} H_S.
  int jacobian(double t, ConstVectorRef xs, MatrixRef J) override {
    try {
      eval_input(t);
      J = A;
      for (int i = 0; i < l; ++i) {
        if (is_stuck(regions[static_cast<std::size_t>(i)])) continue;
        const double slope = branch_slope(i, velocity(i, xs));
        if (slope == 0.0) continue;
        const Contact& c = contacts[static_cast<std::size_t>(i)];
        for (auto [j, h] : c.h_row)
          for (auto [r, g] : c.g_col) J(r, j) -= slope * g * h;
      }
      const int k = static_cast<int>(stuck.size());
      if (k == 0) return 0;
      for (int a = 0; a < k; ++a) {
        Z.row(a).setZero();
        for (auto [j, h] : contacts[static_cast<std::size_t>(stuck[static_cast<std::size_t>(a)])].h_row) Z.row(a) += h * J.row(j);
      }
      if (hg_diagonal) {
        for (int a = 0; a < k; ++a) Z.row(a) /= HG(stuck[static_cast<std::size_t>(a)], stuck[static_cast<std::size_t>(a)]);
      } else {
        Z2.topRows(k) = factor->solve(Z.topRows(k));
        Z.topRows(k) = Z2.topRows(k);
      }
      for (int a = 0; a < k; ++a)
        for (auto [r, g] : contacts[static_cast<std::size_t>(stuck[static_cast<std::size_t>(a)])].g_col) J.row(r) -= g * Z.row(a);
      return 0;
    } catch (...) {
      callback_error = std::current_exception();
      return -1;
    }
  }

  // ---- region vectors ----------------------------------------------------------------------------

  // Rebuilds the stuck list and (general H G) finds or makes the factor of H_S G_S.
  void refresh_stuck() {
    stuck.clear();
    for (int i = 0; i < l; ++i)
      if (is_stuck(regions[static_cast<std::size_t>(i)])) stuck.push_back(i);
    if (hg_diagonal || stuck.empty()) return;
    for (int i = 0; i < l; ++i) stuck_key[static_cast<std::size_t>(i)] = is_stuck(regions[static_cast<std::size_t>(i)]) ? '1' : '0';
    auto it = factors.find(stuck_key);
    if (it == factors.end()) {
      const auto k = static_cast<Eigen::Index>(stuck.size());
      Matrix M(k, k);
      for (Eigen::Index a = 0; a < k; ++a)
        for (Eigen::Index b = 0; b < k; ++b) M(a, b) = HG(stuck[static_cast<std::size_t>(a)], stuck[static_cast<std::size_t>(b)]);
      auto lu = std::make_unique<Eigen::PartialPivLU<Matrix>>(M);
      if (!(lu->rcond() > 1e-12))
        throw ModelError(fmt::format("contact event-driven run: H_S G_S is singular (reciprocal condition {:.3g}) for the stuck "
                                     "contacts {{{}}}: their multipliers are not determined by H_S xdot = 0",
                                     lu->rcond(), fmt::join(stuck, ", ")));
      ++stats.stuck_set_factorizations;
      it = factors.emplace(stuck_key, std::move(lu)).first;
    }
    factor = it->second.get();
  }

  std::size_t mode_of_regions() {
    for (int i = 0; i < l; ++i) mode_key[static_cast<std::size_t>(i)] = static_cast<char>(regions[static_cast<std::size_t>(i)] + 1);
    auto it = mode_index.find(mode_key);
    if (it != mode_index.end()) return it->second;
    mode_names.push_back(rho.phase_name(regions));
    arc_modes.push_back(-1);
    ++stats.region_vectors_visited;
    return mode_index.emplace(mode_key, mode_names.size() - 1).first->second;
  }

  ModeId arc_mode(HybridArc& arc, std::size_t q) {
    if (arc_modes[q] < 0) arc_modes[q] = static_cast<long>(arc.add_mode(mode_names[q]));
    return static_cast<ModeId>(arc_modes[q]);
  }

  std::size_t arc_label(HybridArc& arc, int i, int from, int to) {
    const auto slot = (static_cast<std::size_t>(i) * static_cast<std::size_t>(max_regions) + static_cast<std::size_t>(from)) *
                          static_cast<std::size_t>(max_regions) +
                      static_cast<std::size_t>(to);
    if (label_of[slot] < 0) {
      const ScalarSetValuedMap& c = *contacts[static_cast<std::size_t>(i)].map;
      const std::string change = c.region_name(from) + "->" + c.region_name(to);
      label_names.push_back(l == 1 ? change : fmt::format("c{}:{}", i, change));
      arc_labels.push_back(-1);
      label_of[slot] = static_cast<long>(label_names.size() - 1);
    }
    const auto label = static_cast<std::size_t>(label_of[slot]);
    if (arc_labels[label] < 0) arc_labels[label] = static_cast<long>(arc.add_label(label_names[label]));
    return static_cast<std::size_t>(arc_labels[label]);
  }

  // ---- a run ---------------------------------------------------------------------------------

  struct Run {
    HybridArc& arc;
    double t = 0.0;
    int j = 0;
    std::size_t mode = 0;
    long jumps = 0;
  };

  // Contact i goes to region `to`; x_minus -> x (the state after) is logged as one event.
  void change_region(Run& run, int i, int to, ConstVectorRef xm, ConstVectorRef xp) {
    const int from = regions[static_cast<std::size_t>(i)];
    regions[static_cast<std::size_t>(i)] = to;
    refresh_stuck();
    const std::size_t q_to = mode_of_regions();
    const ModeId a_from = arc_mode(run.arc, run.mode), a_to = arc_mode(run.arc, q_to);
    const std::size_t label = arc_label(run.arc, i, from, to);
    run.arc.add_sample(run.t, run.j, a_from, xm);
    run.arc.add_event(run.t, run.j, a_from, a_to, label, xm, xp);
    ++run.j;
    ++run.jumps;
    run.mode = q_to;
    run.arc.add_sample(run.t, run.j, a_to, xp);
  }

  // Releases stuck contacts whose multiplier lies outside their set value, one at a time, until
  // none does. False if that does not settle (then the run stops as zeno).
  bool settle(Run* run, double t) {
    for (int round = 0; round < 2 * l + 2; ++round) {
      evaluate(t, x);
      int culprit = -1, to = 0;
      for (int i : stuck) {
        const Contact& c = contacts[static_cast<std::size_t>(i)];
        const auto p = static_cast<std::size_t>((regions[static_cast<std::size_t>(i)] - 1) / 2);
        if (lambda[i] > c.hi[p]) to = regions[static_cast<std::size_t>(i)] + 1;
        else if (lambda[i] < c.lo[p]) to = regions[static_cast<std::size_t>(i)] - 1;
        else continue;
        culprit = i;
        break;
      }
      if (culprit < 0) return true;
      if (run) {
        change_region(*run, culprit, to, x, x);
      } else {
        regions[static_cast<std::size_t>(culprit)] = to;
        refresh_stuck();
      }
    }
    return false;
  }

  // The contacts whose roots CVODE reports at (t, x) change region, in index order.
  void handle_roots(Run& run, const std::vector<int>& flags) {
    for (int i = 0; i < l; ++i) {
      const bool low = flags[static_cast<std::size_t>(2 * i)] != 0, high = flags[static_cast<std::size_t>(2 * i + 1)] != 0;
      if (!low && !high) continue;
      const Contact& c = contacts[static_cast<std::size_t>(i)];
      const int r = regions[static_cast<std::size_t>(i)];
      evaluate(run.t, x);
      if (is_stuck(r)) {
        const auto p = static_cast<std::size_t>((r - 1) / 2);
        // An earlier contact's change at this instant may have brought lambda_i back inside.
        if (high && lambda[i] >= c.hi[p]) change_region(run, i, r + 1, x, x);
        else if (low && lambda[i] <= c.lo[p]) change_region(run, i, r - 1, x, x);
        continue;
      }
      const int q = low ? r - 1 : r + 1;  // the point reached
      const bool from_above = low;
      const double s = point_of(i, q);
      const auto p = static_cast<std::size_t>((q - 1) / 2);
      x_minus = x;
      x_plus = x;
      for (auto [row, g] : c.g_col) x_plus[row] -= g * ((v[i] - s) / HG(i, i));
      regions[static_cast<std::size_t>(i)] = q;  // tentatively stuck, to get the multiplier that holds it
      refresh_stuck();
      evaluate(run.t, x_plus);
      const bool sticks = from_above ? lambda[i] >= c.lo[p] : lambda[i] <= c.hi[p];
      regions[static_cast<std::size_t>(i)] = r;
      refresh_stuck();
      if (sticks) {
        x = x_plus;
        change_region(run, i, q, x_minus, x);
      } else {
        change_region(run, i, from_above ? q - 1 : q + 1, x_minus, x);  // passes through the point
      }
    }
  }

  double max_step = 0.0;  // of the current run: options.max_step and the input's time scale

  // The safety net behind CVODE's root-finding, at every step end: a root CVODE cannot see (one
  // that was exactly zero at a restart and left to its firing side at once: CVODE then takes the
  // new side as the start value) leaves a slipping contact beyond its branch's end point or a
  // stuck contact's multiplier outside its set value. Such contacts are flagged in missed_flags
  // and handled as roots at the step end.
  std::vector<int> missed_flags;

  bool find_missed_crossings(double t) {
    evaluate(t, x);
    bool any = false;
    for (int i = 0; i < l; ++i) {
      const Contact& c = contacts[static_cast<std::size_t>(i)];
      const int r = regions[static_cast<std::size_t>(i)];
      bool low = false, high = false;
      if (is_stuck(r)) {
        const auto p = static_cast<std::size_t>((r - 1) / 2);
        low = lambda[i] < c.lo[p] - 1e-10 * (1.0 + std::abs(c.lo[p]));
        high = lambda[i] > c.hi[p] + 1e-10 * (1.0 + std::abs(c.hi[p]));
      } else {
        const int b = r / 2;
        if (b > 0) {
          const double s_lo = c.points[static_cast<std::size_t>(b - 1)];
          low = v[i] < s_lo - 1e-10 * (1.0 + std::abs(s_lo));
        }
        if (b < static_cast<int>(c.points.size())) {
          const double s_hi = c.points[static_cast<std::size_t>(b)];
          high = v[i] > s_hi + 1e-10 * (1.0 + std::abs(s_hi));
        }
      }
      missed_flags[static_cast<std::size_t>(2 * i)] = low ? -1 : 0;
      missed_flags[static_cast<std::size_t>(2 * i + 1)] = high ? 1 : 0;
      any = any || low || high;
    }
    return any;
  }

  void restart_cvode(double t) { cvode->restart(t, x, directions.data(), true, options.t_end, max_step); }

  bool zeno(double t) {
    if (options.zeno_events <= 0 || zeno_times.empty()) return false;
    // zeno_times is a ring of the last zeno_events event instants (several events at one instant count once).
    std::rotate(zeno_times.begin(), zeno_times.begin() + 1, zeno_times.end());
    zeno_times.back() = t;
    return t - zeno_times.front() <= options.zeno_window;
  }

  void check_state(const ContactState& s) const {
    if (s.x.size() != n)
      throw ArgumentError(fmt::format("contact event-driven run: the state has {} entries, the system has n = {}", s.x.size(), n));
    if (!s.x.allFinite() || !std::isfinite(s.t)) throw ArgumentError("contact event-driven run: x0 or t0 is not finite");
    if (!(s.input_time_scale >= 0.0))
      throw ArgumentError(fmt::format("contact event-driven run: input_time_scale = {} must be >= 0 (0: not declared)",
                                      s.input_time_scale));
    if (static_cast<int>(s.regions.size()) != l)
      throw ArgumentError(fmt::format("contact event-driven run: the state has {} regions, the map has l = {} components",
                                      s.regions.size(), l));
    for (int i = 0; i < l; ++i) {
      const int r = s.regions[static_cast<std::size_t>(i)];
      if (r < 0 || r >= contacts[static_cast<std::size_t>(i)].region_count)
        throw ArgumentError(fmt::format("contact event-driven run: region {} of contact {} is out of range [0, {})", r, i,
                                        contacts[static_cast<std::size_t>(i)].region_count));
    }
  }

  // v at (t, x) lies where the regions say (stuck: on the point; slipping: on the branch's closure).
  void check_regions_match(double t, ConstVectorRef xs) {
    eval_input(t);
    for (int i = 0; i < l; ++i) {
      const Contact& c = contacts[static_cast<std::size_t>(i)];
      const int r = regions[static_cast<std::size_t>(i)];
      const double vi = velocity(i, xs), tol = 1e-9 * (1.0 + std::abs(vi));
      bool ok = true;
      if (is_stuck(r)) {
        ok = std::abs(vi - point_of(i, r)) <= tol;
      } else {
        const int b = r / 2;
        if (b > 0 && vi < c.points[static_cast<std::size_t>(b - 1)] - tol) ok = false;
        if (b < static_cast<int>(c.points.size()) && vi > c.points[static_cast<std::size_t>(b)] + tol) ok = false;
      }
      if (!ok)
        throw ArgumentError(fmt::format("contact event-driven run: contact {} is in region {} but v_{} = {}", i,
                                        c.map->region_name(r), i, vi));
    }
  }

  EventDrivenSummary run(ContactState& state, HybridArc& arc) {
    const auto wall0 = std::chrono::steady_clock::now();
    check_state(state);
    if (options.t_end < state.t)
      throw ArgumentError(fmt::format("contact event-driven run: t_end = {} is before the state's time {}", options.t_end, state.t));
    if (arc.state_dim() != n) {
      if (!arc.empty()) throw ArgumentError("contact event-driven run: the arc holds samples of another system");
      arc = HybridArc({}, n);
    }
    std::fill(arc_modes.begin(), arc_modes.end(), -1);
    std::fill(arc_labels.begin(), arc_labels.end(), -1);
    std::fill(zeno_times.begin(), zeno_times.end(), -std::numeric_limits<double>::infinity());
    callback_error = nullptr;
    max_step = options.max_step;
    if (m > 0 && state.input_time_scale > 0.0 && std::isfinite(state.input_time_scale))
      max_step = max_step > 0.0 ? std::min(max_step, state.input_time_scale) : state.input_time_scale;
    regions = state.regions;
    x = state.x;
    refresh_stuck();
    check_regions_match(state.t, x);

    EventDrivenSummary summary;
    summary.method_used = options.method;
    summary.jacobian_used = true;
    Run r{arc, state.t, state.jump_index, mode_of_regions(), 0};
    const auto finish = [&](Termination why, std::string message) {
      summary.termination = why;
      summary.message = std::move(message);
      summary.t_final = r.t;
      summary.jumps = r.jumps;
      arc.add_sample(r.t, r.j, arc_mode(arc, r.mode), x);
      state.t = r.t;
      state.x = x;
      state.regions = regions;
      state.jump_index = r.j;
      summary.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
      return summary;
    };
    const auto stats_into = [&](const detail::CvodeStats& before) {
      const detail::CvodeStats now = cvode->stats();
      summary.steps = now.steps - before.steps;
      summary.rhs_evaluations = now.rhs_evaluations - before.rhs_evaluations;
      summary.jacobian_evaluations = now.jacobian_evaluations - before.jacobian_evaluations;
      summary.root_function_calls = now.root_function_calls - before.root_function_calls;
    };

    arc.add_sample(r.t, r.j, arc_mode(arc, r.mode), x);
    if (!settle(&r, r.t)) return finish(Termination::zeno, "the stuck contacts do not settle at the start");
    if (!cvode) cvode = std::make_unique<detail::CvodeIntegrator>(n, 2 * l, options, *this, r.t, x);
    const detail::CvodeStats before = cvode->stats();
    if (options.max_jumps == 0 && r.jumps > 0) return finish(Termination::jump_limit, "max_jumps reached");
    restart_cvode(r.t);
    double next_output = options.output_interval > 0.0 ? r.t + options.output_interval : std::numeric_limits<double>::infinity();
    long output_k = 1;
    const double t0 = r.t;
    while (r.t < options.t_end - kTimeEps * std::max(1.0, std::abs(options.t_end))) {
      if (summary.steps >= options.max_steps) {
        stats_into(before);
        return finish(Termination::solver_failure, fmt::format("max_steps = {} CVODE steps reached", options.max_steps));
      }
      double t_new = r.t;
      const auto outcome = cvode->step(options.t_end, t_new);
      ++summary.steps;
      if (callback_error) {
        x = cvode->state();
        stats_into(before);
        finish(Termination::solver_failure, "a model function threw");
        std::rethrow_exception(std::exchange(callback_error, nullptr));
      }
      if (outcome == detail::CvodeIntegrator::StepOutcome::failed) {
        stats_into(before);
        return finish(Termination::solver_failure, cvode->failure());
      }
      while (next_output < t_new) {
        if (cvode->interpolate(next_output, x_out)) arc.add_sample(next_output, r.j, arc_mode(arc, r.mode), x_out);
        next_output = t0 + static_cast<double>(++output_k) * options.output_interval;
      }
      r.t = t_new;
      x = cvode->state();
      if (!x.allFinite()) {
        stats_into(before);
        return finish(Termination::non_finite_state, fmt::format("the state is not finite at t = {}", r.t));
      }
      const bool root = outcome == detail::CvodeIntegrator::StepOutcome::root_found;
      const bool missed = !root && find_missed_crossings(r.t);
      if (!root && !missed) {
        if (options.record_every_step) arc.add_sample(r.t, r.j, arc_mode(arc, r.mode), x);
        continue;
      }
      if (missed) ++summary.interior_crossings;
      handle_roots(r, root ? cvode->roots_found() : missed_flags);
      const bool settled = settle(&r, r.t);
      if (!settled || zeno(r.t)) {
        stats_into(before);
        return finish(Termination::zeno, fmt::format("{} event instants within {} time units at t = {}",
                                                     options.zeno_events, options.zeno_window, r.t));
      }
      if (r.jumps >= options.max_jumps) {
        stats_into(before);
        return finish(Termination::jump_limit, fmt::format("max_jumps = {} reached at t = {}", options.max_jumps, r.t));
      }
      restart_cvode(r.t);
    }
    stats_into(before);
    return finish(Termination::reached_end_time, "reached t_end");
  }
};

namespace {

void check_model(const LureSystem& system, const DiagonalMap& rho) {
  system.validate();
  if (rho.dimension() == 0) throw ModelError("ContactEventDriven: the map has no components");
  if (rho.dimension() != system.multiplier_dim())
    throw ModelError(fmt::format("ContactEventDriven: the map has {} components, the system has l = {}", rho.dimension(),
                                 system.multiplier_dim()));
}

}  // namespace

ContactEventDriven::ContactEventDriven(LureSystem system, DiagonalMap rho, EventDrivenOptions options, ContactInput input)
    : impl_(std::make_unique<Impl>()) {
  check_model(system, rho);
  if (const std::string problems = options.validate(); !problems.empty())
    throw ArgumentError("ContactEventDriven: invalid options:\n" + problems);
  Impl& d = *impl_;
  d.n = system.state_dim();
  d.m = system.input_dim();
  d.l = system.multiplier_dim();
  d.A = system.A;
  d.B = system.B;
  d.G = system.G;
  d.D = system.D.size() != 0 ? system.D : Matrix::Zero(d.l, d.m);
  d.has_D = d.D.size() != 0 && d.D.lpNorm<Eigen::Infinity>() != 0.0;
  if (d.has_D && input != ContactInput::constant)
    throw ModelError("ContactEventDriven: the system has a feedthrough D != 0 in v = H x + D u; a stuck contact would miss "
                     "d(D u)/dt with a time-varying input. Pass ContactInput::constant if u is constant, or move u into the state");
  const double nnz = static_cast<double>((d.A.array() != 0.0).count());
  d.use_sparse_A = nnz <= 0.3 * static_cast<double>(d.n) * static_cast<double>(d.n);
  if (d.use_sparse_A) d.A_sparse = d.A.sparseView();
  d.HG = system.H * system.G;
  d.hg_diagonal = (d.HG - Matrix(d.HG.diagonal().asDiagonal())).lpNorm<Eigen::Infinity>() == 0.0;
  for (int i = 0; i < d.l; ++i) {
    Contact c;
    c.map = rho.component_ptr(i);
    const auto points = c.map->set_valued_points();
    c.points.assign(points.begin(), points.end());
    for (double s : c.points) {
      const Interval set = c.map->value(s);
      if (!std::isfinite(set.lower) || !std::isfinite(set.upper))
        throw ModelError(fmt::format("ContactEventDriven: contact {} ({}) has rho({}) = [{}, {}], unbounded; a stuck "
                                     "contact needs a bounded set value",
                                     i, c.map->describe(), s, set.lower, set.upper));
      c.lo.push_back(set.lower);
      c.hi.push_back(set.upper);
    }
    if (!c.points.empty() && !(d.HG(i, i) > 0.0))
      throw ModelError(fmt::format("ContactEventDriven: (H G)_{0}{0} = {1} must be > 0 for contact {0}: its multiplier must "
                                   "slow v_{0} down for it to stick",
                                   i, d.HG(i, i)));
    for (int j = 0; j < d.n; ++j)
      if (system.H(i, j) != 0.0) c.h_row.emplace_back(j, system.H(i, j));
    for (int r = 0; r < d.n; ++r)
      if (system.G(r, i) != 0.0) c.g_col.emplace_back(r, system.G(r, i));
    c.region_count = c.map->region_count();
    d.max_regions = std::max(d.max_regions, c.region_count);
    d.contacts.push_back(std::move(c));
  }
  d.regions.assign(static_cast<std::size_t>(d.l), 0);
  d.stuck.reserve(static_cast<std::size_t>(d.l));
  d.u = Vector::Zero(d.m);
  d.v = Vector::Zero(d.l);
  d.lambda = Vector::Zero(d.l);
  d.rs = Vector::Zero(d.l);
  d.ls = Vector::Zero(d.l);
  d.w = Vector::Zero(d.n);
  d.x = d.x_minus = d.x_plus = d.x_out = Vector::Zero(d.n);
  d.Z = d.Z2 = Matrix::Zero(d.l, d.n);
  d.directions.resize(static_cast<std::size_t>(2 * d.l));
  d.missed_flags.assign(static_cast<std::size_t>(2 * d.l), 0);
  for (int i = 0; i < d.l; ++i) {
    d.directions[static_cast<std::size_t>(2 * i)] = -1;     // v_i to the point below / lambda_i below lo
    d.directions[static_cast<std::size_t>(2 * i + 1)] = 1;  // v_i to the point above / lambda_i above hi
  }
  d.mode_key.assign(static_cast<std::size_t>(d.l), '\0');
  d.stuck_key.assign(static_cast<std::size_t>(d.l), '0');
  d.label_of.assign(static_cast<std::size_t>(d.l * d.max_regions * d.max_regions), -1);
  d.zeno_times.assign(static_cast<std::size_t>(std::max(options.zeno_events, 0)), 0.0);
  d.system = std::move(system);
  d.rho = std::move(rho);
  d.options = std::move(options);
}

ContactEventDriven::~ContactEventDriven() = default;
ContactEventDriven::ContactEventDriven(ContactEventDriven&&) noexcept = default;
ContactEventDriven& ContactEventDriven::operator=(ContactEventDriven&&) noexcept = default;

ContactState ContactEventDriven::make_state(const Vector& x0, double t0, InputSignal input) const {
  Impl& d = *impl_;
  ContactState s{.t = t0, .x = x0, .regions = std::vector<int>(static_cast<std::size_t>(d.l), 0), .jump_index = 0,
                 .input = std::move(input)};
  if (x0.size() != d.n)
    throw ArgumentError(fmt::format("ContactEventDriven::make_state: x0 has {} entries, the system has n = {}", x0.size(), d.n));
  if (!x0.allFinite() || !std::isfinite(t0)) throw ArgumentError("ContactEventDriven::make_state: x0 or t0 is not finite");
  const Impl::InputScope scope(d, &s.input);
  d.eval_input(t0);
  for (int i = 0; i < d.l; ++i) s.regions[static_cast<std::size_t>(i)] = d.contacts[static_cast<std::size_t>(i)].map->region(d.velocity(i, x0));
  d.regions = s.regions;
  d.x = x0;
  d.refresh_stuck();
  if (!d.settle(nullptr, t0))
    throw ModelError("ContactEventDriven::make_state: the stuck contacts at x0 do not settle into a consistent phase");
  s.regions = d.regions;
  return s;
}

EventDrivenSummary ContactEventDriven::run(ContactState& state, HybridArc& arc) {
  const Impl::InputScope scope(*impl_, &state.input);
  return impl_->run(state, arc);
}

const ContactRunStats& ContactEventDriven::stats() const { return impl_->stats; }
const EventDrivenOptions& ContactEventDriven::options() const { return impl_->options; }
const LureSystem& ContactEventDriven::system() const { return impl_->system; }
const DiagonalMap& ContactEventDriven::map() const { return impl_->rho; }

EventDrivenSummary simulate_contacts_event_driven(const LureSystem& system, const DiagonalMap& rho, ContactState& state,
                                                  const EventDrivenOptions& options, HybridArc& arc) {
  ContactEventDriven solver(system, rho, options);
  return solver.run(state, arc);
}

}  // namespace hysim
