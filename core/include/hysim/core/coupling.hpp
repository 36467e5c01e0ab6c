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
//   const CoupledAutomaton coupled = couple(std::move(parts), /*external_input_dim=*/1);
//   Context ctx = coupled.automaton.make_context(x0, 0.0, u);           // product mode from x0
//   auto xhat = coupled.layout.state(ctx.state(), "observer");          // the observer's block
//   coupled.layout.component_mode_name(ctx.mode(), "plant");            // e.g. "mode2"
//
// Signals flow in component order: the input of component k may read the outputs of components
// 0..k-1 only (reading a later one throws ModelError: that would be an algebraic loop).
//
// Jacobian: a product mode has one when every component mode in it has one. It is the block
// diagonal of the component Jacobians plus the wiring terms df_k/dx_j (j < k: component k's
// flow sees x_j through its wired input and component j's output), which are difference
// quotients of the product flow in the columns of each component whose output is read (only
// those columns; the components declare no d(output)/dx or d(flow)/du). So CVODE never falls back
// to difference quotients of the whole product.
//
// Initial mode: the product mode's invariant stacks the component invariants, so
// make_context(x0) picks each component's mode from its own block by the rule in
// hybrid_automaton.hpp (components whose modes declare their regions, like PWL systems and
// their observers, are decided from their states).
#include <functional>
#include <optional>
#include <span>
#include <string_view>
#include <string>
#include <vector>

#include "hysim/core/hybrid_automaton.hpp"

namespace hysim {

/// The outputs of the components evaluated so far, for an input wiring to read.
class ComponentOutputs {
 public:
  /// A view, made by the product automaton for each input evaluation: component k's output is data[offsets[k],
  /// offsets[k + 1]) (offsets ends with the total), the first `available` components are evaluated, and `reader` is
  /// the component whose input reads them (named in the error). Nothing is copied: the arguments must outlive the view.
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

/// One part of a coupled system for couple(): a named automaton and the wiring of its input.
struct Component {
  std::string name;           ///< non-empty, unique, without '.': the prefix of its event labels ("plant.impact")
  HybridAutomaton automaton;  ///< the component's own automaton; its state is one block of the product state
  /// Empty: a component without inputs gets none, one whose input_dim equals the external input
  /// dimension gets the external input.
  InputWiring input = {};
};

/// Where each component lives in a product automaton: its block of the stacked state and its mode
/// in each product mode. Component arguments are an index or a name; unknown ones throw
/// ArgumentError listing the components.
class CouplingLayout {
 public:
  /// The number of components, in couple()'s order.
  std::size_t component_count() const { return names_.size(); }
  /// The name of component k (std::out_of_range for an unknown k).
  const std::string& name(std::size_t k) const { return names_.at(k); }
  /// The index of the named component; throws ArgumentError listing the components for an unknown name.
  std::size_t index(std::string_view component) const;
  /// The first entry of component k's block in the stacked state (std::out_of_range for an unknown k).
  int state_offset(std::size_t k) const { return state_offset_.at(k); }
  /// The size of component k's block: its automaton's state_dim() (std::out_of_range for an unknown k).
  int state_dim(std::size_t k) const { return state_dim_.at(k); }

  /// Component k's (or the named component's) block of a stacked state x.
  Eigen::VectorBlock<const Vector> state(const Vector& x, std::size_t k) const;
  /// The named component's block of a stacked state x.
  Eigen::VectorBlock<const Vector> state(const Vector& x, std::string_view component) const {
    return state(x, index(component));
  }
  /// Component k's block of a stacked state x, writable. Throws ArgumentError if x is not the product's size.
  Eigen::VectorBlock<Vector> state(Vector& x, std::size_t k) const;
  /// The named component's block of a stacked state x, writable.
  Eigen::VectorBlock<Vector> state(Vector& x, std::string_view component) const { return state(x, index(component)); }

  /// The mode of component k in product mode `product` (a ModeId of that component's automaton).
  ModeId component_mode(ModeId product, std::size_t k) const;
  /// The name of the named component's mode in product mode `product` (e.g. "mode2").
  const std::string& component_mode_name(ModeId product, std::string_view component) const;
  /// The label of component k's transition in the product's event log: "name.transition".
  std::string event_label(std::size_t k, std::string_view transition) const;
  /// The component whose transition an event label names; nullopt for a label couple() did not
  /// make (component names contain no '.', so the first '.' ends the name).
  std::optional<std::size_t> component_of_event_label(std::string_view label) const;

  /// The product mode made of these component modes (one per component).
  ModeId product_mode(const std::vector<ModeId>& component_modes) const;

 private:
  friend struct CouplingLayoutAccess;
  void check(std::size_t k) const;
  std::vector<std::string> names_;
  std::vector<int> state_offset_, state_dim_;
  std::vector<std::vector<std::string>> mode_names_;
  std::vector<std::size_t> mode_count_, stride_;  // product mode = sum q_k stride_k (first slowest)
  int total_state_dim_ = 0;
};

/// The product automaton and where its components live in it.
struct CoupledAutomaton {
  HybridAutomaton automaton;  ///< the product: modes "a|b", stacked state, input of external_input_dim entries
  CouplingLayout layout;      ///< where each component's state block and mode are in `automaton`
};

/// Builds the product automaton. Throws ModelError for empty or duplicate component names, a name
/// containing '.' (it ends the component's part of an event label), a
/// component needing an input it is not wired to, a component mode name containing '|' (the
/// product separator), or more than 100000 product modes.
CoupledAutomaton couple(std::vector<Component> components, int external_input_dim = 0);

/// The product mode name "a|b|c" of these component modes: how couple() names its modes, for a
/// run that pairs the modes of separately simulated components (a plant and a sampled observer).
std::string product_mode_name(std::span<const std::string_view> component_modes);
/// The component modes of a product mode name "a|b|c".
std::vector<std::string> split_product_mode(const std::string& product_mode);

}  // namespace hysim
