#include "hysim/core/coupling.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string_view>
#include <limits>
#include <memory>

#include "hysim/core/errors.hpp"

namespace hysim {
namespace {

// Per-thread scratch for the signals of one evaluation. Each nesting level (a coupled automaton
// that is itself a component of another) has its own buffer, which only grows, so after the first
// evaluation of a run no flow or guard call allocates.
class ScratchFrame {
 public:
  explicit ScratchFrame(std::size_t size) : level_(depth()) {
    auto& buffers = pool();
    if (buffers.size() <= level_) buffers.resize(level_ + 1);
    if (buffers[level_].size() < size) buffers[level_].resize(size);
    data_ = buffers[level_].data();
    ++depth();  // only once the frame exists, so a failed resize leaves the depth intact
  }
  ~ScratchFrame() { --depth(); }
  ScratchFrame(const ScratchFrame&) = delete;
  ScratchFrame& operator=(const ScratchFrame&) = delete;
  double* data() const { return data_; }

 private:
  static std::size_t& depth() {
    thread_local std::size_t d = 0;
    return d;
  }
  static std::vector<std::vector<double>>& pool() {
    thread_local std::vector<std::vector<double>> buffers;
    return buffers;
  }
  std::size_t level_;
  double* data_ = nullptr;
};

struct CouplingData {
  std::vector<Component> components;
  std::vector<std::string> names;
  std::vector<int> state_offset, input_offset, output_offset;
  int external_input_dim = 0;
  int state_dim = 0, input_dim = 0, output_dim = 0;

  // Evaluates the inputs and outputs of components 0..last in order (every component by default);
  // u and y are scratch of input_dim and output_dim entries. The output of the last one is left out
  // unless asked for: only later components read an output, and a flow or guard needs none of them.
  void signals(const std::vector<ModeId>& modes, double t, ConstVectorRef x, ConstVectorRef u_ext, double* u,
               double* y, std::size_t last = std::numeric_limits<std::size_t>::max() - 1,
               bool last_output = false) const {
    const std::size_t end = std::min(components.size(), last + 1);
    for (std::size_t k = 0; k < end; ++k) {
      const HybridAutomaton& ha = components[k].automaton;
      Eigen::Map<Vector> u_k(u + input_offset[k], ha.input_dim());
      if (components[k].input) {
        components[k].input(t, u_ext, ComponentOutputs(y, output_offset, names, k, k), u_k);
      } else if (ha.input_dim() > 0) {
        u_k = u_ext;
      }
      if (ha.output_dim() > 0 && (k + 1 < end || last_output)) {
        Eigen::Map<Vector> y_k(y + output_offset[k], ha.output_dim());
        ha.output(modes[k], t, x.segment(state_offset[k], ha.state_dim()), u_k, y_k);
      }
    }
  }
  // The product flow in product mode `modes`, of components first.. only (the other rows of dx
  // are left as they are).
  void flow(const std::vector<ModeId>& modes, double t, ConstVectorRef x, ConstVectorRef u_ext, VectorRef dx,
            std::size_t first = 0) const {
    ScratchFrame frame(static_cast<std::size_t>(input_dim + output_dim));
    double* u = frame.data();
    signals(modes, t, x, u_ext, u, u + input_dim);
    for (std::size_t k = first; k < modes.size(); ++k) {
      const HybridAutomaton& ha = components[k].automaton;
      Eigen::Map<const Vector> u_k(u + input_offset[k], ha.input_dim());
      ha.mode(modes[k]).flow(t, x.segment(state_offset[k], ha.state_dim()), u_k,
                             dx.segment(state_offset[k], ha.state_dim()));
    }
  }

