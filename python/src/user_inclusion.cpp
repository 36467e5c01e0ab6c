// Lur'e differential inclusions written in Python (hysim.LureInclusion): x' = A x + B u - G lambda,
// lambda in rho(H x + D u), from numpy matrices and set-valued laws of the library (sign/Coulomb,
// saturation, dead zone, interval normal cone, Stribeck friction). Everything runs as compiled
// code: Moreau time-stepping (after a loop transformation when a law is not monotone) or, for one
// law, its stick/slip automaton event-driven; reported as the catalogue's inclusions are.
#include <fmt/format.h>
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <fstream>
#include <memory>
#include <tuple>
#include <utility>
#include <optional>
#include <string>
#include <vector>

#include "convert.hpp"
#include "hysim/core/errors.hpp"
#include "hysim/core/lure_inclusion.hpp"
#include "hysim/core/set_valued/loop_transformation.hpp"
#include "hysim/core/set_valued/monotonicity.hpp"
#include "hysim/core/set_valued/piecewise_linear_maps.hpp"
#include "hysim/core/set_valued/stribeck_friction.hpp"
#include "hysim/models/inclusion_model.hpp"
#include "hysim/observers/lure_observer_design.hpp"
#include "hysim/observers/observer_experiment.hpp"
#include "hysim/runs/design_report.hpp"
#include "hysim/runs/simulate.hpp"
#include "hysim/solvers/moreau.hpp"

namespace hysim::python {
namespace {

/// One component of rho, a scalar set-valued law of the library.
struct Law {
  std::shared_ptr<const ScalarSetValuedMap> map;
  std::string describe() const { return map->describe(); }
};

// A recording sink that calls Python: on_step(t, x) every `every`-th step and at the run's end,
// on_phase_change(t, component, from, to, x) at each phase change (region names of the law). Each
// call takes the GIL and copies x into a new numpy array; an exception raised there ends the run.
class PythonSink final : public MoreauSink {
 public:
  PythonSink(const py::object& on_step, const py::object& on_phase_change, const DiagonalMap& rho, int every)
      : on_step_(share(on_step)), on_phase_change_(share(on_phase_change)), rho_(rho), every_(every) {}
  void on_step(const MoreauState& state, bool last) override {
    if (on_step_->is_none() || every_ == 0) return;
    if (++since_ < every_ && !last) return;
    since_ = 0;
    py::gil_scoped_acquire gil;
    (*on_step_)(state.t, py::array_t<double>(state.x.size(), state.x.data()));
  }
  void on_phase_change(const MoreauPhaseChange& change, const MoreauState&) override {
    if (on_phase_change_->is_none()) return;
    py::gil_scoped_acquire gil;
    const ScalarSetValuedMap& law = rho_.component(change.component);
    (*on_phase_change_)(change.t, change.component, law.region_name(change.from), law.region_name(change.to),
                        py::array_t<double>(change.x.size(), change.x.data()));
  }

 private:
  std::shared_ptr<py::object> on_step_, on_phase_change_;
  const DiagonalMap& rho_;
  int every_;
  int since_ = 0;
};

// Several sinks as one: every call goes to each in turn.
class FanOutSink final : public MoreauSink {
 public:
  explicit FanOutSink(std::vector<MoreauSink*> sinks) : sinks_(std::move(sinks)) {}
  void on_start(const MoreauState& state) override {
    for (MoreauSink* s : sinks_) s->on_start(state);
  }
  void on_step(const MoreauState& state, bool last) override {
    for (MoreauSink* s : sinks_) s->on_step(state, last);
  }
  void on_phase_change(const MoreauPhaseChange& change, const MoreauState& state) override {
    for (MoreauSink* s : sinks_) s->on_phase_change(change, state);
  }

 private:
  std::vector<MoreauSink*> sinks_;
};

double finite_number(const char* name, const py::object& v) {
  const double x = v.cast<double>();
  if (!std::isfinite(x)) throw ArgumentError(fmt::format("{}: must be finite, got {}", name, x));
  return x;
}

DesignObjective objective_of(const py::object& objective, const char* default_word) {
  const std::string word = objective.is_none() ? default_word : objective.cast<std::string>();
  const auto o = design_objective_from_string(word);  // "nu": (14)'s nu, as "mu" is (4)'s
  if (!o) throw ArgumentError(fmt::format("design_observer: objective '{}' is not one of decay, nu, gain, feasible", word));
  return *o;
}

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
    const runs::SimulateInput in = user_run_input(model_.name, solver, t_end, x0, options, "x0, t_end, solver, progress");
    std::optional<runs::RunReport> run;
    {
      py::gil_scoped_release released;
      run.emplace(runs::run_user_inclusion(model_, states_, in, ProgressBridge(progress), progress_interval_s));
    }
    return run_dict(*run);
  }

