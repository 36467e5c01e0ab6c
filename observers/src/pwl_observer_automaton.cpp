#include "hysim/observers/pwl_observer_automaton.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "hysim/core/errors.hpp"

namespace hysim {
namespace {

// Region j as slacks that are all > 0 inside it: H^T x for boundaries with j on the H^T x > 0 side,
// -H^T x for those with j on the H^T x <= 0 side.
std::vector<Vector> region_slacks(const PwlSystem& system, int j) {
  std::vector<Vector> slacks;
  for (const PwlBoundary& b : system.boundaries) {
    if (b.mode_b == j) slacks.push_back(b.H);
    if (b.mode_a == j) slacks.push_back(-b.H);
  }
  return slacks;
}

// The modes, and for every pair of neighbours (a, b) the transitions a -> b and b -> a. The one
// into b fires when min of b's slacks rises through 0, i.e. when the state enters region b: with
// more than two modes a crossed plane leads into the neighbour whose other constraints hold.
// Each mode declares its region as invariant (every slack >= 0), so a run's initial mode, and a
// coupled product's, follows from the state; and its constant Jacobian, so CVODE (and a coupled
// product) needs no difference quotients.
void add_modes_and_transitions(const PwlSystem& system, HybridAutomaton::Builder& builder,
                               const std::function<FlowFunction(int mode)>& flow_of,
                               const std::function<Matrix(int mode)>& jacobian_of) {
  for (int j = 0; j < system.mode_count(); ++j) {
    std::vector<Vector> slacks = region_slacks(system, j);
    const int count = static_cast<int>(slacks.size());
    Mode mode{.name = system.mode_name(j), .flow = flow_of(j),
              .jacobian = [J0 = jacobian_of(j)](double, ConstVectorRef, ConstVectorRef, MatrixRef J) { J = J0; }};
    if (count > 0) {
      mode.invariant = [slacks = std::move(slacks)](double, ConstVectorRef x, ConstVectorRef, VectorRef c) {
        for (std::size_t k = 0; k < slacks.size(); ++k) c[static_cast<Eigen::Index>(k)] = slacks[k].dot(x);
      };
      mode.invariant_dim = count;
    }
    builder.add_mode(std::move(mode));
  }
  std::vector<std::pair<int, int>> added;
  auto add = [&](int from, int to) {
    for (const auto& pair : added)
      if (pair == std::pair{from, to}) return;
    added.emplace_back(from, to);
    auto enter = [slacks = region_slacks(system, to)](double, ConstVectorRef x, ConstVectorRef, VectorRef g) {
      double margin = slacks.front().dot(x);
      for (std::size_t k = 1; k < slacks.size(); ++k) margin = std::min(margin, slacks[k].dot(x));
      g[0] = margin;
    };
    builder.add_transition({.name = "enter_" + system.mode_name(to), .from = system.mode_name(from),
                            .to = system.mode_name(to), .guard = enter, .direction = CrossingDirection::rising});
  };
  for (const PwlBoundary& b : system.boundaries) {
    add(b.mode_a, b.mode_b);
    add(b.mode_b, b.mode_a);
  }
}

}  // namespace

HybridAutomaton pwl_observer_automaton(const PwlSystem& plant, const std::vector<Matrix>& gains) {
  plant.validate();
  check_pwl_gains(plant, gains, "pwl_observer_automaton");
  const int n = plant.state_dim(), m = plant.input_dim(), p = plant.output_dim();
  const Matrix B = plant.B, C = plant.C;
  HybridAutomaton::Builder builder(n, m + p);
  builder.set_output(n, [](double, ConstVectorRef xhat, ConstVectorRef, VectorRef y) { y = xhat; });
  add_modes_and_transitions(plant, builder, [&](int j) -> FlowFunction {
    const Matrix& L = gains[static_cast<std::size_t>(j)];
    // A_j - L_j C once, so that the flow allocates no temporaries. lazyProduct: for these small
    // matrices Eigen's general matrix-vector kernel costs more than the sums themselves.
    return [A_cl = Matrix(plant.A[static_cast<std::size_t>(j)] - L * C), L, B, m, p](double, ConstVectorRef xhat,
                                                                                     ConstVectorRef uy, VectorRef dx) {
      dx.noalias() = A_cl.lazyProduct(xhat);
      if (m > 0) dx.noalias() += B.lazyProduct(uy.head(m));
      dx.noalias() += L.lazyProduct(uy.segment(m, p));
    };
  }, [&](int j) { return Matrix(plant.A[static_cast<std::size_t>(j)] - gains[static_cast<std::size_t>(j)] * C); });
  return builder.build();
}

HybridAutomaton pwl_observer_automaton(const BimodalPwlSystem& plant, const Matrix& L1, const Matrix& L2) {
  return pwl_observer_automaton(PwlSystem::from(plant), std::vector<Matrix>{L1, L2});
}

HybridAutomaton to_hybrid_automaton(const PwlSystem& system) {
  system.validate();
  const int n = system.state_dim(), m = system.input_dim();
  HybridAutomaton::Builder builder(n, m);
  builder.set_output(system.output_dim(),
                     [C = system.C](double, ConstVectorRef x, ConstVectorRef, VectorRef y) { y.noalias() = C.lazyProduct(x); });
  add_modes_and_transitions(system, builder, [&](int j) -> FlowFunction {
    return [A = system.A[static_cast<std::size_t>(j)], B = system.B, m](double, ConstVectorRef x, ConstVectorRef u,
                                                                          VectorRef dx) {
      dx.noalias() = A.lazyProduct(x);
      if (m > 0) dx.noalias() += B.lazyProduct(u);
    };
  }, [&](int j) { return system.A[static_cast<std::size_t>(j)]; });
  return builder.build();
}

HybridAutomaton couple_pwl_plant_and_observer(const PwlSystem& plant, const std::vector<Matrix>& gains) {
  std::vector<Component> parts;
  parts.push_back({.name = "plant", .automaton = to_hybrid_automaton(plant)});
  const int m = plant.input_dim();
  parts.push_back({.name = "observer",
                   .automaton = pwl_observer_automaton(plant, gains),
                   .input = [m](double, ConstVectorRef u, const ComponentOutputs& outputs, VectorRef uy) {
                     if (m > 0) uy.head(m) = u;
                     uy.tail(uy.size() - m) = outputs[0];
                   }});
  return couple(std::move(parts), m).automaton;
}

}  // namespace hysim
