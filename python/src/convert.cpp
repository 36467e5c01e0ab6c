#include "convert.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "hysim/core/errors.hpp"
#include "hysim/core/input.hpp"
#include "hysim/runs/simulate.hpp"

namespace hysim::python {

// A Python number or string as the text the library parses; None stays absent.
std::optional<std::string> option_text(const char* name, const py::object& value) {
  if (value.is_none()) return std::nullopt;
  if (py::isinstance<py::bool_>(value)) throw ArgumentError(fmt::format("{}: a number or a word, not True/False", name));
  if (py::isinstance<py::int_>(value)) return py::str(value).cast<std::string>();
  if (py::isinstance<py::float_>(value)) return fmt::format("{:.17g}", value.cast<double>());
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  throw ArgumentError(fmt::format("{}: expected a number or a string, got a {}", name, py::str(value.get_type().attr("__name__")).cast<std::string>()));
}

std::string number_text(const char* name, const py::handle& value) {
  if (py::isinstance<py::bool_>(value) || !(py::isinstance<py::int_>(value) || py::isinstance<py::float_>(value)))
    throw ArgumentError(fmt::format("{}: expected numbers, got a {}", name, py::str(value.get_type().attr("__name__")).cast<std::string>()));
  return fmt::format("{:.17g}", value.cast<double>());
}

// Calls into Python from a running solver: every call takes the GIL, checks for a pending signal
// (Ctrl-C raises KeyboardInterrupt there) and calls the user's progress(t, events, steps). An
// exception thrown here ends the run, and the binding re-raises it.
std::shared_ptr<py::object> share(py::object o) {
  return std::shared_ptr<py::object>(new py::object(std::move(o)), [](py::object* p) {
    py::gil_scoped_acquire gil;
    delete p;
  });
}

ProgressBridge::ProgressBridge(py::object user_callback) : user(share(std::move(user_callback))) {}

void ProgressBridge::operator()(double t, long events, long steps) const {
  py::gil_scoped_acquire gil;
  if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  if (!user->is_none()) (*user)(t, events, steps);
}

py::array_t<double> vector_array(const std::vector<double>& v) { return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data()); }

py::array_t<double> rows_array(const std::vector<Vector>& rows) {
  const py::ssize_t n = static_cast<py::ssize_t>(rows.size());
  const py::ssize_t m = rows.empty() ? 0 : static_cast<py::ssize_t>(rows.front().size());
  py::array_t<double> a({n, m});
  auto w = a.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i)
    for (py::ssize_t k = 0; k < m; ++k) w(i, k) = rows[static_cast<std::size_t>(i)][k];
  return a;
}

// The arc's samples: t, j, mode (index into mode_names), x (one row per sample).
py::dict arc_arrays(const HybridArc& arc) {
  const py::ssize_t n = static_cast<py::ssize_t>(arc.size());
  const py::ssize_t m = arc.state_dim();
  py::array_t<double> t(n), x({n, m});
  py::array_t<int> j(n), mode(n);
  auto tw = t.mutable_unchecked<1>();
  auto jw = j.mutable_unchecked<1>();
  auto mw = mode.mutable_unchecked<1>();
  auto xw = x.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i) {
    const auto s = static_cast<std::size_t>(i);
    tw(i) = arc.time(s);
    jw(i) = arc.jump_index(s);
    mw(i) = static_cast<int>(arc.mode(s));
    const auto xi = arc.state(s);
    for (py::ssize_t k = 0; k < m; ++k) xw(i, k) = xi[k];
  }
  py::dict d;
  d["t"] = t;
  d["j"] = j;
  d["mode_id"] = mode;
  d["mode_names"] = arc.mode_names();
  d["x"] = x;
  return d;
}

std::string number_list_text(const char* name, const py::handle& values) {
  if (py::isinstance<py::str>(values)) throw ArgumentError(fmt::format("{}: expected a sequence of numbers, got a str", name));
  std::string text;
  for (const py::handle& v : py::iter(values)) {
    if (!text.empty()) text += ',';
    text += number_text(name, v);
  }
  return text;
}

