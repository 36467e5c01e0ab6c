#pragma once
// Coupled components: several automata that exchange signals (a plant and its observer, a plant
// and a controller) form one product HybridAutomaton. Its modes are the tuples of component
// modes, named "plant_mode|observer_mode"; its state stacks the component states; every
// component transition is lifted to each product mode containing its source mode and resets
// only that component's block; its output stacks the component outputs. Because the result is an
// ordinary automaton, every solver runs it unchanged and its event log tells which component
// switched ("plant.enter_contact", "observer.enter_contact").
//
//   std::vector<Component> parts;
//   parts.push_back({.name = "plant", .automaton = plant});            // takes the external input u
//   parts.push_back({.name = "observer", .automaton = observer,
//                    .input = [](double, ConstVectorRef u, const ComponentOutputs& y, VectorRef uo) {
//                      uo << u, y[0];                                 // observer input (u, y_plant)
//                    }});
//   const HybridAutomaton coupled = couple(std::move(parts), /*external_input_dim=*/1);
//
// Signals flow in component order: the input of component k may read the outputs of components
// 0..k-1 only (reading a later one throws ModelError: that would be an algebraic loop).
#include <functional>
#include <string>
#include <vector>

#include "hysim/core/hybrid_automaton.hpp"

namespace hysim {

/// The outputs of the components evaluated so far, for an input wiring to read.
class ComponentOutputs {
 public:
  ComponentOutputs(const double* data, const std::vector<int>& offsets, const std::vector<std::string>& names,
                   std::size_t available, std::size_t reader)
      : data_(data), offsets_(offsets), names_(names), available_(available), reader_(reader) {}
  /// Output of component `k`; throws ModelError if k is not an earlier component.
  Eigen::Map<const Vector> operator[](std::size_t k) const;

 private:
  const double* data_;
  const std::vector<int>& offsets_;
  const std::vector<std::string>& names_;
  std::size_t available_;
  std::size_t reader_;
};

/// u_k = wiring(t, external input, outputs of earlier components).
using InputWiring =
    std::function<void(double t, ConstVectorRef external_input, const ComponentOutputs& outputs, VectorRef input)>;

struct Component {
  std::string name;
  HybridAutomaton automaton;
  /// Empty: a component without inputs gets none, one whose input_dim equals the external input
  /// dimension gets the external input.
  InputWiring input = {};
};

/// Builds the product automaton. Throws ModelError for empty or duplicate component names, a
/// component needing an input it is not wired to, or more than 100000 product modes.
HybridAutomaton couple(std::vector<Component> components, int external_input_dim = 0);

/// The component modes of a product mode name "a|b|c".
std::vector<std::string> split_product_mode(const std::string& product_mode);

}  // namespace hysim