  // The product Jacobian: component Jacobians on the diagonal, and the wiring terms below it by
  // forward differences in the columns of components whose output a later component reads.
  void jacobian(const std::vector<ModeId>& modes, double t, ConstVectorRef x, ConstVectorRef u_ext, MatrixRef J) const {
    J.setZero();
    {
      ScratchFrame frame(static_cast<std::size_t>(input_dim + output_dim));
      double* u = frame.data();
      signals(modes, t, x, u_ext, u, u + input_dim);
      for (std::size_t k = 0; k < modes.size(); ++k) {
        const HybridAutomaton& ha = components[k].automaton;
        const int o = state_offset[k], n = ha.state_dim();
        Eigen::Map<const Vector> u_k(u + input_offset[k], ha.input_dim());
        ha.mode(modes[k]).jacobian(t, x.segment(o, n), u_k, J.block(o, o, n, n));
      }
    }
    if (first_read_output >= components.size()) return;
    ScratchFrame frame(3 * static_cast<std::size_t>(state_dim));
    Eigen::Map<Vector> xp(frame.data(), state_dim), f0(frame.data() + state_dim, state_dim),
        f1(frame.data() + 2 * state_dim, state_dim);
    xp = x;
    f0.setZero();
    f1.setZero();
    flow(modes, t, x, u_ext, f0, first_read_output + 1);
    const double root_eps = std::sqrt(std::numeric_limits<double>::epsilon());
    for (std::size_t j = first_read_output; j + 1 < components.size(); ++j) {
      if (components[j].automaton.output_dim() == 0) continue;
      const int later = state_offset[j + 1], rows = state_dim - later;
      for (int i = state_offset[j]; i < later; ++i) {
        const double h = root_eps * std::max(1.0, std::abs(x[i]));
        xp[i] = x[i] + h;
        const double dxi = xp[i] - x[i];  // the step actually taken
        flow(modes, t, xp, u_ext, f1, j + 1);  // component j's own rows come from its Jacobian
        J.block(later, i, rows, 1) = (f1.tail(rows) - f0.tail(rows)) / dxi;
        xp[i] = x[i];
      }
    }
  }

  // Components before this one have an output some later component may read through its wiring
  // (components.size(): no component has an input wiring, so there are no wiring terms).
  std::size_t first_read_output = 0;
};

std::string join_modes(const CouplingData& data, const std::vector<ModeId>& modes) {
  std::vector<std::string_view> names;
  for (std::size_t k = 0; k < modes.size(); ++k) names.push_back(data.components[k].automaton.mode(modes[k]).name);
  return product_mode_name(names);
}

}  // namespace

Eigen::Map<const Vector> ComponentOutputs::operator[](std::size_t k) const {
  if (k >= available_)
    throw ModelError(fmt::format(
        "coupling: the input of component '{}' reads the output of component #{}{}, which is not evaluated before it; "
        "order the components so that each reads only earlier ones (a loop through outputs is an algebraic loop)",
        names_.at(reader_), k, k < names_.size() ? fmt::format(" '{}'", names_[k]) : std::string()));
  return Eigen::Map<const Vector>(data_ + offsets_[k], offsets_[k + 1] - offsets_[k]);
}

struct CouplingLayoutAccess {
  static void fill(CouplingLayout& layout, const CouplingData& data) {
    const std::size_t n = data.components.size();
    layout.names_ = data.names;
    layout.total_state_dim_ = data.state_dim;
    layout.stride_.assign(n, 1);
    for (std::size_t k = 0; k < n; ++k) {
      const HybridAutomaton& ha = data.components[k].automaton;
      layout.state_offset_.push_back(data.state_offset[k]);
      layout.state_dim_.push_back(ha.state_dim());
      layout.mode_names_.push_back(ha.mode_names());
      layout.mode_count_.push_back(ha.mode_count());
    }
    for (std::size_t k = n; k-- > 1;) layout.stride_[k - 1] = layout.stride_[k] * layout.mode_count_[k];
  }
};

std::string product_mode_name(std::span<const std::string_view> component_modes) {
  std::string name;
  for (std::size_t k = 0; k < component_modes.size(); ++k) {
    if (k) name += '|';
    name += component_modes[k];
  }
  return name;
}

std::vector<std::string> split_product_mode(const std::string& product_mode) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (std::size_t bar; (bar = product_mode.find('|', start)) != std::string::npos; start = bar + 1)
    parts.push_back(product_mode.substr(start, bar - start));
  parts.push_back(product_mode.substr(start));
  return parts;
}

