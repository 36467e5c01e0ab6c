// Piecewise-linear plants written in Python (hysim.PwlSystem) and their switched observer (2):
// the LMI design (4a)-(4b) through CSDP with the certificate re-checked from the plant's own
// matrices, the verification of given gains, and plant and observer run coupled (monolithic) or
// with the observer stepped per sample (sampled), e'e held to the certified bound. The same
// library calls as the paper's beam (runs::pwl_design_json, run_pwl_experiment), on the user's
// matrices, all compiled; an input is a constant, a compiled sine (hysim.Sine) or a Python callable.
#include <fmt/format.h>
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "convert.hpp"
#include "hysim/core/errors.hpp"
#include "hysim/core/input.hpp"
#include "hysim/core/piecewise_linear_system.hpp"
#include "hysim/observers/observer_experiment.hpp"
#include "hysim/observers/pwl_observer_design.hpp"
#include "hysim/observers/pwl_circle_design.hpp"
#include "hysim/runs/design_report.hpp"

namespace hysim::python {
namespace {

class PwlModel {
 public:
  PwlModel(const std::vector<Matrix>& A, const std::optional<Matrix>& B, const Matrix& C, const std::optional<Vector>& H,
           const std::vector<std::tuple<int, int, Vector>>& boundaries, const std::vector<std::string>& mode_names) {
    system_.A = A;
    system_.B = B.value_or(Matrix(A.empty() ? 0 : A.front().rows(), 0));
    system_.C = C;
    system_.mode_names = mode_names;
    if (H && !boundaries.empty()) throw ArgumentError("PwlSystem: give H (two modes) or boundaries, not both");
    if (H) {
      if (A.size() != 2) throw ArgumentError(fmt::format("PwlSystem: H is the one plane of two modes; {} modes need boundaries", A.size()));
      system_.boundaries = {{.mode_a = 0, .mode_b = 1, .H = *H}};
    }
    for (const auto& [a, b, h] : boundaries) system_.boundaries.push_back({.mode_a = a, .mode_b = b, .H = h});
    system_.validate();  // ModelError naming the culprit: dimensions, NaN, a discontinuous field, ...
  }

  int mode_count() const { return system_.mode_count(); }
  int state_dim() const { return system_.state_dim(); }

  std::string design(const py::object& objective, const py::object& mu, const py::object& kappa, const py::object& gain_bound) const {
    runs::DesignRequest request = request_of(objective, mu, kappa, gain_bound);
    const PwlDesignOptions options = runs::pwl_design_options(request);
    std::optional<PwlObserverDesign> d;
    {
      py::gil_scoped_release released;
      d.emplace(design_pwl_observer(system_, options));
    }
    return runs::pwl_design_json(*d, options).dump();
  }

  // The circle-criterion design (one gain for both modes, no SDP): the dict
  // runs::circle_design_json gives, with the matrices the certificate speaks about.
  std::string design_circle(const py::object& gain_weight, const py::object& common_gain, const py::object& target_alpha) const {
    CircleDesignOptions options;
    if (!gain_weight.is_none()) options.gain_weight = gain_weight.cast<double>();
    if (!target_alpha.is_none()) options.target_alpha = target_alpha.cast<double>();
    if (const std::string bad = options.validate(); !bad.empty()) throw ArgumentError(bad);
    std::optional<Matrix> L;
    if (!common_gain.is_none()) {
      L = common_gain.cast<Matrix>();
      if (L->rows() != state_dim() || L->cols() != system_.output_dim() || !L->allFinite())
        throw ArgumentError(fmt::format("gain: L is {} x {}; expected a finite {} x {}", L->rows(), L->cols(), state_dim(), system_.output_dim()));
    }
    std::optional<CircleObserverDesign> d;
    {
      py::gil_scoped_release released;
      d.emplace(L ? certify_common_gain(system_, *L, options) : design_pwl_observer_circle(system_, options));
    }
    nlohmann::json out = runs::circle_design_json(*d, options);
    out["certificate_matrices"] = runs::circle_certificate_matrices(system_, *d);
    return out.dump();
  }

  std::string verify(const std::vector<Matrix>& gains, const py::object& kappa) const {
    check_gains(gains);
    const runs::DesignRequest request = request_of(py::none(), py::none(), kappa, py::none());
    const PwlDesignOptions options = runs::pwl_design_options(request);
    std::optional<PwlObserverDesign> d;
    {
      py::gil_scoped_release released;
      d.emplace(verify_pwl_gains(system_, gains, options));
    }
    return runs::pwl_design_json(*d, options).dump();
  }

