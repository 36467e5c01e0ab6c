#include "hysim/core/hybrid_automaton.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <boost/graph/graphviz.hpp>
#include <numeric>
#include <sstream>

#include "hysim/core/context.hpp"
#include "hysim/core/errors.hpp"

namespace hysim {
namespace {

std::uint64_t next_automaton_id() {
  static std::atomic<std::uint64_t> counter{1};
  return counter++;
}

std::string quoted_names(const std::vector<Mode>& modes) {
  std::string out;
  for (const auto& m : modes) out += fmt::format("{}'{}'", out.empty() ? "" : ", ", m.name);
  return out;
}

// DOT identifiers are quoted, so only quotes and backslashes need escaping.
std::string dot_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out;
}

}  // namespace

HybridAutomaton::Builder::Builder(int state_dim, int input_dim) : state_dim_(state_dim), input_dim_(input_dim) {
  if (state_dim < 1) throw ModelError(fmt::format("HybridAutomaton: state_dim must be >= 1, got {}", state_dim));
  if (input_dim < 0) throw ModelError(fmt::format("HybridAutomaton: input_dim must be >= 0, got {}", input_dim));
}

HybridAutomaton::Builder& HybridAutomaton::Builder::add_mode(Mode mode) {
  modes_.push_back(std::move(mode));
  return *this;
}

HybridAutomaton::Builder& HybridAutomaton::Builder::add_transition(Transition transition) {
  transitions_.push_back(std::move(transition));
  return *this;
}

HybridAutomaton::Builder& HybridAutomaton::Builder::set_output(int output_dim, OutputFunction output) {
  if (output_dim < 1) throw ModelError(fmt::format("HybridAutomaton: output_dim must be >= 1, got {}", output_dim));
  output_dim_ = output_dim;
  common_output_ = std::move(output);
  return *this;
}

HybridAutomaton::Builder& HybridAutomaton::Builder::require_constant_input(std::string reason) {
  if (reason.empty()) throw ModelError("HybridAutomaton: require_constant_input needs a reason (the refusal's message)");
  constant_input_reason_ = std::move(reason);
  return *this;
}

HybridAutomaton HybridAutomaton::Builder::build() const {
  if (modes_.empty()) throw ModelError("HybridAutomaton: no modes; add at least one with add_mode()");

  HybridAutomaton ha;
  ha.state_dim_ = state_dim_;
  ha.input_dim_ = input_dim_;
  ha.output_dim_ = output_dim_;
  ha.common_output_ = common_output_;
  ha.constant_input_reason_ = constant_input_reason_;
  ha.modes_ = modes_;
  ha.transitions_ = transitions_;
  ha.id_ = next_automaton_id();

  for (std::size_t i = 0; i < modes_.size(); ++i) {
    const Mode& m = modes_[i];
    if (m.name.empty()) throw ModelError(fmt::format("HybridAutomaton: mode #{} has an empty name", i));
    for (std::size_t k = 0; k < i; ++k)
      if (modes_[k].name == m.name) throw ModelError(fmt::format("HybridAutomaton: duplicate mode name '{}'", m.name));
    if (!m.flow) throw ModelError(fmt::format("HybridAutomaton: mode '{}' has no flow", m.name));
    if (m.invariant_dim < 0)
      throw ModelError(fmt::format("HybridAutomaton: mode '{}' has invariant_dim {} < 0", m.name, m.invariant_dim));
    if (m.invariant_dim > 0 && !m.invariant)
      throw ModelError(fmt::format("HybridAutomaton: mode '{}' has invariant_dim {} but no invariant function", m.name,
                                   m.invariant_dim));
    if (m.invariant && m.invariant_dim == 0)
      throw ModelError(fmt::format("HybridAutomaton: mode '{}' has an invariant function but invariant_dim 0", m.name));
    if (m.output && output_dim_ == 0)
      throw ModelError(fmt::format(
          "HybridAutomaton: mode '{}' has an output function but the automaton has no output dimension; call "
          "set_output() first",
          m.name));
    if (output_dim_ > 0 && !m.output && !common_output_)
      throw ModelError(fmt::format(
          "HybridAutomaton: mode '{}' has no output and the automaton has no common output function", m.name));
  }

  auto find_mode = [&](const std::string& name, const Transition& t, const char* role) -> ModeId {
    for (ModeId q = 0; q < modes_.size(); ++q)
      if (modes_[q].name == name) return q;
    throw ModelError(fmt::format("HybridAutomaton: transition '{}' has unknown {} mode '{}' (modes: {})", t.name, role,
                                 name, quoted_names(modes_)));
  };

  ha.outgoing_.assign(modes_.size(), {});
  ha.guard_dims_.assign(modes_.size(), 0);
  for (std::size_t i = 0; i < transitions_.size(); ++i) {
    const Transition& t = transitions_[i];
    if (t.name.empty()) throw ModelError(fmt::format("HybridAutomaton: transition #{} has an empty name", i));
    const ModeId from = find_mode(t.from, t, "source");
    const ModeId to = find_mode(t.to, t, "target");
    if (t.time_triggered()) {
      if (t.guard)
        throw ModelError(fmt::format("HybridAutomaton: transition '{}' is time-triggered (period > 0) and has a guard", t.name));
      if (!std::isfinite(t.period) || !std::isfinite(t.phase))
        throw ModelError(fmt::format("HybridAutomaton: transition '{}' has period {} / phase {}; both must be finite",
                                     t.name, t.period, t.phase));
    } else if (!t.guard) {
      throw ModelError(fmt::format("HybridAutomaton: transition '{}' has no guard", t.name));
    }
    if (!(t.time_scale >= 0.0) || !std::isfinite(t.time_scale))
      throw ModelError(fmt::format("HybridAutomaton: transition '{}' has time_scale {}; it must be 0 or positive and finite",
                                   t.name, t.time_scale));
    if (t.guard_dim < 1)
      throw ModelError(fmt::format("HybridAutomaton: transition '{}' has guard_dim {} < 1", t.name, t.guard_dim));
    ha.sources_.push_back(from);
    ha.targets_.push_back(to);
    ha.outgoing_[from].push_back(i);
    ha.guard_dims_[from] += t.guard_dim;
  }
  for (auto& out : ha.outgoing_)
    std::stable_sort(out.begin(), out.end(), [&](TransitionId a, TransitionId b) {
      return transitions_[a].priority > transitions_[b].priority;
    });
  ha.max_guard_dim_ = ha.guard_dims_.empty() ? 0 : *std::max_element(ha.guard_dims_.begin(), ha.guard_dims_.end());

  for (const Mode& m : modes_) boost::add_vertex(ModeVertex{m.name}, ha.graph_);
  for (std::size_t i = 0; i < transitions_.size(); ++i)
    boost::add_edge(ha.sources_[i], ha.targets_[i], TransitionEdge{transitions_[i].name, transitions_[i].direction, i},
                    ha.graph_);
  return ha;
}

