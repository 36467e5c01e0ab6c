// The compiled half of the Python package `hysim` (python/hysim/ is the other): the catalogue,
// simulate, observe and design, each a call into hysim::runs, the code the `hysim` command runs, so
// the same arguments give the same numbers and bad ones the same message.
//
// What crosses the boundary: options as text (numbers written with 17 significant digits, so no
// digit is lost and the library's strict parsing applies unchanged), reports as JSON text (the
// Python half reads it with json.loads: the exact keys `hysim ... --json` prints), and the runs'
// arrays as numpy arrays. The GIL is released while a run computes; the run's progress callback
// takes it back every 0.2 s of wall time to look for Ctrl-C and to call the user's callback.
#include <fmt/format.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "convert.hpp"
#include "hysim/core/errors.hpp"
#include "hysim/runs/catalogue_report.hpp"
#include "hysim/runs/design_report.hpp"
#include "hysim/runs/observe_report.hpp"
#include "hysim/runs/simulate.hpp"
#include "hysim/runs/strict_numbers.hpp"

namespace py = pybind11;
using namespace hysim;
using namespace hysim::python;

namespace {

py::dict simulate(const std::string& model, const py::object& solver, const py::object& t_end, const py::dict& params,
                  const py::object& x0, const py::dict& options, const py::object& progress, double progress_interval_s) {
  runs::SimulateInput in;
  in.model = model;
  in.solver = option_text("solver", solver);
  in.t_end = option_text("t_end", t_end);
  for (const auto& [name, value] : params) {
    const std::string key = py::str(name).cast<std::string>();
    in.parameters.push_back(fmt::format("{}={}", key, number_text(key.c_str(), value)));
  }
  if (!x0.is_none()) in.x0 = number_list_text("x0", x0);
  apply_options(in, options, "solver, t_end, params, x0, progress");
  in.samples_wanted = true;
  runs::SimulatePlan plan = runs::plan_simulation(in);
  plan.request.progress = ProgressBridge(progress);
  plan.request.progress_interval_s = progress_interval_s;
  std::optional<runs::RunReport> run;
  {
    py::gil_scoped_release released;
    run.emplace(runs::run_simulation(plan));
  }
  return run_dict(*run);
}

py::dict observe(const std::string& system, const std::string& mode, const py::object& h, const py::object& t_end, const std::string& gains) {
  if (mode != "monolithic" && mode != "sampled") throw ArgumentError(fmt::format("mode: '{}' is neither monolithic nor sampled", mode));
  runs::ObserveRequest request;
  request.system = experiments::paper_system_from_string(system);
  request.integration = mode == "sampled" ? ObserverIntegration::sampled : ObserverIntegration::monolithic;
  if (!h.is_none()) request.h = runs::parse_real("h", *option_text("h", h));
  if (!t_end.is_none()) request.t_end = runs::parse_real("t_end", *option_text("t_end", t_end));
  request.gains = gains;
  request.validate();
  py::dict d;
  if (request.system == runs::PaperSystem::beam) {
    std::optional<runs::BeamOutcome> o;
    {
      py::gil_scoped_release released;
      o.emplace(runs::run_beam(request));
    }
    const PwlExperimentResult& r = o->result;
    d["json"] = runs::beam_json(*o).dump();
    add_observer_arrays(d, r);
    d["y"] = vector_array(r.y_validation);
    d["yhat"] = vector_array(r.yhat_validation);
    d["e_o"] = vector_array(r.e_o);
    d["error_mode"] = r.error_mode;
  } else {
    std::optional<runs::RotorOutcome> o;
    {
      py::gil_scoped_release released;
      o.emplace(runs::run_rotor(request));
    }
    const LureExperimentResult& r = o->result;
    d["json"] = runs::rotor_json(*o).dump();
    add_observer_arrays(d, r);
  }
  return d;
}

py::dict design(const std::string& system, const py::object& objective, const py::object& mu, const py::object& nu, const py::object& kappa,
                const py::object& gain_bound, bool verify_paper, const std::string& loop_slope, const py::object& modes, bool full,
                bool physical, const py::object& gain_weight) {
  runs::DesignRequest request;
  request.system = system;
  if (!objective.is_none()) {
    request.objective = *option_text("objective", objective);
    request.objective_given = true;
  }
  auto number = [](const char* name, const py::object& v) -> std::optional<double> {
    if (v.is_none()) return std::nullopt;
    return runs::parse_real(name, number_text(name, v));
  };
  request.mu = number("mu", mu);
  request.nu = number("nu", nu);
  request.kappa = number("kappa", kappa);
  request.gain_bound = number("gain_bound", gain_bound);
  request.verify_paper = verify_paper;
  request.loop_slope = loop_slope;
  if (!modes.is_none()) {
    const double m = runs::parse_real("modes", number_text("modes", modes));
    if (m != std::floor(m) || std::abs(m) > 1e6) throw ArgumentError(fmt::format("modes: {} is not a whole number of modes", m));
    request.modes = static_cast<int>(m);
  }
  request.full = full;
  request.physical = physical;
  request.gain_weight = number("gain_weight", gain_weight);
  std::optional<runs::DesignOutcome> d;
  {
    py::gil_scoped_release released;
    d.emplace(runs::design_observer(request));
  }
  py::dict out;
  out["json"] = d->json.dump();
  out["text"] = d->text;
  out["feasible"] = d->feasible;
  return out;
}

}  // namespace

namespace hysim::python {
void bind_user_automaton(py::module_& m);
void bind_user_inclusion(py::module_& m);
void bind_compare(py::module_& m);
void bind_user_pwl(py::module_& m);
void bind_user_mechanics(py::module_& m);
}

PYBIND11_MODULE(_hysim, m) {
  m.doc() = "hysim's compiled core: see the package hysim for the documented interface";
  // The library's errors as Python exceptions with its messages: bad input is a ValueError
  // subclass (hysim.ArgumentError), a model the library refuses hysim.ModelError.
  static py::exception<ArgumentError> argument_error(m, "ArgumentError", PyExc_ValueError);
  static py::exception<ModelError> model_error(m, "ModelError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ArgumentError& e) {
      argument_error(e.what());
    } catch (const ModelError& e) {
      model_error(e.what());
    }
  });
  bind_user_automaton(m);
  bind_user_inclusion(m);
  bind_compare(m);
  bind_user_pwl(m);
  bind_user_mechanics(m);
  m.def("catalogue_json", [] { return runs::catalogue_json().dump(); }, "The catalogue's models as JSON text");
  m.def("simulate", &simulate, py::arg("model"), py::arg("solver"), py::arg("t_end"), py::arg("params"), py::arg("x0"), py::arg("options"),
        py::arg("progress"), py::arg("progress_interval_s"));
  m.def("observe", &observe, py::arg("system"), py::arg("mode"), py::arg("h"), py::arg("t_end"), py::arg("gains"));
  m.def("design", &design, py::arg("system"), py::arg("objective"), py::arg("mu"), py::arg("nu"), py::arg("kappa"), py::arg("gain_bound"),
        py::arg("verify_paper"), py::arg("loop_slope"), py::arg("modes"), py::arg("full"), py::arg("physical"), py::arg("gain_weight"));
}
