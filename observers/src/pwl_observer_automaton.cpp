#include "hysim/observers/pwl_observer_automaton.hpp"

#include <fmt/format.h>

#include "hysim/core/coupling.hpp"
#include "hysim/core/errors.hpp"

namespace hysim {

CoupledAutomaton couple_pwl_plant_and_observer(const PwlSystem& plant, const std::vector<Matrix>& gains) {
  std::vector<Component> parts;
  parts.push_back({.name = "plant", .automaton = to_hybrid_automaton(plant)});
  const int m = plant.input_dim();
  parts.push_back({.name = "observer",
                   .automaton = pwl_observer_automaton(plant, gains),
                   .input = [m](double, ConstVectorRef u, const ComponentOutputs& outputs, VectorRef uy) {
                     if (m > 0) uy.head(m) = u;
                     uy.tail(uy.size() - m) = outputs[0];
                   }});
  return couple(std::move(parts), m);
}

namespace {

// The name of the product's transition from `from` to `to` (the one event that crosses one plane).
const std::string& transition_name(const HybridAutomaton& automaton, ModeId from, ModeId to) {
  for (const TransitionId t : automaton.transitions_from(from))
    if (automaton.transition_target(t) == to) return automaton.transition(t).name;
  throw ModelError(fmt::format("sign_switched_plant_and_observer: no transition from '{}' to '{}'", automaton.mode(from).name,
                               automaton.mode(to).name));
}

}  // namespace

HybridAutomaton pwl_observer_automaton(const PwlSystem& plant, const std::vector<Matrix>& gains) {
  const std::vector<PwlObserverMode> modes = pwl_observer_modes(plant, gains, "pwl_observer_automaton");
  const int n = plant.state_dim(), m = plant.input_dim(), p = plant.output_dim();
  HybridAutomaton::Builder builder(n, m + p);
  builder.set_output(n, [](double, ConstVectorRef xhat, ConstVectorRef, VectorRef y) { y = xhat; });
  add_pwl_modes_and_transitions(plant, builder, [&](int j) -> FlowFunction {
    // lazyProduct: for these small matrices Eigen's general matrix-vector kernel costs more than
    // the sums themselves.
    const PwlObserverMode& mode = modes[static_cast<std::size_t>(j)];
    return [A_cl = mode.A_cl, L = mode.L, B = mode.B, m, p](double, ConstVectorRef xhat, ConstVectorRef uy, VectorRef dx) {
      dx.noalias() = A_cl.lazyProduct(xhat);
      if (m > 0) dx.noalias() += B.lazyProduct(uy.head(m));
      dx.noalias() += L.lazyProduct(uy.segment(m, p));
    };
  }, [&](int j) { return modes[static_cast<std::size_t>(j)].A_cl; });
  return builder.build();
}

SignSwitchedLinearSystem sign_switched_plant_and_observer(const PwlSystem& plant, const std::vector<Matrix>& gains) {
  const SignSwitchedLinearSystem alone = SignSwitchedLinearSystem::from(plant);
  const std::vector<PwlObserverMode> modes = pwl_observer_modes(plant, gains, "sign_switched_plant_and_observer");
  const CoupledAutomaton coupled = couple_pwl_plant_and_observer(plant, gains);
  const HybridAutomaton& product = coupled.automaton;
  const int n = plant.state_dim();
  // Sign s of H^T (.) <= 0 / > 0 is the boundary's mode_a / mode_b, the plant's and the
  // observer's automaton's ModeId alike (both are built by add_pwl_modes_and_transitions).
  const ModeId side[2] = {static_cast<ModeId>(plant.boundaries.front().mode_a),
                          static_cast<ModeId>(plant.boundaries.front().mode_b)};
  const auto product_mode = [&](int a, int e) { return coupled.layout.product_mode({side[a], side[e]}); };
  SignSwitchedLinearSystem out;
  out.planes = {Vector::Zero(2 * n), Vector::Zero(2 * n)};
  out.planes[0].head(n) = alone.planes[0];
  out.planes[1].tail(n) = alone.planes[0];
  out.b.resize(2 * n);
  out.b << alone.b, alone.b;
  for (int a = 0; a < 2; ++a)
    for (int e = 0; e < 2; ++e) {
      const PwlObserverMode& observer = modes[side[e]];
      Matrix A = Matrix::Zero(2 * n, 2 * n);
      A.topLeftCorner(n, n) = alone.A[static_cast<std::size_t>(a)];
      A.bottomLeftCorner(n, n) = observer.L * plant.C;
      A.bottomRightCorner(n, n) = observer.A_cl;
      out.A.push_back(std::move(A));
      out.mode_names.push_back(product.mode(product_mode(a, e)).name);
    }
  out.rising_labels = {transition_name(product, product_mode(0, 0), product_mode(1, 0)),
                       transition_name(product, product_mode(0, 0), product_mode(0, 1))};
  out.falling_labels = {transition_name(product, product_mode(1, 1), product_mode(0, 1)),
                        transition_name(product, product_mode(1, 1), product_mode(1, 0))};
  return out;
}

}  // namespace hysim