ModeId HybridAutomaton::mode_id(std::string_view name) const {
  for (ModeId q = 0; q < modes_.size(); ++q)
    if (modes_[q].name == name) return q;
  throw ModelError(fmt::format("HybridAutomaton: unknown mode '{}' (modes: {})", name, quoted_names(modes_)));
}

std::vector<std::string> HybridAutomaton::mode_names() const {
  std::vector<std::string> names;
  names.reserve(modes_.size());
  for (const auto& m : modes_) names.push_back(m.name);
  return names;
}

std::string HybridAutomaton::to_dot(std::string_view graph_name) const {
  std::ostringstream out;
  auto vertex_writer = [&](std::ostream& os, std::size_t v) { os << "[label=\"" << dot_escape(graph_[v].name) << "\"]"; };
  auto edge_writer = [&](std::ostream& os, const ModeGraph::edge_descriptor& e) {
    os << "[label=\"" << dot_escape(graph_[e].guard) << " (" << to_string(graph_[e].direction) << ")\"]";
  };
  auto graph_writer = [&](std::ostream& os) { os << "label=\"" << dot_escape(std::string(graph_name)) << "\";\n"; };
  boost::write_graphviz(out, graph_, vertex_writer, edge_writer, graph_writer);
  return out.str();
}

void HybridAutomaton::output(ModeId mode, double t, ConstVectorRef x, ConstVectorRef u, VectorRef y) const {
  const Mode& m = modes_.at(mode);
  if (m.output) return m.output(t, x, u, y);
  if (common_output_) return common_output_(t, x, u, y);
  throw ModelError(fmt::format("HybridAutomaton: mode '{}' has no output (call Builder::set_output())", m.name));
}

void HybridAutomaton::check_input(const InputSignal& input, std::string_view caller) const {
  if (!constant_input_reason_.empty() && !is_constant_input(input))
    throw ArgumentError(fmt::format("{}: this automaton needs a constant input: {}", caller, constant_input_reason_));
}

Context HybridAutomaton::make_context(std::string_view mode, const Vector& x0, double t0, InputSignal input,
                                      double input_time_scale) const {
  check_input(input, "make_context");
  const ModeId q = mode_id(mode);
  Context ctx(id_, modes_.size(), input_dim_, q, Vector::Zero(state_dim_), t0);
  ctx.set_state(x0);
  ctx.set_time(t0);
  ctx.set_input(std::move(input), input_time_scale);
  const Mode& m = modes_[q];
  if (m.invariant) {
    Vector u(input_dim_), c(m.invariant_dim);
    ctx.evaluate_input(t0, u);
    m.invariant(t0, x0, u, c);
    for (int i = 0; i < m.invariant_dim; ++i)
      if (!(c[i] >= -kInitialInvariantTolerance))
        throw ArgumentError(fmt::format(
            "make_context: x0 is outside the invariant of mode '{}' at t0 = {} (component {} = {:.6g} < 0); a run "
            "there would follow the wrong dynamics (make_context(x0) picks the mode from the state)",
            m.name, t0, i, c[i]));
  }
  return ctx;
}

Context HybridAutomaton::make_context(const Vector& x0, double t0, InputSignal input, double input_time_scale) const {
  if (x0.size() != state_dim_)
    throw ArgumentError(fmt::format("make_context: x0 has {} entries but the automaton's state_dim is {}", x0.size(), state_dim_));
  check_input(input, "make_context");
  const ModeId q = initial_mode(t0, x0, input);
  return make_context(modes_[q].name, x0, t0, std::move(input), input_time_scale);
}

}  // namespace hysim