CoupledAutomaton couple(std::vector<Component> components, int external_input_dim) {
  if (components.empty()) throw ModelError("couple: no components");
  if (external_input_dim < 0) throw ModelError(fmt::format("couple: external_input_dim {} < 0", external_input_dim));
  auto data = std::make_shared<CouplingData>();
  data->external_input_dim = external_input_dim;
  double product_modes = 1.0;
  for (std::size_t k = 0; k < components.size(); ++k) {
    const Component& c = components[k];
    if (c.name.empty()) throw ModelError(fmt::format("couple: component #{} has an empty name", k));
    if (c.name.find('.') != std::string::npos)
      throw ModelError(fmt::format("couple: component name '{}' contains '.', which separates a component from its "
                                   "transition in event labels (\"plant.enter_contact\")",
                                   c.name));
    for (std::size_t j = 0; j < k; ++j)
      if (components[j].name == c.name) throw ModelError(fmt::format("couple: duplicate component name '{}'", c.name));
    const HybridAutomaton& ha = c.automaton;
    if (!c.input && ha.input_dim() > 0 && ha.input_dim() != external_input_dim)
      throw ModelError(fmt::format(
          "couple: component '{}' has {} inputs but no input wiring, and the external input has {} entries", c.name,
          ha.input_dim(), external_input_dim));
    if (!ha.constant_input_reason().empty() && c.input)
      throw ModelError(fmt::format("couple: component '{}' needs a constant input ({}), but its input is wired by a "
                                   "function, whose constancy couple() cannot know; give it the external input "
                                   "(no wiring) and run the product under a constant input",
                                   c.name, ha.constant_input_reason()));
    for (ModeId q = 0; q < ha.mode_count(); ++q)
      if (ha.mode(q).name.find('|') != std::string::npos)
        throw ModelError(fmt::format("couple: mode '{}' of component '{}' contains '|', which separates product modes",
                                     ha.mode(q).name, c.name));
    data->names.push_back(c.name);
    data->state_offset.push_back(data->state_dim);
    data->input_offset.push_back(data->input_dim);
    data->output_offset.push_back(data->output_dim);
    data->state_dim += ha.state_dim();
    data->input_dim += ha.input_dim();
    data->output_dim += ha.output_dim();
    product_modes *= static_cast<double>(ha.mode_count());
  }
  data->output_offset.push_back(data->output_dim);  // end marker for ComponentOutputs
  if (product_modes > 1e5)
    throw ModelError(fmt::format("couple: {:.0f} product modes; at most 100000 are supported", product_modes));
  data->components = std::move(components);
  data->first_read_output = data->components.size();
  for (std::size_t k = 0; k < data->components.size(); ++k)
    if (data->components[k].input) {
      data->first_read_output = 0;  // a wiring may read any earlier output
      break;
    }
  const std::size_t scratch = static_cast<std::size_t>(data->input_dim + data->output_dim);
  const std::size_t n = data->components.size();

  // Enumerate the product modes in mixed radix, the first component varying slowest.
  std::vector<std::vector<ModeId>> tuples(1);
  for (std::size_t k = 0; k < n; ++k) {
    std::vector<std::vector<ModeId>> next;
    for (const auto& prefix : tuples)
      for (ModeId q = 0; q < data->components[k].automaton.mode_count(); ++q) {
        next.push_back(prefix);
        next.back().push_back(q);
      }
    tuples = std::move(next);
  }

  HybridAutomaton::Builder b(data->state_dim, external_input_dim);
  if (data->output_dim > 0) b.set_output(data->output_dim);  // each product mode defines it
  for (const Component& c : data->components)  // unwired: the component reads the external input
    if (!c.automaton.constant_input_reason().empty())
      b.require_constant_input(fmt::format("component '{}': {}", c.name, c.automaton.constant_input_reason()));

  for (const auto& modes : tuples) {
    int invariant_dim = 0;
    for (std::size_t k = 0; k < n; ++k) invariant_dim += data->components[k].automaton.mode(modes[k]).invariant_dim;
    Mode mode{.name = join_modes(*data, modes),
              .flow = [data, modes](double t, ConstVectorRef x, ConstVectorRef u_ext, VectorRef dx) {
                data->flow(modes, t, x, u_ext, dx);
              }};
    bool every_jacobian = true;
    for (std::size_t k = 0; k < n; ++k)
      every_jacobian = every_jacobian && static_cast<bool>(data->components[k].automaton.mode(modes[k]).jacobian);
    if (every_jacobian)
      mode.jacobian = [data, modes](double t, ConstVectorRef x, ConstVectorRef u_ext, MatrixRef J) {
        data->jacobian(modes, t, x, u_ext, J);
      };
    if (invariant_dim > 0) {
      mode.invariant_dim = invariant_dim;
      mode.invariant = [data, modes, scratch](double t, ConstVectorRef x, ConstVectorRef u_ext, VectorRef c) {
        ScratchFrame frame(scratch);
        double* u = frame.data();
        data->signals(modes, t, x, u_ext, u, u + data->input_dim);
        int offset = 0;
        for (std::size_t k = 0; k < modes.size(); ++k) {
          const HybridAutomaton& ha = data->components[k].automaton;
          const Mode& m = ha.mode(modes[k]);
          if (!m.invariant) continue;
          Eigen::Map<const Vector> u_k(u + data->input_offset[k], ha.input_dim());
          m.invariant(t, x.segment(data->state_offset[k], ha.state_dim()), u_k, c.segment(offset, m.invariant_dim));
          offset += m.invariant_dim;
        }
      };
    }
    if (data->output_dim > 0)
      mode.output = [data, modes, scratch](double t, ConstVectorRef x, ConstVectorRef u_ext, VectorRef y_out) {
        ScratchFrame frame(scratch);
        data->signals(modes, t, x, u_ext, frame.data(), frame.data() + data->input_dim,
                      std::numeric_limits<std::size_t>::max() - 1, true);
        y_out = Eigen::Map<const Vector>(frame.data() + data->input_dim, data->output_dim);
      };
    b.add_mode(std::move(mode));

    for (std::size_t k = 0; k < n; ++k) {
      const HybridAutomaton& ha = data->components[k].automaton;
      for (TransitionId id : ha.transitions_from(modes[k])) {
        const Transition& tr = ha.transition(id);
        std::vector<ModeId> target = modes;
        target[k] = ha.transition_target(id);
        const int offset = data->state_offset[k];
        const int dim = ha.state_dim();
        b.add_transition({.name = data->names[k] + '.' + tr.name,  // CouplingLayout::event_label
                          .from = join_modes(*data, modes),
                          .to = join_modes(*data, target),
                          .guard = tr.time_triggered() ? GuardFunction{} : GuardFunction([data, modes, k, id, offset, dim, scratch](double t, ConstVectorRef x,
                                                                              ConstVectorRef u_ext, VectorRef g) {
                            ScratchFrame frame(scratch);
                            double* u = frame.data();
                            data->signals(modes, t, x, u_ext, u, u + data->input_dim, k);
                            const HybridAutomaton& part = data->components[k].automaton;
                            Eigen::Map<const Vector> u_k(u + data->input_offset[k], part.input_dim());
                            part.transition(id).guard(t, x.segment(offset, dim), u_k, g);
                          }),
                          .guard_dim = tr.guard_dim,
                          .direction = tr.direction,
                          .reset = [data, modes, k, id, offset, dim, scratch](double t, ConstVectorRef xm,
                                                                              ConstVectorRef u_ext, VectorRef xp) {
                            xp = xm;
                            const HybridAutomaton& part = data->components[k].automaton;
                            const Transition& own = part.transition(id);
                            if (!own.reset) return;
                            ScratchFrame frame(scratch);
                            double* u = frame.data();
                            data->signals(modes, t, xm, u_ext, u, u + data->input_dim, k);
                            Eigen::Map<const Vector> u_k(u + data->input_offset[k], part.input_dim());
                            own.reset(t, xm.segment(offset, dim), u_k, xp.segment(offset, dim));
                          },
                          .priority = tr.priority,
                          .time_scale = tr.time_scale,
                          .period = tr.period,
                          .phase = tr.phase});
      }
    }
  }
  CouplingLayout layout;
  CouplingLayoutAccess::fill(layout, *data);
  return {b.build(), std::move(layout)};
}