  py::dict observe(const std::vector<Matrix>& gains, const Vector& x0, const Vector& xhat0, double t_end, const py::object& u,
                   const std::string& integration, double h, const std::optional<Matrix>& validation_output,
                   const std::optional<std::pair<double, double>>& bound) const {
    check_gains(gains);
    const int n = state_dim();
    const ObserverIntegration how = checked_observer_run(n, x0, xhat0, t_end, integration, h);
    PwlExperiment e;
    e.plant = system_;
    e.gains = gains;
    e.validation_output = validation_output.value_or(system_.C.topRows(1));
    if (e.validation_output.rows() != 1 || e.validation_output.cols() != n)
      throw ArgumentError(fmt::format("observe: validation_output must be 1 x {}", n));
    std::tie(e.input, e.input_time_scale) = input_of(u, system_.input_dim());
    set_observer_run(e, x0, xhat0, t_end, how, h, bound);
    std::optional<PwlExperimentResult> r;
    {
      py::gil_scoped_release released;
      r.emplace(run_pwl_experiment(e));
    }
    py::dict d;
    add_observer_arrays(d, *r);
    d["y"] = vector_array(r->y_validation);
    d["yhat"] = vector_array(r->yhat_validation);
    d["e_o"] = vector_array(r->e_o);
    d["error_mode"] = r->error_mode;
    nlohmann::json report = {{"bound_holds", r->bound_holds},         {"max_error_to_bound_ratio", r->max_bound_ratio},
                             {"settling_time_s", r->settling_time_s}, {"plant_switches", r->plant_switches},
                             {"observer_switches", r->observer_switches}, {"mode_time_s", r->mode_time_s},
                             {"wall_time_s", r->wall_time_s},         {"solver", r->solver_report}};
    d["json"] = report.dump();
    return d;
  }

 private:
  static runs::DesignRequest request_of(const py::object& objective, const py::object& mu, const py::object& kappa, const py::object& gain_bound) {
    runs::DesignRequest request;
    request.system = "pwl";
    auto number = [](const char* name, const py::object& v) -> std::optional<double> {
      if (v.is_none()) return std::nullopt;
      const double x = v.cast<double>();
      if (!std::isfinite(x)) throw ArgumentError(fmt::format("{}: must be finite, got {}", name, x));
      return x;
    };
    request.mu = number("mu", mu);
    request.kappa = number("kappa", kappa);
    request.gain_bound = number("gain_bound", gain_bound);
    if (!objective.is_none()) {
      request.objective = objective.cast<std::string>();
      request.objective_given = true;
    }
    if (request.mu && !request.objective_given) request.objective = "gain";  // a given mu is a constraint: minimise the gain
    if (request.mu && (request.objective == "decay" || request.objective == "mu"))
      throw ArgumentError(fmt::format("design_observer: objective '{}' maximises the decay, so mu cannot fix it; use 'gain' or 'feasible'",
                                      request.objective));
    if (!design_objective_from_string(request.objective))
      throw ArgumentError(fmt::format("design_observer: objective '{}' is not one of decay, mu, gain, feasible", request.objective));
    return request;
  }

  void check_gains(const std::vector<Matrix>& gains) const {
    if (static_cast<int>(gains.size()) != mode_count())
      throw ArgumentError(fmt::format("gains: {} matrices for {} modes", gains.size(), mode_count()));
    for (std::size_t j = 0; j < gains.size(); ++j) {
      if (gains[j].rows() != state_dim() || gains[j].cols() != system_.output_dim())
        throw ArgumentError(fmt::format("gains: L{} is {} x {}; expected {} x {}", j + 1, gains[j].rows(), gains[j].cols(), state_dim(),
                                        system_.output_dim()));
      if (!gains[j].allFinite()) throw ArgumentError(fmt::format("gains: L{} has a non-finite entry", j + 1));
    }
  }

  PwlSystem system_;
};

}  // namespace

void bind_user_pwl(py::module_& m) {
  py::class_<Sine>(m, "Sine")
      .def(py::init([](const Vector& amplitude, double frequency_hz, double phase) { return Sine{amplitude, frequency_hz, phase}; }),
           py::arg("amplitude"), py::arg("frequency_hz"), py::arg("phase") = 0.0)
      .def_readonly("amplitude", &Sine::amplitude)
      .def_readonly("frequency_hz", &Sine::frequency_hz);
  py::class_<PwlModel>(m, "PwlSystem")
      .def(py::init<const std::vector<Matrix>&, const std::optional<Matrix>&, const Matrix&, const std::optional<Vector>&,
                    const std::vector<std::tuple<int, int, Vector>>&, const std::vector<std::string>&>(),
           py::arg("A"), py::arg("B"), py::arg("C"), py::arg("H"), py::arg("boundaries"), py::arg("mode_names"))
      .def_property_readonly("mode_count", &PwlModel::mode_count)
      .def_property_readonly("state_dim", &PwlModel::state_dim)
      .def("_design", &PwlModel::design)
      .def("_verify", &PwlModel::verify)
      .def("_design_circle", &PwlModel::design_circle)
      .def("_observe", &PwlModel::observe);
}

}  // namespace hysim::python
