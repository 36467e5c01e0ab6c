// Hybrid automata written in Python (hysim.HybridModel): modes, flows, invariants, guards and
// resets, each either a Python callable f(t, x, u) returning a sequence of numbers, or an affine
// map built from numpy matrices (hysim.Affine(M, c): M x + c), which runs as compiled code and
// never enters the interpreter. The automaton is an ordinary HybridAutomaton, run by the same
// event-driven engine and reported as the catalogue's automata are (runs::start_user_automaton,
// runs::user_automaton_report).
//
// A Python callable costs a round trip into the interpreter per call: the GIL taken, x (and u)
// copied into new numpy arrays (a callable may keep them), the result read back and checked. The
// calls are counted (report "python_calls") so that the cost can be measured
// (benchmarks/python_callables.py).
#include <fmt/format.h>
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "convert.hpp"
#include "hysim/core/crossing_direction.hpp"
#include "hysim/core/errors.hpp"
#include "hysim/core/hybrid_automaton.hpp"
#include "hysim/runs/simulate.hpp"
#include "hysim/solvers/event_driven.hpp"

namespace hysim::python {
namespace {

/// M x + c, from numpy matrices: a flow, guard, invariant or reset that runs as compiled code.
struct Affine {
  Matrix M;
  Vector c;

  static Affine from(const Matrix& M, const std::optional<Vector>& c) {
    if (!M.allFinite()) throw ArgumentError("Affine: M has a non-finite entry");
    Affine a{M, c.value_or(Vector::Zero(M.rows()))};
    if (a.c.size() != M.rows())
      throw ArgumentError(fmt::format("Affine: c has {} entries, M has {} rows", a.c.size(), M.rows()));
    if (!a.c.allFinite()) throw ArgumentError("Affine: c has a non-finite entry");
    return a;
  }
};

struct CallCounter {
  std::atomic<long> calls{0};
};

// The sequence a callable returned, as `out`; ArgumentError saying which function returned what.
void read_result(const py::object& result, VectorRef out, const std::string& what) {
  if (result.is_none()) throw ArgumentError(fmt::format("{} returned None; expected {} numbers", what, out.size()));
  py::array_t<double, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(result);
  } catch (const py::error_already_set&) {
    a = {};
  }
  // A single number stands for a one-component result (a scalar guard, say).
  const bool scalar = a && a.ndim() == 0 && out.size() == 1;
  if (!a || (a.ndim() != 1 && !scalar))
    throw ArgumentError(fmt::format("{} returned {}, not a sequence of {} numbers", what, py::repr(result).cast<std::string>(), out.size()));
  if (a.size() != out.size()) throw ArgumentError(fmt::format("{} returned {} values; expected {}", what, a.size(), out.size()));
  const double* data = a.data();
  for (Eigen::Index k = 0; k < out.size(); ++k) out[k] = data[k];
}

// A function of (t, x, u) -> R^k: an Affine object (compiled) or a Python callable (bridged).
// `what` names it in messages ("the flow of mode 'flight'").
std::function<void(double, ConstVectorRef, ConstVectorRef, VectorRef)> function_of(const py::object& spec, int rows, int state_dim,
                                                                                 const std::string& what,
                                                                                 const std::shared_ptr<CallCounter>& counter) {
  if (py::isinstance<Affine>(spec)) {
    const Affine a = spec.cast<Affine>();
    if (a.M.rows() != rows || a.M.cols() != state_dim)
      throw ArgumentError(fmt::format("{}: Affine M is {} x {}; expected {} x {}", what, a.M.rows(), a.M.cols(), rows, state_dim));
    return [a](double, ConstVectorRef x, ConstVectorRef, VectorRef out) { out.noalias() = a.M * x + a.c; };
  }
  if (!PyCallable_Check(spec.ptr()))
    throw ArgumentError(fmt::format("{}: expected a callable f(t, x, u) or hysim.Affine(M, c), got {}", what,
                                    py::repr(spec).cast<std::string>()));
  std::shared_ptr<py::object> fn = share(spec);
  return [fn, what, counter](double t, ConstVectorRef x, ConstVectorRef u, VectorRef out) {
    py::gil_scoped_acquire gil;
    counter->calls.fetch_add(1, std::memory_order_relaxed);
    py::array_t<double> xa(x.size(), x.data());
    py::array_t<double> ua(u.size(), u.data());
    const py::object result = (*fn)(t, xa, ua);
    read_result(result, out, what);
  };
}

class HybridModel {
 public:
  HybridModel(std::string name, std::vector<std::string> states, std::vector<std::string> units, int input_dim)
      : name_(std::move(name)), input_dim_(input_dim), counter_(std::make_shared<CallCounter>()) {
    if (name_.empty()) throw ArgumentError("HybridModel: the name is empty");
    if (states.empty()) throw ArgumentError("HybridModel: states: give the state's names, at least one");
    if (!units.empty() && units.size() != states.size())
      throw ArgumentError(fmt::format("HybridModel: {} units for {} states", units.size(), states.size()));
    for (std::size_t k = 0; k < states.size(); ++k) {
      if (states[k].empty()) throw ArgumentError(fmt::format("HybridModel: state #{} has an empty name", k + 1));
      for (std::size_t i = 0; i < k; ++i)
        if (states[i] == states[k]) throw ArgumentError(fmt::format("HybridModel: the state name '{}' is given twice", states[k]));
      states_.push_back({states[k], units.empty() ? "" : units[k]});
    }
    if (input_dim < 0) throw ArgumentError(fmt::format("HybridModel: input_dim must be >= 0, got {}", input_dim));
  }