void CouplingLayout::check(std::size_t k) const {
  if (k >= names_.size())
    throw ArgumentError(fmt::format("CouplingLayout: component #{} does not exist (there are {})", k, names_.size()));
}

std::size_t CouplingLayout::index(std::string_view component) const {
  for (std::size_t k = 0; k < names_.size(); ++k)
    if (names_[k] == component) return k;
  std::string known;
  for (const auto& name : names_) known += fmt::format("{}'{}'", known.empty() ? "" : ", ", name);
  throw ArgumentError(fmt::format("CouplingLayout: no component '{}' (components: {})", component, known));
}

Eigen::VectorBlock<const Vector> CouplingLayout::state(const Vector& x, std::size_t k) const {
  check(k);
  if (x.size() != total_state_dim_)
    throw ArgumentError(fmt::format("CouplingLayout: the state has {} entries, the product has {}", x.size(), total_state_dim_));
  return x.segment(state_offset_[k], state_dim_[k]);
}

Eigen::VectorBlock<Vector> CouplingLayout::state(Vector& x, std::size_t k) const {
  check(k);
  if (x.size() != total_state_dim_)
    throw ArgumentError(fmt::format("CouplingLayout: the state has {} entries, the product has {}", x.size(), total_state_dim_));
  return x.segment(state_offset_[k], state_dim_[k]);
}

