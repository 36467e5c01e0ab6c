// hysim.compare(run, reference): two runs compared by the library's own measures
// (core/run_comparison.hpp): the state error on a time grid, the final state error, and the
// events matched by label and time; hysim.observed_order for a series of step sizes. The runs'
// arcs are rebuilt from the arrays and event records the Python Run holds, so any two runs
// compare, whichever paradigm or model made them, provided their states have the same size.
#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <limits>
#include <string>
#include <vector>

#include "convert.hpp"
#include "hysim/core/errors.hpp"
#include "hysim/core/run_comparison.hpp"

namespace hysim::python {
namespace {

// A HybridArc from a Run's pieces: t, j, mode_id, mode_names, x (rows), the state names and the
// event records (t, j, from, to, guard, x_minus, x_plus by state name).
HybridArc arc_of(const py::dict& run, const char* which) {
  const auto t = run["t"].cast<py::array_t<double, py::array::c_style | py::array::forcecast>>();
  const auto j = run["j"].cast<py::array_t<int, py::array::c_style | py::array::forcecast>>();
  const auto mode = run["mode_id"].cast<py::array_t<int, py::array::c_style | py::array::forcecast>>();
  const auto x = run["x"].cast<py::array_t<double, py::array::c_style | py::array::forcecast>>();
  const auto mode_names = run["mode_names"].cast<std::vector<std::string>>();
  const auto state_names = run["state_names"].cast<std::vector<std::string>>();
  const py::ssize_t n = t.size();
  if (x.ndim() != 2 || x.shape(0) != n || j.size() != n || mode.size() != n)
    throw ArgumentError(fmt::format("compare: the {} run's arrays do not fit together", which));
  const int dim = static_cast<int>(x.shape(1));
  HybridArc arc(mode_names, dim);
  arc.reserve(static_cast<std::size_t>(n), 64);
  for (py::ssize_t i = 0; i < n; ++i) {
    const int m = mode.at(i);
    if (m < 0 || static_cast<std::size_t>(m) >= mode_names.size())
      throw ArgumentError(fmt::format("compare: the {} run's sample {} has mode {} of {}", which, i, m, mode_names.size()));
    arc.add_sample(t.at(i), j.at(i), static_cast<ModeId>(m), Eigen::Map<const Vector>(x.data(i, 0), dim));
  }
  const auto mode_id = [&](const std::string& name) {
    for (std::size_t k = 0; k < mode_names.size(); ++k)
      if (mode_names[k] == name) return static_cast<ModeId>(k);
    throw ArgumentError(fmt::format("compare: the {} run's event names the unknown mode '{}'", which, name));
  };
  Vector minus(dim), plus(dim);
  for (const py::handle& e : run["events"]) {
    const py::dict ev = py::reinterpret_borrow<py::dict>(e);
    const py::dict xm = ev["x_minus"].cast<py::dict>(), xp = ev["x_plus"].cast<py::dict>();
    for (int k = 0; k < dim; ++k) {
      const std::string& s = state_names.at(static_cast<std::size_t>(k));
      minus[k] = xm[s.c_str()].cast<double>();
      plus[k] = xp[s.c_str()].cast<double>();
    }
    const std::size_t label = arc.add_label(ev["guard"].cast<std::string>());
    arc.add_event(ev["t"].cast<double>(), ev["j"].cast<int>(), mode_id(ev["from"].cast<std::string>()), mode_id(ev["to"].cast<std::string>()),
                  label, minus, plus);
  }
  return arc;
}

py::dict compare(const py::dict& run, const py::dict& reference, const std::optional<std::vector<double>>& times, double time_tolerance,
                 double skip_near_events, double event_tolerance) {
  const HybridArc a = arc_of(run, "first"), b = arc_of(reference, "reference");
  if (a.state_dim() != b.state_dim())
    throw ArgumentError(fmt::format("compare: the runs' states have {} and {} entries", a.state_dim(), b.state_dim()));
  if (!(time_tolerance >= 0.0) || !(skip_near_events >= 0.0) || !(event_tolerance > 0.0))
    throw ArgumentError("compare: time_tolerance and skip_near_events must be >= 0, event_tolerance > 0");
  py::dict out;
  out["final_state_error"] = final_state_error(a, b);
  if (times) {
    const StateError e = max_state_error(a, b, *times, {.time_tolerance = time_tolerance, .skip_near_events = skip_near_events});
    out["state_error"] = py::dict(py::arg("max") = e.max, py::arg("at") = e.at, py::arg("compared") = e.compared, py::arg("skipped") = e.skipped);
  }
  const EventMatch m = match_events(a, b, event_tolerance);
  py::list pairs;
  for (const EventPair& p : m.pairs) pairs.append(py::make_tuple(p.run, p.reference, p.gap));
  out["events"] = py::dict(py::arg("pairs") = pairs, py::arg("unmatched_run") = m.unmatched_run,
                           py::arg("unmatched_reference") = m.unmatched_reference, py::arg("max_gap") = m.max_gap,
                           py::arg("same_sequence") = m.same_sequence, py::arg("complete") = m.complete());
  return out;
}

}  // namespace

void bind_compare(py::module_& m) {
  m.def("_compare", &compare, py::arg("run"), py::arg("reference"), py::arg("times"), py::arg("time_tolerance"), py::arg("skip_near_events"),
        py::arg("event_tolerance"));
  m.def(
      "_observed_order",
      [](const std::vector<double>& h, const std::vector<double>& error) {
        if (h.size() != error.size() || h.size() < 2) throw ArgumentError("observed_order: give two or more step sizes and as many errors");
        const ObservedOrder o = observed_order(h, error);
        return py::dict(py::arg("fitted") = o.fitted, py::arg("pairwise") = o.pairwise);
      },
      py::arg("h"), py::arg("error"));
}

}  // namespace hysim::python
