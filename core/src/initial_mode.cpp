// HybridAutomaton::initial_mode: which mode a state starts in (the rule is in hybrid_automaton.hpp).
#include <fmt/format.h>

#include <cmath>
#include <string>
#include <vector>

#include "hysim/core/errors.hpp"
#include "hysim/core/hybrid_automaton.hpp"

namespace hysim {
namespace {

// How a mode's invariant relates to x0 under that mode's own flow.
struct Admission {
  bool admissible = true;
  std::string why;  // for a mode that is not admissible
};

class FlowProbe {
 public:
  FlowProbe(const Mode& mode, int input_dim, const InputSignal& input)
      : mode_(mode), input_(input), u_(input_dim) {}

  // The invariant of the mode at (t, x).
  Vector invariant(double t, const Vector& x) {
    Vector c(mode_.invariant_dim);
    input_at(t);
    mode_.invariant(t, x, u_, c);
    return c;
  }

  // x(t0 + delta) along the mode's flow, by classical RK4 in a few substeps (delta is small, so
  // the error is far below the noise level the signs are judged against).
  Vector flow_for(double t0, const Vector& x0, double delta) {
    constexpr int substeps = 8;
    const double h = delta / substeps;
    Vector x = x0, k1(x0.size()), k2(x0.size()), k3(x0.size()), k4(x0.size());
    double t = t0;
    for (int s = 0; s < substeps; ++s) {
      rhs(t, x, k1);
      rhs(t + h / 2, x + h / 2 * k1, k2);
      rhs(t + h / 2, x + h / 2 * k2, k3);
      rhs(t + h, x + h * k3, k4);
      x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      t = t0 + (s + 1) * h;
    }
    return x;
  }

 private:
  void input_at(double t) {
    if (input_) {
      input_(t, u_);
    } else {
      u_.setZero();
    }
  }
  void rhs(double t, const Vector& x, Vector& dx) {
    input_at(t);
    mode_.flow(t, x, u_, dx);
  }

  const Mode& mode_;
  const InputSignal& input_;
  Vector u_;
};

Admission admit(const Mode& mode, int input_dim, const InputSignal& input, double t0, const Vector& x0) {
  if (!mode.invariant) return {};
  constexpr double tolerance = HybridAutomaton::kInitialInvariantTolerance;
  FlowProbe probe(mode, input_dim, input);
  const Vector c0 = probe.invariant(t0, x0);
  std::vector<int> boundary;
  for (int i = 0; i < mode.invariant_dim; ++i) {
    if (std::isnan(c0[i])) return {false, fmt::format("its invariant component {} is NaN at x0", i)};
    if (c0[i] < -tolerance) return {false, fmt::format("its invariant component {} = {:.6g} < 0 at x0", i, c0[i])};
    if (c0[i] <= tolerance) boundary.push_back(i);
  }
  if (boundary.empty()) return {};
  // Each boundary component is decided at the first probe time where it leaves the noise band.
  const double noise = 1e-12 * (1.0 + x0.lpNorm<Eigen::Infinity>());
  for (double delta = 1e-10; delta <= 1.01e-2 && !boundary.empty(); delta *= 10.0) {
    const Vector x = probe.flow_for(t0, x0, delta);
    // A stiff flow can make the explicit probe blow up at the larger probe times: what it showed
    // until then stands (the components still undecided stayed on their boundary).
    if (!x.allFinite()) break;
    const Vector c = probe.invariant(t0 + delta, x);
    std::vector<int> undecided;
    for (int i : boundary) {
      if (c[i] < -noise)
        return {false, fmt::format("x0 is on the boundary of its invariant (component {}) and its flow leaves it "
                                   "(component = {:.3g} after {:g})",
                                   i, c[i], delta)};
      if (!(c[i] > noise)) undecided.push_back(i);
    }
    boundary = std::move(undecided);
  }
  return {};  // the flow moves into the invariant, or stays on its boundary (an equality)
}

// Each mode's verdict at (t0, x0): the admissible ModeIds, and why the others refuse.
void admissions_at(const std::vector<Mode>& modes, int input_dim, const InputSignal& input, double t0, const Vector& x0,
                int state_dim, std::vector<ModeId>& admissible, std::string* refusals) {
  if (x0.size() != state_dim)
    throw ArgumentError(
        fmt::format("initial_mode: x0 has {} entries but the automaton's state_dim is {}", x0.size(), state_dim));
  if (!x0.allFinite()) throw ArgumentError("initial_mode: x0 has a non-finite entry");
  if (!std::isfinite(t0)) throw ArgumentError(fmt::format("initial_mode: t0 = {} is not finite", t0));
  for (ModeId q = 0; q < modes.size(); ++q) {
    const Admission a = admit(modes[q], input_dim, input, t0, x0);
    if (a.admissible) {
      admissible.push_back(q);
    } else if (refusals) {
      *refusals += fmt::format("\n  '{}': {}", modes[q].name, a.why);
    }
  }
}
}  // namespace

std::vector<ModeId> HybridAutomaton::admissible_modes(double t0, const Vector& x0, const InputSignal& input) const {
  std::vector<ModeId> admissible;
  admissions_at(modes_, input_dim_, input, t0, x0, state_dim_, admissible, nullptr);
  return admissible;
}

ModeId HybridAutomaton::initial_mode(double t0, const Vector& x0, const InputSignal& input) const {
  std::vector<ModeId> admissible;
  std::string refusals;
  admissions_at(modes_, input_dim_, input, t0, x0, state_dim_, admissible, &refusals);
  if (admissible.size() == 1) return admissible.front();
  if (admissible.empty())
    throw ArgumentError(fmt::format("initial_mode: no mode admits x0 at t0 = {}:{}", t0, refusals));
  std::string names;
  for (ModeId q : admissible) names += fmt::format("{}'{}'", names.empty() ? "" : ", ", modes_[q].name);
  throw ModelError(fmt::format(
      "initial_mode: x0 at t0 = {} is admitted by {} modes ({}); their invariants do not tell them apart, so name "
      "the mode: make_context(mode, x0)",
      t0, admissible.size(), names));
}

}  // namespace hysim