ModeId CouplingLayout::component_mode(ModeId product, std::size_t k) const {
  check(k);
  std::size_t total = 1;
  for (std::size_t c : mode_count_) total *= c;
  if (product >= total)
    throw ArgumentError(fmt::format("CouplingLayout: product mode {} out of range (there are {})", product, total));
  return (product / stride_[k]) % mode_count_[k];
}

const std::string& CouplingLayout::component_mode_name(ModeId product, std::string_view component) const {
  const std::size_t k = index(component);
  return mode_names_[k][component_mode(product, k)];
}

std::string CouplingLayout::event_label(std::size_t k, std::string_view transition) const {
  check(k);
  return fmt::format("{}.{}", names_[k], transition);
}

std::optional<std::size_t> CouplingLayout::component_of_event_label(std::string_view label) const {
  const std::size_t dot = label.find('.');
  if (dot == std::string_view::npos) return std::nullopt;
  for (std::size_t k = 0; k < names_.size(); ++k)
    if (label.substr(0, dot) == names_[k]) return k;
  return std::nullopt;
}

ModeId CouplingLayout::product_mode(const std::vector<ModeId>& component_modes) const {
  if (component_modes.size() != names_.size())
    throw ArgumentError(fmt::format("CouplingLayout: {} component modes given, the product has {} components",
                                    component_modes.size(), names_.size()));
  ModeId product = 0;
  for (std::size_t k = 0; k < names_.size(); ++k) {
    if (component_modes[k] >= mode_count_[k])
      throw ArgumentError(fmt::format("CouplingLayout: mode {} of component '{}' out of range (it has {})",
                                      component_modes[k], names_[k], mode_count_[k]));
    product += component_modes[k] * stride_[k];
  }
  return product;
}

}  // namespace hysim