  // The Lur'e observer (10) by the passivity LMI (14), loop-transformed where a law is not monotone
  // (LureDesignOptions::for_inclusion: the same m as the simulation's), the certificate re-checked.
  std::string design(const py::object& objective, const py::object& nu, const py::object& kappa, const py::object& gain_bound) const {
    LureDesignOptions options = LureDesignOptions::for_inclusion(model_.inclusion);
    options.objective = objective_of(objective, nu.is_none() ? "decay" : "gain");
    if (!nu.is_none()) {
      if (options.objective == DesignObjective::max_decay || options.objective == DesignObjective::max_mu)
        throw ArgumentError("design_observer: this objective maximises the decay, so nu cannot fix it; use 'gain' or 'feasible'");
      options.nu = finite_number("nu", nu);
    }
    if (!kappa.is_none()) options.conditioning_bound = finite_number("kappa", kappa);
    if (!gain_bound.is_none()) options.gain_bound = finite_number("gain_bound", gain_bound);
    if (const std::string bad = options.validate(); !bad.empty()) throw ArgumentError(bad);
    std::optional<LureObserverDesign> d;
    {
      py::gil_scoped_release released;
      d.emplace(design_lure_observer(model_.inclusion.system, options));
    }
    nlohmann::json out = runs::lure_design_json(*d, options);
    out["loop_slope"] = options.loop_slope;
    return out.dump();
  }

  // Plant and observer run together from x0, xhat0 with the constant input: Moreau on both
  // (monolithic) or the plant event-driven and the observer stepped every h (sampled).
  py::dict observe(const Matrix& L, const Matrix& K, const Vector& x0, const Vector& xhat0, double t_end, const std::string& integration, double h,
                   const std::optional<std::pair<double, double>>& bound) const {
    const int n = model_.inclusion.state_dim();
    const ObserverIntegration how = checked_observer_run(n, x0, xhat0, t_end, integration, h);
    LureExperiment e;
    e.plant = model_.inclusion;
    e.L = L;
    e.K = K;
    const int m = model_.inclusion.input_dim();
    e.input = m > 0 ? model_.input_at(0.0) : Vector(0);  // the inclusion's input is constant
    set_observer_run(e, x0, xhat0, t_end, how, h, bound);
    std::optional<LureExperimentResult> r;
    {
      py::gil_scoped_release released;
      r.emplace(run_lure_experiment(e));
    }
    py::dict d;
    add_observer_arrays(d, *r);
    nlohmann::json report = {{"bound_holds", r->bound_holds},       {"max_error_to_bound_ratio", r->max_bound_ratio},
                             {"plant_switches", r->plant_switches}, {"observer_switches", r->observer_switches},
                             {"loop_slope", r->loop_slope},         {"wall_time_s", r->wall_time_s},
                             {"solver", r->solver_report}};
    d["json"] = report.dump();
    return d;
  }

  // A Moreau run into recording sinks instead of arrays: Python callbacks and/or CSV files streamed
  // while the run goes (CsvStreamRecorder: constant memory however long the run). The summary only.
  py::dict stream(const Vector& x0, double t_end, double h, double theta, int every, const py::object& on_step,
                  const py::object& on_phase_change, const std::string& samples_csv, const std::string& events_csv) const {
    const int n = model_.inclusion.state_dim();
    if (x0.size() != n) throw ArgumentError(fmt::format("stream: x0 has {} entries; the state has {}", x0.size(), n));
    if (every < 0) throw ArgumentError(fmt::format("stream: every must be >= 0, got {}", every));
    for (const auto& [what, f] : {std::pair{"on_step", &on_step}, {"on_phase_change", &on_phase_change}})
      if (!f->is_none() && !PyCallable_Check(f->ptr())) throw ArgumentError(fmt::format("stream: {} must be callable", what));
    const LoopTransformation lt = loop_transform(model_.inclusion);
    MoreauOptions options;
    options.t_end = t_end;
    options.h = h;
    options.theta = theta;
    MoreauStepper stepper(lt.inclusion, options);  // ArgumentError for h, theta, t_end out of range
    MoreauState state = make_moreau_state(lt.inclusion, x0, 0.0, model_.input, model_.input_time_scale);
    std::ofstream samples, events;
    for (const auto& [what, path, file] : {std::tuple{"samples_csv", &samples_csv, &samples}, {"events_csv", &events_csv, &events}})
      if (!path->empty()) {
        file->open(*path);
        if (!*file) throw ArgumentError(fmt::format("stream: {}: cannot write {}", what, *path));
      }
    PythonSink python(on_step, on_phase_change, lt.inclusion.map, every);
    CsvStreamRecorder csv(samples_csv.empty() ? nullptr : &samples, events_csv.empty() ? nullptr : &events, lt.inclusion.map, n, every);
    FanOutSink sink({&python, &csv});
    std::optional<MoreauSummary> s;
    {
      py::gil_scoped_release released;
      s.emplace(stepper.advance_to(t_end, state, sink));
    }
    py::dict d;
    d["status"] = std::string(to_string(s->termination));
    d["message"] = s->message;
    d["t_final"] = s->t_final;
    d["steps"] = s->steps;
    d["jumps"] = s->jumps;
    d["stick_steps"] = s->stick_steps;
    d["wall_time_s"] = s->wall_time_s;
    d["final_state"] = Vector(state.x);
    return d;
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
      .def("monotonicity", &LureModel::monotonicity)
      .def("_design", &LureModel::design)
      .def("_stream", &LureModel::stream)
      .def("_observe", &LureModel::observe);
}

}  // namespace hysim::python