  int state_dim() const { return static_cast<int>(states_.size()); }

  void add_mode(const std::string& mode, const py::object& flow, const py::object& invariant, int invariant_dim) {
    Mode m;
    m.name = mode;
    m.flow = function_of(flow, state_dim(), state_dim(), fmt::format("the flow of mode '{}'", mode), counter_);
    if (!invariant.is_none()) {
      if (py::isinstance<Affine>(invariant)) invariant_dim = static_cast<int>(invariant.cast<Affine>().M.rows());
      if (invariant_dim < 1)
        throw ArgumentError(fmt::format("the invariant of mode '{}': give invariant_dim, its number of components (>= 1)", mode));
      m.invariant = function_of(invariant, invariant_dim, state_dim(), fmt::format("the invariant of mode '{}'", mode), counter_);
      m.invariant_dim = invariant_dim;
    }
    modes_.push_back(std::move(m));
  }

  void add_transition(const std::string& name, const std::string& from, const std::string& to, const py::object& guard, int guard_dim,
                      const std::string& direction, const py::object& reset, int priority) {
    Transition t;
    t.name = name;
    t.from = from;
    t.to = to;
    const auto d = crossing_direction_from_string(direction);
    if (!d) throw ArgumentError(fmt::format("transition '{}': direction '{}' is not rising, falling or either", name, direction));
    t.direction = *d;
    if (py::isinstance<Affine>(guard)) guard_dim = static_cast<int>(guard.cast<Affine>().M.rows());
    if (guard_dim < 1) throw ArgumentError(fmt::format("transition '{}': guard_dim must be >= 1, got {}", name, guard_dim));
    t.guard = function_of(guard, guard_dim, state_dim(), fmt::format("the guard of transition '{}'", name), counter_);
    t.guard_dim = guard_dim;
    if (!reset.is_none()) t.reset = function_of(reset, state_dim(), state_dim(), fmt::format("the reset of transition '{}'", name), counter_);
    t.priority = priority;
    transitions_.push_back(std::move(t));
  }

  HybridAutomaton automaton() const {
    HybridAutomaton::Builder b(state_dim(), input_dim_);
    for (const Mode& m : modes_) b.add_mode(m);
    for (const Transition& t : transitions_) b.add_transition(t);
    return b.build();
  }

  py::dict simulate(const py::object& x0, const py::object& t_end, const std::string& mode, const py::object& u, const py::dict& options,
                    const py::object& progress, double progress_interval_s) {
    const HybridAutomaton ha = automaton();
    counter_->calls = 0;  // the calls that pick the initial mode count too
    runs::UserAutomatonStart start = start_run(ha, x0, t_end, mode, u, options, progress, progress_interval_s);
    HybridArc arc;
    std::optional<EventDrivenSummary> summary;
    {
      py::gil_scoped_release released;
      summary.emplace(simulate_event_driven(ha, start.context, start.options, arc));
    }
    runs::RunReport run = runs::user_automaton_report(ha, name_, states_, start, *summary, start.context, std::move(arc));
    run.extra["python_calls"] = counter_->calls.load();
    return run_dict(run);
  }

  // The checked start of a run of `ha` (this model's automaton): its input, the context at x0 in
  // `mode` (or the one x0 admits) and the solver's options.
  runs::UserAutomatonStart start_run(const HybridAutomaton& ha, const py::object& x0, const py::object& t_end, const std::string& mode,
                                     const py::object& u, const py::dict& options, const py::object& progress,
                                     double progress_interval_s) const {
    if (input_dim_ == 0 && !u.is_none()) throw ArgumentError(fmt::format("u: {} has no input (input_dim 0)", name_));
    if (input_dim_ > 0 && u.is_none()) throw ArgumentError(fmt::format("u: {} has input_dim {}: give its input u", name_, input_dim_));
    auto [input, time_scale] = input_of(u, input_dim_);
    const runs::SimulateInput in = user_run_input(name_, py::none(), t_end, x0, options, "x0, t_end, mode, u, progress");
    return runs::start_user_automaton(ha, name_, states_, in, 1.0, ProgressBridge(progress), progress_interval_s, mode, std::move(input),
                                      time_scale);
  }

