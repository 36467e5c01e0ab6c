#include "hysim/core/set_valued/diagonal_map.hpp"

#include <fmt/format.h>

#include "hysim/core/errors.hpp"

namespace hysim {

DiagonalMap::DiagonalMap(std::vector<std::shared_ptr<const ScalarSetValuedMap>> components)
    : components_(std::move(components)) {
  if (components_.empty()) throw ModelError("DiagonalMap: needs at least one component map");
  for (std::size_t i = 0; i < components_.size(); ++i)
    if (!components_[i]) throw ModelError(fmt::format("DiagonalMap: component {} is a null pointer", i));
}

DiagonalMap::DiagonalMap(std::shared_ptr<const ScalarSetValuedMap> component)
    : DiagonalMap(std::vector<std::shared_ptr<const ScalarSetValuedMap>>{std::move(component)}) {}

std::string DiagonalMap::describe() const {
  if (components_.size() == 1) return components_[0]->describe();
  std::string out = "diagonal map (";
  for (std::size_t i = 0; i < components_.size(); ++i) out += fmt::format("{}{}", i ? "; " : "", components_[i]->describe());
  return out + ")";
}

void DiagonalMap::selection(ConstVectorRef v, VectorRef lambda) const {
  for (int i = 0; i < dimension(); ++i) lambda[i] = component(i).selection(v[i]);
}

double DiagonalMap::distance(ConstVectorRef v, ConstVectorRef lambda) const {
  double sum = 0.0;
  for (int i = 0; i < dimension(); ++i) {
    const double d = component(i).value(v[i]).distance(lambda[i]);
    sum += d * d;
  }
  return std::sqrt(sum);
}

void DiagonalMap::resolvent(ConstVectorRef gamma, ConstVectorRef w, VectorRef v) const {
  for (int i = 0; i < dimension(); ++i) v[i] = component(i).resolvent(gamma[i], w[i]);
}

std::size_t DiagonalMap::phase_count(std::size_t limit) const {
  std::size_t count = 1;
  for (const auto& c : components_) {
    count *= static_cast<std::size_t>(c->region_count());
    if (count > limit)
      throw ArgumentError(fmt::format("DiagonalMap: more than {} phases ({} components); too many to name as modes", limit,
                                      components_.size()));
  }
  return count;
}

std::size_t DiagonalMap::phase(ConstVectorRef v) const {
  std::size_t phase = 0, stride = 1;
  for (int i = 0; i < dimension(); ++i) {
    phase += static_cast<std::size_t>(component(i).region(v[i])) * stride;
    // A number past 2^64 would wrap and name another phase without a word (3^41 > 2^64).
    if (__builtin_mul_overflow(stride, static_cast<std::size_t>(component(i).region_count()), &stride))
      throw ArgumentError(fmt::format("DiagonalMap::phase: {} components have more phases than a 64-bit number counts; "
                                      "use regions() and phase_name() per component",
                                      dimension()));
  }
  return phase;
}

std::vector<std::string> DiagonalMap::phase_names(std::size_t limit) const {
  const std::size_t count = phase_count(limit);
  std::vector<std::string> names(count);
  for (std::size_t p = 0; p < count; ++p) {
    std::size_t rest = p;
    for (int i = 0; i < dimension(); ++i) {
      const auto regions = static_cast<std::size_t>(component(i).region_count());
      if (i > 0) names[p] += ',';
      names[p] += component(i).region_name(static_cast<int>(rest % regions));
      rest /= regions;
    }
  }
  return names;
}

void DiagonalMap::regions(ConstVectorRef v, std::span<int> regions) const {
  for (int i = 0; i < dimension(); ++i) regions[static_cast<std::size_t>(i)] = component(i).region(v[i]);
}

std::string DiagonalMap::phase_name(std::span<const int> regions) const {
  std::string name;
  for (int i = 0; i < dimension(); ++i) {
    if (i > 0) name += ',';
    name += component(i).region_name(regions[static_cast<std::size_t>(i)]);
  }
  return name;
}

std::string DiagonalMap::event_label(int i, int from, int to) const {
  const ScalarSetValuedMap& map = component(i);
  if (dimension() == 1) return fmt::format("{}->{}", map.region_name(from), map.region_name(to));
  return fmt::format("c{}:{}->{}", i, map.region_name(from), map.region_name(to));
}

int DiagonalMap::component_of_event_label(std::string_view label) const {
  if (dimension() == 1) return label.find("->") != std::string_view::npos ? 0 : -1;
  if (label.size() < 3 || label[0] != 'c') return -1;
  int index = 0;
  std::size_t k = 1;
  for (; k < label.size() && label[k] >= '0' && label[k] <= '9' && index <= dimension(); ++k) index = 10 * index + (label[k] - '0');
  if (k == 1 || k >= label.size() || label[k] != ':' || index >= dimension()) return -1;
  return index;
}

bool DiagonalMap::is_stick_phase(std::size_t phase) const {
  for (int i = 0; i < dimension(); ++i) {
    const auto regions = static_cast<std::size_t>(component(i).region_count());
    if (ScalarSetValuedMap::is_stick_region(static_cast<int>(phase % regions))) return true;
    phase /= regions;
  }
  return false;
}

}  // namespace hysim
