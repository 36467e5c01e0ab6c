#pragma once
// What the module's files share: Python values as the text the library parses, the progress
// bridge (GIL, Ctrl-C, the user's callback) and the runs' arrays as numpy arrays.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <memory>
#include <optional>
#include <utility>
#include <string>
#include <vector>

#include "hysim/core/hybrid_arc.hpp"
#include "hysim/core/input.hpp"
#include "hysim/runs/run_report.hpp"
#include "hysim/observers/observer_experiment.hpp"
#include "hysim/runs/simulate.hpp"

namespace hysim::python {

namespace py = pybind11;

/// A Python number or string as the text the library parses (numbers with 17 significant
/// digits); None stays absent. ArgumentError naming `name` for anything else (True/False too).
std::optional<std::string> option_text(const char* name, const py::object& value);
/// A Python int or float as text; ArgumentError naming `name` otherwise.
std::string number_text(const char* name, const py::handle& value);
/// A sequence of numbers as "a,b,..." (the --x0 form).
std::string number_list_text(const char* name, const py::handle& values);

/// The keywords of a run (rtol, h, max_jumps, ...: the command's options without dashes) into
/// `in`; ArgumentError for one it does not know, listing `named` (the call's own arguments) and them.
void apply_options(runs::SimulateInput& in, const py::dict& options, const char* named);

/// The input of a run of a user's model: model name, solver, t_end and x0 as given (None: not
/// given), the other keywords by apply_options(named), samples wanted (Python returns the arrays).
runs::SimulateInput user_run_input(const std::string& model, const py::object& solver, const py::object& t_end, const py::object& x0,
                                   const py::dict& options, const char* named);

/// The arguments of a plant-and-observer run of a user's model, checked: sizes of x0 and xhat0
/// against the state's n, t_end > 0, h in (0, t_end], integration "monolithic" or "sampled".
ObserverIntegration checked_observer_run(int n, const Vector& x0, const Vector& xhat0, double t_end, const std::string& integration, double h);

/// Calls into Python from a running solver: every call takes the GIL, checks for a pending signal
/// (Ctrl-C raises KeyboardInterrupt there) and calls the user's progress(t, events, steps). An
/// exception thrown here ends the run, and the binding re-raises it.
struct ProgressBridge {
  explicit ProgressBridge(py::object user_callback);
  void operator()(double t, long events, long steps) const;

 private:
  std::shared_ptr<py::object> user;  ///< None or a callable; copies of the bridge never touch its reference count
};

/// A Python object that C++ copies may share without the GIL (solvers copy their callbacks while
/// the GIL is released): the reference is counted by the shared_ptr, and released with the GIL held.
std::shared_ptr<py::object> share(py::object o);

py::array_t<double> vector_array(const std::vector<double>& v);
py::array_t<double> rows_array(const std::vector<Vector>& rows);
/// The arc's samples: t, j, mode_id (index into mode_names), mode_names, x (one row per sample).
py::dict arc_arrays(const HybridArc& arc);
/// The settings every observer experiment (PwlExperiment, LureExperiment) takes alike: initial
/// states, end time, integration, step, and the certified bound (prefactor, rate) when there is one.
template <class Experiment>
void set_observer_run(Experiment& e, const Vector& x0, const Vector& xhat0, double t_end, ObserverIntegration how, double h,
                      const std::optional<std::pair<double, double>>& bound) {
  e.x0 = x0;
  e.xhat0 = xhat0;
  e.t_end = t_end;
  e.integration = how;
  e.h = h;
  if (bound) e.bound = ExponentialBound{.prefactor = bound->first, .rate = bound->second, .formula = "the design's certificate"};
}

/// u(t) = amplitude sin(2 pi frequency_hz t + phase), compiled (hysim.Sine).
struct Sine {
  Vector amplitude;
  double frequency_hz = 0.0;
  double phase = 0.0;
};

/// A model's input as an InputSignal and its time scale: None (u = 0), a constant sequence, a Sine,
/// or a Python callable u(t) -> sequence (a call into the interpreter per evaluation). m: its size.
std::pair<InputSignal, double> input_of(const py::object& u, int m);

/// The arrays every observer run has (t, x, xhat, error_norm_sq and the bound at each sample), into d.
template <class Result>
void add_observer_arrays(py::dict& d, const Result& r) {
  d["t"] = vector_array(r.t);
  d["x"] = rows_array(r.x);
  d["xhat"] = rows_array(r.xhat);
  d["error_norm_sq"] = vector_array(r.error_norm_sq);
  d["bound"] = vector_array(r.bound);
}

/// A run as the package's Run reads it: the arc's arrays, json, text, state_names, usable.
py::dict run_dict(const runs::RunReport& run);

}  // namespace hysim::python
