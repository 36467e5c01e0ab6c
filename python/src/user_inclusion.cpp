// Lur'e differential inclusions written in Python (hysim.LureInclusion): x' = A x + B u - G lambda,
// lambda in rho(H x + D u), from numpy matrices and set-valued laws of the library (sign/Coulomb,
// saturation, dead zone, interval normal cone, Stribeck friction). Everything runs as compiled
// code: Moreau time-stepping (after a loop transformation when a law is not monotone) or, for one
// law, its stick/slip automaton event-driven; reported as the catalogue's inclusions are.
#include <fmt/format.h>
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "convert.hpp"
#include "hysim/core/errors.hpp"
#include "hysim/core/lure_inclusion.hpp"
#include "hysim/core/set_valued/monotonicity.hpp"
#include "hysim/core/set_valued/piecewise_linear_maps.hpp"
#include "hysim/core/set_valued/stribeck_friction.hpp"
#include "hysim/models/inclusion_model.hpp"
#include "hysim/runs/simulate.hpp"

namespace hysim::python {
namespace {

/// One component of rho, a scalar set-valued law of the library.
struct Law {
  std::shared_ptr<const ScalarSetValuedMap> map;
  std::string describe() const { return map->describe(); }
};

class LureModel {
 public:
  LureModel(std::string name, std::vector<std::string> states, std::vector<std::string> units, const Matrix& A, const Matrix& G,
            const Matrix& H, const std::vector<Law>& laws, const std::optional<Matrix>& B, const std::optional<Matrix>& C,
            const std::optional<Matrix>& D, const std::optional<Vector>& u) {
    if (name.empty()) throw ArgumentError("LureInclusion: the name is empty");
    model_.name = std::move(name);
    model_.description = "a Lur'e inclusion written in Python";
    LureSystem& s = model_.inclusion.system;
    s.A = A;
    s.G = G;
    s.H = H;
    s.B = B.value_or(Matrix(A.rows(), 0));
    s.C = C.value_or(Matrix(0, A.rows()));
    if (D) s.D = *D;
    std::vector<std::shared_ptr<const ScalarSetValuedMap>> components;
    for (const Law& l : laws) components.push_back(l.map);
    if (components.empty()) throw ArgumentError("LureInclusion: laws: give one set-valued law per column of G");
    model_.inclusion.map = DiagonalMap(std::move(components));
    model_.inclusion.validate();  // ModelError naming the first problem: dimensions, NaN, rank of G, the map's size
    if (u) {
      if (u->size() != s.input_dim())
        throw ArgumentError(fmt::format("LureInclusion: u has {} entries; B has {} columns", u->size(), s.input_dim()));
      model_.set_constant_input(*u);
    } else if (s.input_dim() > 0) {
      model_.set_constant_input(Vector::Zero(s.input_dim()));
    }
    if (states.empty())
      for (int k = 1; k <= s.state_dim(); ++k) states.push_back(fmt::format("x{}", k));
    if (static_cast<int>(states.size()) != s.state_dim())
      throw ArgumentError(fmt::format("LureInclusion: {} state names for A of size {}", states.size(), s.state_dim()));
    if (!units.empty() && units.size() != states.size())
      throw ArgumentError(fmt::format("LureInclusion: {} units for {} states", units.size(), states.size()));
    for (std::size_t k = 0; k < states.size(); ++k) {
      for (std::size_t i = 0; i < k; ++i)
        if (states[i] == states[k]) throw ArgumentError(fmt::format("LureInclusion: the state name '{}' is given twice", states[k]));
      states_.push_back({states[k], units.empty() ? "" : units[k]});
    }
    model_.x0 = Vector::Zero(s.state_dim());
  }

  py::dict simulate(const py::object& x0, const py::object& t_end, const py::object& solver, const py::dict& options,
                    const py::object& progress, double progress_interval_s) {
    runs::SimulateInput in;
    in.model = model_.name;
    in.solver = option_text("solver", solver);
    in.t_end = option_text("t_end", t_end);
    if (!x0.is_none()) in.x0 = number_list_text("x0", x0);
    apply_options(in, options, "x0, t_end, solver, progress");
    in.samples_wanted = true;
    std::optional<runs::RunReport> run;
    {
      py::gil_scoped_release released;
      run.emplace(runs::run_user_inclusion(model_, states_, in, ProgressBridge(progress), progress_interval_s));
    }
    return run_dict(*run);
  }

  // Per law: its most negative slope and where, and whether it is monotone (Theorem II.2 needs it).
  std::vector<py::dict> monotonicity() const {
    std::vector<py::dict> out;
    for (int i = 0; i < model_.inclusion.map.dimension(); ++i) {
      const MonotonicityReport r = check_monotonicity(model_.inclusion.map.component(i));
      py::dict d;
      d["law"] = model_.inclusion.map.component(i).describe();
      d["monotone"] = r.monotone;
      d["most_negative_slope"] = r.most_negative_slope;
      d["at"] = r.at;
      out.push_back(d);
    }
    return out;
  }

 private:
  models::InclusionModel model_;
  std::vector<models::StateVariable> states_;
};

template <class Map, class... A>
Law law(A... a) {
  return Law{std::make_shared<const Map>(a...)};
}

}  // namespace

void bind_user_inclusion(py::module_& m) {
  py::class_<Law>(m, "Law", "A scalar set-valued law (one component of rho); made by hysim.laws")
      .def("__repr__", [](const Law& l) { return "<hysim.Law " + l.describe() + ">"; })
      .def_property_readonly("description", &Law::describe);
  m.def("_sign_law", &law<SignMap, double, double>, py::arg("lower"), py::arg("upper"));
  m.def("_saturation_law", &law<Saturation, double, double>, py::arg("gain"), py::arg("limit"));
  m.def("_dead_zone_law", &law<DeadZone, double, double>, py::arg("half_width"), py::arg("slope"));
  m.def("_normal_cone_law", &law<IntervalNormalCone, double, double>, py::arg("lower"), py::arg("upper"));
  m.def(
      "_stribeck_law",
      [](double static_level, double T1, double T2, double w1, double w2, double viscous) {
        return Law{std::make_shared<const StribeckFriction>(StribeckParameters{static_level, T1, T2, w1, w2, viscous})};
      },
      py::arg("static_level"), py::arg("T1"), py::arg("T2"), py::arg("w1"), py::arg("w2"), py::arg("viscous"));
  py::class_<LureModel>(m, "LureInclusion")
      .def(py::init<std::string, std::vector<std::string>, std::vector<std::string>, const Matrix&, const Matrix&, const Matrix&,
                    const std::vector<Law>&, const std::optional<Matrix>&, const std::optional<Matrix>&, const std::optional<Matrix>&,
                    const std::optional<Vector>&>(),
           py::arg("name"), py::arg("states"), py::arg("units"), py::arg("A"), py::arg("G"), py::arg("H"), py::arg("laws"), py::arg("B"),
           py::arg("C"), py::arg("D"), py::arg("u"))
      .def("_simulate", &LureModel::simulate)
      .def("monotonicity", &LureModel::monotonicity);
}

}  // namespace hysim::python
