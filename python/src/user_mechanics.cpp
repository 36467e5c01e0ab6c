// Mechanical systems with unilateral contacts written in Python (hysim.MechanicalSystem):
// M q'' + C q' + K q = f0 + W P, gaps g = W^T q + g0 >= 0, Newton's restitution per contact and
// Coulomb friction where given, from numpy matrices; run event-driven (impacts as jumps, Zeno
// accumulations completed), by Moreau-Jean time-stepping, or by the hybrid of the two, as the
// catalogue's mechanical models are (runs::run_user_mechanical), all compiled.
#include <fmt/format.h>
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <utility>
#include <string>
#include <vector>

#include "convert.hpp"
#include "hysim/core/errors.hpp"
#include "hysim/core/mechanics/lagrangian_system.hpp"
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

// A Python callable's result as an r x c matrix (a nested sequence or 2-D array, row by row; a
// flat one of r*c numbers for a column or a row); ArgumentError saying which function returned what.
void read_matrix(const py::object& result, MatrixRef out, const std::string& what) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(result);
  const bool fits = a && ((a.ndim() == 2 && a.shape(0) == out.rows() && a.shape(1) == out.cols()) ||
                          (a.ndim() <= 1 && a.size() == out.size() && (out.rows() == 1 || out.cols() == 1)));
  if (!fits)
    throw ArgumentError(fmt::format("{} returned {}; expected a {} x {} matrix", what, py::repr(result).cast<std::string>(), out.rows(),
                                    out.cols()));
  const double* d = a.data();
  for (Eigen::Index i = 0; i < out.rows(); ++i)
    for (Eigen::Index j = 0; j < out.cols(); ++j) out(i, j) = d[i * out.cols() + j];
}

// A nonlinear mechanical system written in Python (hysim.LagrangianSystem): M(q) q'' = f(t, q, v)
// + W(q) P, gaps g(q) >= 0, each a Python function (a call into the interpreter per evaluation);
// run by Moreau-Jean, the one strategy for a Lagrangian description.
class LagrangianModel {
 public:
  LagrangianModel(std::string name, int dofs, int contacts, const py::object& mass, const py::object& force, const py::object& gaps,
                  const py::object& gradients, const Vector& restitution, const std::optional<Vector>& friction, const py::object& tangents,
                  const std::vector<std::string>& contact_names, const std::vector<std::string>& coordinates) {
    if (name.empty()) throw ArgumentError("LagrangianSystem: the name is empty");
    for (const auto& [what, f] : {std::pair{"mass", &mass}, {"gaps", &gaps}, {"gradients", &gradients}})
      if (!PyCallable_Check(f->ptr())) throw ArgumentError(fmt::format("LagrangianSystem: {} must be a function of q", what));
    if (!force.is_none() && !PyCallable_Check(force.ptr())) throw ArgumentError("LagrangianSystem: force must be a function f(t, q, v)");
    if (!tangents.is_none() && !PyCallable_Check(tangents.ptr())) throw ArgumentError("LagrangianSystem: tangents must be a function of q");
    model_.name = std::move(name);
    LagrangianSystem l;
    l.dofs = dofs;
    l.contacts = contacts;
    const auto matrix_of_q = [](const py::object& f, const std::string& what) {
      std::shared_ptr<py::object> fn = share(f);
      return [fn, what](ConstVectorRef q, MatrixRef out) {
        py::gil_scoped_acquire gil;
        read_matrix((*fn)(py::array_t<double>(q.size(), q.data())), out, what);
      };
    };
    l.mass = matrix_of_q(mass, "mass(q)");
    l.gradients = matrix_of_q(gradients, "gradients(q)");
    if (!tangents.is_none()) l.tangents = matrix_of_q(tangents, "tangents(q)");
    {
      std::shared_ptr<py::object> fn = share(gaps);
      l.gaps = [fn](ConstVectorRef q, VectorRef g) {
        py::gil_scoped_acquire gil;
        read_matrix((*fn)(py::array_t<double>(q.size(), q.data())), g, "gaps(q)");
      };
    }
    if (!force.is_none()) {
      std::shared_ptr<py::object> fn = share(force);
      l.force = [fn](double t, ConstVectorRef q, ConstVectorRef v, VectorRef f) {
        py::gil_scoped_acquire gil;
        read_matrix((*fn)(t, py::array_t<double>(q.size(), q.data()), py::array_t<double>(v.size(), v.data())), f, "force(t, q, v)");
      };
    }
    l.restitution = restitution;
    if (friction) l.friction = *friction;
    l.contact_names = contact_names;
    l.validate();  // ModelError: sizes, e outside [0, 1], a missing function, ...
    std::vector<std::string> q = coordinates;
    if (q.empty())
      for (int k = 1; k <= dofs; ++k) q.push_back(fmt::format("q{}", k));
    if (static_cast<int>(q.size()) != dofs)
      throw ArgumentError(fmt::format("LagrangianSystem: {} coordinate names for {} degrees of freedom", q.size(), dofs));
    for (const auto& c : q) model_.states.push_back({c, ""});
    for (const auto& c : q) model_.states.push_back({c + "_dot", ""});
    model_.lagrangian = std::move(l);
    model_.q0 = Vector::Zero(dofs);
    model_.v0 = Vector::Zero(dofs);
  }

  py::dict simulate(const py::object& x0, const py::object& t_end, const py::dict& options, const py::object& progress,
                    double progress_interval_s) const {
    const runs::SimulateInput in = user_run_input(model_.name, py::none(), t_end, x0, options, "x0, t_end, progress");
    std::optional<runs::RunReport> run;
    {
      py::gil_scoped_release released;
      run.emplace(runs::run_user_mechanical(model_, in, ProgressBridge(progress), progress_interval_s));
    }
    return run_dict(*run);
  }

 private:
  models::MechanicalModel model_;
};

}  // namespace

void bind_user_mechanics(py::module_& m) {
  py::class_<LagrangianModel>(m, "LagrangianSystem")
      .def(py::init<std::string, int, int, const py::object&, const py::object&, const py::object&, const py::object&, const Vector&,
                    const std::optional<Vector>&, const py::object&, const std::vector<std::string>&, const std::vector<std::string>&>(),
           py::arg("name"), py::arg("dofs"), py::arg("contacts"), py::arg("mass"), py::arg("force"), py::arg("gaps"), py::arg("gradients"),
           py::arg("restitution"), py::arg("friction"), py::arg("tangents"), py::arg("contact_names"), py::arg("coordinates"))
      .def("_simulate", &LagrangianModel::simulate);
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