  std::string dot() const { return automaton().to_dot(name_); }

  const std::string& name() const { return name_; }
  const std::vector<models::StateVariable>& states() const { return states_; }
  long take_calls() { return counter_->calls.exchange(0); }

 private:
  std::string name_;
  std::vector<models::StateVariable> states_;
  int input_dim_ = 0;
  std::vector<Mode> modes_;
  std::vector<Transition> transitions_;
  std::shared_ptr<CallCounter> counter_;
};

// A persistent run of a HybridModel (model.simulator(...)): an EventDrivenSimulator that keeps
// CVODE's history between advance_to calls, and a state the caller may change between them.
class Simulator {
 public:
  Simulator(HybridModel& model, const py::object& x0, const py::object& t_end, const std::string& mode, const py::object& u,
            const py::dict& options, const py::object& progress, double progress_interval_s)
      : model_(&model), automaton_(model.automaton()),
        start_(model.start_run(automaton_, x0, t_end, mode, u, options, progress, progress_interval_s)),
        simulator_(automaton_, start_.context, start_.options) {}

  py::dict advance_to(double t) {
    model_->take_calls();
    const EventDrivenSummary* s = nullptr;
    {
      py::gil_scoped_release released;
      s = &simulator_.advance_to(t);
    }
    py::dict d;
    d["status"] = std::string(to_string(s->termination));
    d["message"] = s->message;
    d["t"] = simulator_.context().time();
    d["jumps"] = s->jumps;
    d["steps"] = s->steps;
    d["python_calls"] = model_->take_calls();
    return d;
  }

  double t() const { return simulator_.context().time(); }
  Vector x() const { return simulator_.context().state(); }
  std::string mode() const { return automaton_.mode(simulator_.context().mode()).name; }
  int j() const { return simulator_.context().jump_index(); }
  double t_end() const { return simulator_.options().t_end; }

  // A new state (and mode) between calls: the next advance_to restarts CVODE there, as at a jump.
  void set_state(const Vector& x, const std::string& mode) {
    if (x.size() != automaton_.state_dim())
      throw ArgumentError(fmt::format("set_state: {} entries; the state has {}", x.size(), automaton_.state_dim()));
    if (!x.allFinite()) throw ArgumentError("set_state: the state has a non-finite entry");
    Context& ctx = simulator_.mutable_context();
    if (!mode.empty()) ctx.set_mode(automaton_.mode_id(mode));
    ctx.set_state(x);
  }

  py::dict run() const {
    return run_dict(runs::user_automaton_report(automaton_, model_->name(), model_->states(), start_, simulator_.summary(),
                                                simulator_.context(), simulator_.arc()));
  }

 private:
  HybridModel* model_;  // kept alive by the Python object (py::keep_alive)
  HybridAutomaton automaton_;
  runs::UserAutomatonStart start_;
  EventDrivenSimulator simulator_;
};

}  // namespace

void bind_user_automaton(py::module_& m) {
  py::class_<Affine>(m, "Affine")
      .def(py::init(&Affine::from), py::arg("M"), py::arg("c") = py::none())
      .def_readonly("M", &Affine::M)
      .def_readonly("c", &Affine::c);
  py::class_<HybridModel>(m, "HybridModel")
      .def(py::init<std::string, std::vector<std::string>, std::vector<std::string>, int>(), py::arg("name"), py::arg("states"),
           py::arg("units") = std::vector<std::string>{}, py::arg("input_dim") = 0)
      .def_property_readonly("state_dim", &HybridModel::state_dim)
      .def("add_mode", &HybridModel::add_mode, py::arg("name"), py::arg("flow"), py::arg("invariant") = py::none(),
           py::arg("invariant_dim") = 0)
      .def("add_transition", &HybridModel::add_transition, py::arg("name"), py::arg("source"), py::arg("target"), py::arg("guard"),
           py::arg("guard_dim") = 1, py::arg("direction") = "either", py::arg("reset") = py::none(), py::arg("priority") = 0)
      .def("_simulate", &HybridModel::simulate)
      .def("dot", &HybridModel::dot);
  py::class_<Simulator>(m, "Simulator")
      .def(py::init<HybridModel&, const py::object&, const py::object&, const std::string&, const py::object&, const py::dict&, const py::object&,
                    double>(),
           py::keep_alive<1, 2>())
      .def("advance_to", &Simulator::advance_to, py::arg("t"))
      .def_property_readonly("t", &Simulator::t)
      .def_property_readonly("x", &Simulator::x)
      .def_property_readonly("mode", &Simulator::mode)
      .def_property_readonly("j", &Simulator::j)
      .def_property_readonly("t_end", &Simulator::t_end)
      .def("set_state", &Simulator::set_state, py::arg("x"), py::arg("mode") = "")
      .def("_run", &Simulator::run);
}

}  // namespace hysim::python
