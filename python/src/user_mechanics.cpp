// Mechanical systems with unilateral contacts written in Python (hysim.MechanicalSystem):
// M q'' + C q' + K q = f0 + W P, gaps g = W^T q + g0 >= 0, Newton's restitution per contact and
// Coulomb friction where given, from numpy matrices; run event-driven (impacts as jumps, Zeno
// accumulations completed), by Moreau-Jean time-stepping, or by the hybrid of the two, as the
// catalogue's mechanical models are (runs::run_user_mechanical), all compiled.
#include <fmt/format.h>
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>
#include <string>
#include <vector>

#include "convert.hpp"
#include "hysim/core/errors.hpp"
#include "hysim/models/mechanical_model.hpp"
#include "hysim/runs/simulate.hpp"

namespace hysim::python {
namespace {

class MechanicalSystemModel {
 public:
  MechanicalSystemModel(std::string name, const Matrix& M, const Matrix& W, const Vector& g0, const Vector& restitution,
                        const std::optional<Matrix>& C, const std::optional<Matrix>& K, const std::optional<Vector>& f0,
                        const std::optional<Vector>& friction, const std::optional<Matrix>& Wt, const std::vector<std::string>& contact_names,
                        const std::vector<std::string>& coordinates) {
    if (name.empty()) throw ArgumentError("MechanicalSystem: the name is empty");
    model_.name = std::move(name);
    LinearMechanicalSystem& s = model_.system;
    s.M = M;
    s.W = W;
    s.g0 = g0;
    s.restitution = restitution;
    if (C) s.C = *C;
    if (K) s.K = *K;
    if (f0) s.f0 = *f0;
    if (friction) s.friction = *friction;
    if (Wt) s.Wt = *Wt;
    s.contact_names = contact_names;
    s.validate();  // ModelError naming the culprit: M not SPD, a zero gradient, e outside [0, 1], ...
    const int n = s.dofs();
    std::vector<std::string> q = coordinates;
    if (q.empty())
      for (int k = 1; k <= n; ++k) q.push_back(fmt::format("q{}", k));
    if (static_cast<int>(q.size()) != n)
      throw ArgumentError(fmt::format("MechanicalSystem: {} coordinate names for {} degrees of freedom", q.size(), n));
    for (const auto& c : q) model_.states.push_back({c, ""});
    for (const auto& c : q) model_.states.push_back({c + "_dot", ""});
    model_.q0 = Vector::Zero(n);
    model_.v0 = Vector::Zero(n);
  }

  py::dict simulate(const py::object& x0, const py::object& t_end, const py::object& solver, const py::dict& options,
                    const py::object& progress, double progress_interval_s) const {
    const runs::SimulateInput in = user_run_input(model_.name, solver, t_end, x0, options, "x0, t_end, solver, progress");
    std::optional<runs::RunReport> run;
    {
      py::gil_scoped_release released;
      run.emplace(runs::run_user_mechanical(model_, in, ProgressBridge(progress), progress_interval_s));
    }
    return run_dict(*run);
  }

  std::string moreau_jean_only() const { return model_.moreau_jean_only(); }

 private:
  models::MechanicalModel model_;
};

}  // namespace

void bind_user_mechanics(py::module_& m) {
  py::class_<MechanicalSystemModel>(m, "MechanicalSystem")
      .def(py::init<std::string, const Matrix&, const Matrix&, const Vector&, const Vector&, const std::optional<Matrix>&,
                    const std::optional<Matrix>&, const std::optional<Vector>&, const std::optional<Vector>&, const std::optional<Matrix>&,
                    const std::vector<std::string>&, const std::vector<std::string>&>(),
           py::arg("name"), py::arg("M"), py::arg("W"), py::arg("g0"), py::arg("restitution"), py::arg("C"), py::arg("K"), py::arg("f0"),
           py::arg("friction"), py::arg("Wt"), py::arg("contact_names"), py::arg("coordinates"))
      .def("_simulate", &MechanicalSystemModel::simulate)
      .def_property_readonly("moreau_jean_only", &MechanicalSystemModel::moreau_jean_only);
}

}  // namespace hysim::python
