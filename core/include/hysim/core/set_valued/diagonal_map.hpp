#pragma once
// The feedback map rho : R^l -> 2^(R^l) of a Lur'e inclusion, as a diagonal (componentwise)
// product rho(v) = rho_1(v_1) x ... x rho_l(v_l) of scalar maps. Copies share the components.
//
//   DiagonalMap relay = SignMap(-1, 1);                        // l = 1, implicit from one scalar map
//   DiagonalMap pair = DiagonalMap::product(SignMap(-1, 1), Saturation(2.0, 1.0));  // l = 2
//   Vector v(2), lambda(2);
//   pair.resolvent(Vector::Constant(2, 0.1), w, v);           // componentwise (I + gamma_i rho_i)^{-1}
//
// Phases: each component is in one region of its map (see ScalarSetValuedMap::region); the phase
// of the whole map is the tuple of regions, numbered phase = sum_i region_i * prod_{j<i} R_j.
// Its name joins the component names with ',' ("stick", "slip+,stick", ...). Enumerating all
// phases (phase_count, phase_names) is for small maps only (they refuse beyond 4096; phase()
// numbers any map whose phases fit 64 bits); a map
// with many components (3^64 phases for 64 friction contacts) is handled per component: regions()
// gives each component's region and phase_name() names one combination on demand. Time-stepping
// arcs name their modes that way, only for the combinations a run visits.
#include <concepts>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "hysim/core/set_valued/scalar_set_valued_map.hpp"
#include "hysim/core/types.hpp"

namespace hysim {

/// The componentwise product rho_1(v_1) x ... x rho_l(v_l) of shared scalar maps: the feedback of a Lur'e inclusion.
class DiagonalMap {
 public:
  /// A map with no component (dimension() == 0), to be assigned before use.
  DiagonalMap() = default;
  /// Throws ModelError if `components` is empty or holds a null pointer.
  explicit DiagonalMap(std::vector<std::shared_ptr<const ScalarSetValuedMap>> components);
  /// A map with one component (l = 1).
  DiagonalMap(std::shared_ptr<const ScalarSetValuedMap> component);
  /// A map with one component given as a pointer to a concrete map type (shared, not copied).
  template <std::derived_from<ScalarSetValuedMap> Map>
  DiagonalMap(std::shared_ptr<const Map> component)
      : DiagonalMap(std::shared_ptr<const ScalarSetValuedMap>(std::move(component))) {}
  /// A map with one component, copied from a scalar map by value (so `DiagonalMap relay = SignMap(-1, 1);` works).
  template <std::derived_from<ScalarSetValuedMap> Map>
  DiagonalMap(Map component) : DiagonalMap(std::make_shared<const Map>(std::move(component))) {}

  /// A map with one component per argument, in order (l = number of arguments), each copied into a shared map.
  template <std::derived_from<ScalarSetValuedMap>... Maps>
  static DiagonalMap product(Maps... components) {
    return DiagonalMap(std::vector<std::shared_ptr<const ScalarSetValuedMap>>{
        std::make_shared<const Maps>(std::move(components))...});
  }

  /// The number l of components (the dimension of v and lambda).
  int dimension() const { return static_cast<int>(components_.size()); }
  /// The scalar map rho_i of component i; throws std::out_of_range outside [0, dimension()).
  const ScalarSetValuedMap& component(int i) const { return *components_.at(static_cast<std::size_t>(i)); }
  /// The shared pointer to component i (to build another map sharing it); throws std::out_of_range outside [0, dimension()).
  const std::shared_ptr<const ScalarSetValuedMap>& component_ptr(int i) const {
    return components_.at(static_cast<std::size_t>(i));
  }
  /// The single component's describe() for l = 1, else "diagonal map (d_0; d_1; ...)" (for messages).
  std::string describe() const;

  /// lambda_i = least-norm element of rho_i(v_i).
  void selection(ConstVectorRef v, VectorRef lambda) const;
  /// Euclidean distance from lambda to rho(v) (0 if lambda in rho(v)).
  double distance(ConstVectorRef v, ConstVectorRef lambda) const;
  /// v_i = (I + gamma_i rho_i)^{-1}(w_i).
  void resolvent(ConstVectorRef gamma, ConstVectorRef w, VectorRef v) const;

  /// Number of phases: prod_i region_count_i. Throws ArgumentError beyond `limit`.
  std::size_t phase_count(std::size_t limit = 4096) const;
  /// The phase number of v: sum_i component(i).region(v_i) * prod_{j<i} R_j. Throws ArgumentError for a map
  /// whose phases a 64-bit number cannot count (41 or more three-region components).
  std::size_t phase(ConstVectorRef v) const;
  /// The name of every phase, indexed by phase number (see phase_name()). Throws ArgumentError beyond `limit` phases.
  std::vector<std::string> phase_names(std::size_t limit = 4096) const;
  /// regions[i] = component(i).region(v_i), for any number of components.
  void regions(ConstVectorRef v, std::span<int> regions) const;
  /// The components' region names joined with ',' ("slip+,stick"): the name of one phase.
  std::string phase_name(std::span<const int> regions) const;
  /// The label of an event at which component i moves from region `from` to region `to`:
  /// "slip+->stick" for a map of one component, "c<i>:slip+->stick" for several. The solvers label
  /// events this way, so the event logs of the paradigms compare label for label.
  std::string event_label(int component, int from, int to) const;
  /// The component an event label of this map names (its "c<i>:" prefix; 0 for a map of one
  /// component); -1 if the label is not one of this map's.
  int component_of_event_label(std::string_view label) const;
  /// A phase counts as "stick" when at least one component sticks (its multiplier lies inside a set value).
  bool is_stick_phase(std::size_t phase) const;

 private:
  std::vector<std::shared_ptr<const ScalarSetValuedMap>> components_;
};

}  // namespace hysim