void apply_options(runs::SimulateInput& in, const py::dict& options, const char* named) {
  // The keywords by their command-line names.
  const std::vector<std::pair<const char*, std::optional<std::string> runs::SimulateInput::*>> known = {
      {"rtol", &runs::SimulateInput::rtol},         {"atol", &runs::SimulateInput::atol},
      {"method", &runs::SimulateInput::method},     {"h", &runs::SimulateInput::h},
      {"theta", &runs::SimulateInput::theta},       {"gamma", &runs::SimulateInput::gamma},
      {"law", &runs::SimulateInput::law},           {"output_interval", &runs::SimulateInput::output_interval},
      {"max_jumps", &runs::SimulateInput::max_jumps}, {"max_steps", &runs::SimulateInput::max_steps},
      {"max_held_contacts", &runs::SimulateInput::max_held_contacts}};
  for (const auto& [name, value] : options) {
    const std::string key = py::str(name).cast<std::string>();
    bool found = false;
    for (const auto& [known_name, field] : known)
      if (key == known_name) {
        in.*field = option_text(known_name, py::reinterpret_borrow<py::object>(value));
        found = true;
      }
    if (!found) {
      std::string names = named;
      for (const auto& k : known) names += fmt::format(", {}", k.first);
      throw ArgumentError(fmt::format("simulate() got an unknown option '{}' (options: {})", key, names));
    }
  }
}

runs::SimulateInput user_run_input(const std::string& model, const py::object& solver, const py::object& t_end, const py::object& x0,
                                   const py::dict& options, const char* named) {
  runs::SimulateInput in;
  in.model = model;
  in.solver = option_text("solver", solver);
  in.t_end = option_text("t_end", t_end);
  if (!x0.is_none()) in.x0 = number_list_text("x0", x0);
  apply_options(in, options, named);
  in.samples_wanted = true;
  return in;
}

ObserverIntegration checked_observer_run(int n, const Vector& x0, const Vector& xhat0, double t_end, const std::string& integration, double h) {
  if (x0.size() != n || xhat0.size() != n)
    throw ArgumentError(fmt::format("observe: x0 has {} and xhat0 {} entries; the state has {}", x0.size(), xhat0.size(), n));
  if (!x0.allFinite() || !xhat0.allFinite()) throw ArgumentError("observe: x0 and xhat0 must be finite");
  if (!(t_end > 0.0) || !std::isfinite(t_end)) throw ArgumentError(fmt::format("observe: t_end must be > 0, got {}", t_end));
  if (!(h > 0.0) || !(h <= t_end)) throw ArgumentError(fmt::format("observe: h must be in (0, t_end], got {}", h));
  if (integration != "monolithic" && integration != "sampled")
    throw ArgumentError(fmt::format("observe: integration '{}' is neither monolithic nor sampled", integration));
  return integration == "sampled" ? ObserverIntegration::sampled : ObserverIntegration::monolithic;
}

std::pair<InputSignal, double> input_of(const py::object& u, int m) {
  if (u.is_none()) return {InputSignal{}, 0.0};
  if (py::isinstance<Sine>(u)) {
    const Sine s = u.cast<Sine>();
    if (s.amplitude.size() != m) throw ArgumentError(fmt::format("u: the sine has {} amplitudes; B has {} columns", s.amplitude.size(), m));
    if (!(s.frequency_hz > 0.0) || !std::isfinite(s.frequency_hz) || !s.amplitude.allFinite() || !std::isfinite(s.phase))
      throw ArgumentError("u: the sine needs finite amplitudes and phase and a frequency > 0");
    const double omega = 2.0 * std::numbers::pi * s.frequency_hz;
    return {[s, omega](double t, VectorRef out) { out = s.amplitude * std::sin(omega * t + s.phase); }, 1.0 / omega};
  }
  if (PyCallable_Check(u.ptr())) {
    std::shared_ptr<py::object> fn = share(u);
    return {[fn, m](double t, VectorRef out) {
              py::gil_scoped_acquire gil;
              const py::object r = (*fn)(t);
              const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(r);
              if (!a || a.size() != m) throw ArgumentError(fmt::format("u(t) returned {}; expected {} numbers", py::repr(r).cast<std::string>(), m));
              for (int k = 0; k < m; ++k) out[k] = a.data()[k];
            },
            0.0};
  }
  const Vector c = u.cast<Vector>();
  if (c.size() != m) throw ArgumentError(fmt::format("u: {} entries; B has {} columns", c.size(), m));
  if (!c.allFinite()) throw ArgumentError("u: a non-finite entry");
  return {constant_input(c), 0.0};
}


py::dict run_dict(const runs::RunReport& run) {
  py::dict d = arc_arrays(run.arc);
  d["json"] = runs::run_json(run).dump();
  std::vector<std::string> names;
  for (const auto& s : run.states) names.push_back(s.name);
  d["state_names"] = names;
  d["text"] = runs::run_text(run);
  d["usable"] = run.usable;
  return d;
}

}  // namespace hysim::python
