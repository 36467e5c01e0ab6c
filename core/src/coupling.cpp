#include "hysim/core/coupling.hpp"

#include <fmt/format.h>

#include <algorithm>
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
  // u and y are scratch of input_dim and output_dim entries.
  void signals(const std::vector<ModeId>& modes, double t, ConstVectorRef x, ConstVectorRef u_ext, double* u,
               double* y, std::size_t last = std::numeric_limits<std::size_t>::max() - 1) const {
    const std::size_t end = std::min(components.size(), last + 1);
    for (std::size_t k = 0; k < end; ++k) {
      const HybridAutomaton& ha = components[k].automaton;
      Eigen::Map<Vector> u_k(u + input_offset[k], ha.input_dim());
      if (components[k].input) {
        components[k].input(t, u_ext, ComponentOutputs(y, output_offset, names, k, k), u_k);
      } else if (ha.input_dim() > 0) {
        u_k = u_ext;
      }
      if (ha.output_dim() > 0) {
        Eigen::Map<Vector> y_k(y + output_offset[k], ha.output_dim());
        ha.output(modes[k], t, x.segment(state_offset[k], ha.state_dim()), u_k, y_k);
      }
    }
  }
};

std::string join_modes(const CouplingData& data, const std::vector<ModeId>& modes) {
  std::string name;
  for (std::size_t k = 0; k < modes.size(); ++k)
    name += (k ? "|" : "") + data.components[k].automaton.mode(modes[k]).name;
  return name;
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

std::vector<std::string> split_product_mode(const std::string& product_mode) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (std::size_t bar; (bar = product_mode.find('|', start)) != std::string::npos; start = bar + 1)
    parts.push_back(product_mode.substr(start, bar - start));
  parts.push_back(product_mode.substr(start));
  return parts;
}

HybridAutomaton couple(std::vector<Component> components, int external_input_dim) {
  if (components.empty()) throw ModelError("couple: no components");
  if (external_input_dim < 0) throw ModelError(fmt::format("couple: external_input_dim {} < 0", external_input_dim));
  auto data = std::make_shared<CouplingData>();
  data->external_input_dim = external_input_dim;
  double product_modes = 1.0;
  for (std::size_t k = 0; k < components.size(); ++k) {
    const Component& c = components[k];
    if (c.name.empty()) throw ModelError(fmt::format("couple: component #{} has an empty name", k));
    for (std::size_t j = 0; j < k; ++j)
      if (components[j].name == c.name) throw ModelError(fmt::format("couple: duplicate component name '{}'", c.name));
    const HybridAutomaton& ha = c.automaton;
    if (!c.input && ha.input_dim() > 0 && ha.input_dim() != external_input_dim)
      throw ModelError(fmt::format(
          "couple: component '{}' has {} inputs but no input wiring, and the external input has {} entries", c.name,
          ha.input_dim(), external_input_dim));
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

  for (const auto& modes : tuples) {
    int invariant_dim = 0;
    for (std::size_t k = 0; k < n; ++k) invariant_dim += data->components[k].automaton.mode(modes[k]).invariant_dim;
    Mode mode{.name = join_modes(*data, modes),
              .flow = [data, modes, scratch](double t, ConstVectorRef x, ConstVectorRef u_ext, VectorRef dx) {
                ScratchFrame frame(scratch);
                double* u = frame.data();
                double* y = u + data->input_dim;
                data->signals(modes, t, x, u_ext, u, y);
                for (std::size_t k = 0; k < modes.size(); ++k) {
                  const HybridAutomaton& ha = data->components[k].automaton;
                  Eigen::Map<const Vector> u_k(u + data->input_offset[k], ha.input_dim());
                  ha.mode(modes[k]).flow(t, x.segment(data->state_offset[k], ha.state_dim()), u_k,
                                         dx.segment(data->state_offset[k], ha.state_dim()));
                }
              }};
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
        data->signals(modes, t, x, u_ext, frame.data(), frame.data() + data->input_dim);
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
        b.add_transition({.name = data->names[k] + "." + tr.name,
                          .from = join_modes(*data, modes),
                          .to = join_modes(*data, target),
                          .guard = tr.time_triggered() ? GuardFunction{} : GuardFunction([data, modes, k, id, offset, dim, scratch](double t, ConstVectorRef x,
                                                                              ConstVectorRef u_ext, VectorRef g) {
                            ScratchFrame frame(scratch);
                            double* u = frame.data();
                            data->signals(modes, t, x, u_ext, u, u + data->input_dim, k);
                            const HybridAutomaton& ha = data->components[k].automaton;
                            Eigen::Map<const Vector> u_k(u + data->input_offset[k], ha.input_dim());
                            ha.transition(id).guard(t, x.segment(offset, dim), u_k, g);
                          }),
                          .guard_dim = tr.guard_dim,
                          .direction = tr.direction,
                          .reset = [data, modes, k, id, offset, dim, scratch](double t, ConstVectorRef xm,
                                                                              ConstVectorRef u_ext, VectorRef xp) {
                            xp = xm;
                            const HybridAutomaton& ha = data->components[k].automaton;
                            const Transition& own = ha.transition(id);
                            if (!own.reset) return;
                            ScratchFrame frame(scratch);
                            double* u = frame.data();
                            data->signals(modes, t, xm, u_ext, u, u + data->input_dim, k);
                            Eigen::Map<const Vector> u_k(u + data->input_offset[k], ha.input_dim());
                            own.reset(t, xm.segment(offset, dim), u_k, xp.segment(offset, dim));
                          },
                          .priority = tr.priority,
                          .time_scale = tr.time_scale,
                          .period = tr.period,
                          .phase = tr.phase});
      }
    }
  }
  return b.build();
}

}  // namespace hysim
