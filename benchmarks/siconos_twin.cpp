// The Siconos side of impact_siconos_benchmark (siconos_twin.hpp): compiled as C++17 against
// Debian's libsiconos-kernel-dev (Siconos 4.4), linked directly (not through Siconos' CMake
// package). Written against the installed headers, /usr/include/siconos/kernel.
#include "siconos_twin.hpp"

#include <SiconosKernel.hpp>

#include <cmath>
#include <exception>

namespace siconos_twin {

namespace {

SP::SiconosMatrix dense(int rows, int cols, const std::vector<double>& row_major) {
  SP::SiconosMatrix m(new SimpleMatrix(static_cast<unsigned>(rows), static_cast<unsigned>(cols)));
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) (*m)(static_cast<unsigned>(i), static_cast<unsigned>(j)) = row_major[static_cast<std::size_t>(i * cols + j)];
  return m;
}

SP::SiconosVector vector_of(const std::vector<double>& x, std::size_t from, std::size_t count) {
  SP::SiconosVector v(new SiconosVector(static_cast<unsigned>(count)));
  for (std::size_t i = 0; i < count; ++i) (*v)(static_cast<unsigned>(i)) = x[from + i];
  return v;
}

bool any_nonzero(const std::vector<double>& x) {
  for (double a : x)
    if (a != 0.0) return true;
  return false;
}

[[noreturn]] void rethrow_as_runtime_error(const char* where) {
  try {
    throw;
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("Siconos (") + where + "): " + e.what());
  } catch (...) {
    throw std::runtime_error(std::string("Siconos (") + where + "): an exception of unknown type");
  }
}

}  // namespace

struct Run::Impl {
  Formulation formulation = Formulation::one_system;
  int n = 0;
  std::vector<SP::LagrangianLinearTIDS> systems;
  std::vector<SP::Interaction> interactions;
  SP::NonSmoothDynamicalSystem nsds;
  SP::MoreauJeanOSI osi;
  SP::TimeStepping simulation;
};

Run::Run(const Model& model, const Options& options) : impl_(std::make_unique<Impl>()) {
  Impl& im = *impl_;
  im.formulation = options.formulation;
  im.n = model.n;
  const int n = model.n, c = model.c;
  const auto un = static_cast<std::size_t>(n);
  try {
    im.nsds.reset(new NonSmoothDynamicalSystem(options.t0, options.t_end));
    if (options.formulation == Formulation::one_system) {
      SP::LagrangianLinearTIDS ds;
      SP::SiconosVector q0 = vector_of(model.q0, 0, un), v0 = vector_of(model.v0, 0, un);
      if (any_nonzero(model.K) || any_nonzero(model.C)) {
        const std::vector<double> zero(un * un, 0.0);
        ds.reset(new LagrangianLinearTIDS(q0, v0, dense(n, n, model.M), dense(n, n, model.K.empty() ? zero : model.K),
                                          dense(n, n, model.C.empty() ? zero : model.C)));
      } else {
        ds.reset(new LagrangianLinearTIDS(q0, v0, dense(n, n, model.M)));
      }
      if (!model.f0.empty()) ds->setFExtPtr(vector_of(model.f0, 0, un));
      im.nsds->insertDynamicalSystem(ds);
      im.systems.push_back(ds);
      for (int i = 0; i < c; ++i) {
        SP::SimpleMatrix H(new SimpleMatrix(1, static_cast<unsigned>(n)));
        for (int j = 0; j < n; ++j) (*H)(0, static_cast<unsigned>(j)) = model.W[static_cast<std::size_t>(i) * un + static_cast<std::size_t>(j)];
        SP::SiconosVector b(new SiconosVector(1));
        (*b)(0) = model.g0[static_cast<std::size_t>(i)];
        SP::NonSmoothLaw law(new NewtonImpactNSL(model.restitution[static_cast<std::size_t>(i)]));
        SP::Relation relation(new LagrangianLinearTIR(H, b));
        SP::Interaction inter(new Interaction(law, relation));
        im.nsds->link(inter, ds);
        im.interactions.push_back(inter);
      }
    } else {
      for (int j = 0; j < n; ++j) {
        for (int k = 0; k < n; ++k) {
          const std::size_t jk = static_cast<std::size_t>(j) * un + static_cast<std::size_t>(k);
          if (j != k && (model.M[jk] != 0.0 || (!model.C.empty() && model.C[jk] != 0.0) || (!model.K.empty() && model.K[jk] != 0.0)))
            throw std::runtime_error("siconos_twin: Formulation::system_per_dof needs diagonal M, C and K");
        }
        const std::size_t jj = static_cast<std::size_t>(j) * (un + 1);
        SP::SiconosVector q0 = vector_of(model.q0, static_cast<std::size_t>(j), 1), v0 = vector_of(model.v0, static_cast<std::size_t>(j), 1);
        SP::LagrangianLinearTIDS ds;
        const double kj = model.K.empty() ? 0.0 : model.K[jj], cj = model.C.empty() ? 0.0 : model.C[jj];
        if (kj != 0.0 || cj != 0.0)
          ds.reset(new LagrangianLinearTIDS(q0, v0, dense(1, 1, {model.M[jj]}), dense(1, 1, {kj}), dense(1, 1, {cj})));
        else
          ds.reset(new LagrangianLinearTIDS(q0, v0, dense(1, 1, {model.M[jj]})));
        if (!model.f0.empty() && model.f0[static_cast<std::size_t>(j)] != 0.0) ds->setFExtPtr(vector_of(model.f0, static_cast<std::size_t>(j), 1));
        im.nsds->insertDynamicalSystem(ds);
        im.systems.push_back(ds);
      }
      for (int i = 0; i < c; ++i) {
        std::vector<int> dofs;
        for (int j = 0; j < n; ++j)
          if (model.W[static_cast<std::size_t>(i) * un + static_cast<std::size_t>(j)] != 0.0) dofs.push_back(j);
        if (dofs.empty() || dofs.size() > 2)
          throw std::runtime_error("siconos_twin: Formulation::system_per_dof needs every gap to depend on one or two dofs");
        SP::SimpleMatrix H(new SimpleMatrix(1, static_cast<unsigned>(dofs.size())));
        for (std::size_t a = 0; a < dofs.size(); ++a)
          (*H)(0, static_cast<unsigned>(a)) = model.W[static_cast<std::size_t>(i) * un + static_cast<std::size_t>(dofs[a])];
        SP::SiconosVector b(new SiconosVector(1));
        (*b)(0) = model.g0[static_cast<std::size_t>(i)];
        SP::NonSmoothLaw law(new NewtonImpactNSL(model.restitution[static_cast<std::size_t>(i)]));
        SP::Relation relation(new LagrangianLinearTIR(H, b));
        SP::Interaction inter(new Interaction(law, relation));
        if (dofs.size() == 1) im.nsds->link(inter, im.systems[static_cast<std::size_t>(dofs[0])]);
        else im.nsds->link(inter, im.systems[static_cast<std::size_t>(dofs[0])], im.systems[static_cast<std::size_t>(dofs[1])]);
        im.interactions.push_back(inter);
      }
    }
    // MoreauJeanOSI(theta, gamma): a gamma given here sets _useGamma, so the activation test is
    // y + gamma h ydot <= 0 with this gamma (without it, addInteractionInIndexSet uses 1/2 too).
    im.osi.reset(new MoreauJeanOSI(options.theta, options.gamma));
    SP::TimeDiscretisation td(new TimeDiscretisation(options.t0, options.h));
    SP::OneStepNSProblem lcp(new LCP());  // default solver: Lemke
    im.simulation.reset(new TimeStepping(im.nsds, td, im.osi, lcp));
    im.simulation->initialize();
  } catch (...) {
    rethrow_as_runtime_error("building the simulation");
  }
}

Run::~Run() = default;

void Run::step() {
  try {
    impl_->simulation->computeOneStep();
    impl_->simulation->nextStep();
  } catch (...) {
    rethrow_as_runtime_error("step");
  }
}

double Run::time() const { return impl_->simulation->startingTime(); }

std::vector<double> Run::q() const {
  std::vector<double> out;
  for (const auto& ds : impl_->systems)
    for (unsigned j = 0; j < ds->q()->size(); ++j) out.push_back((*ds->q())(j));
  return out;
}

std::vector<double> Run::v() const {
  std::vector<double> out;
  for (const auto& ds : impl_->systems)
    for (unsigned j = 0; j < ds->velocity()->size(); ++j) out.push_back((*ds->velocity())(j));
  return out;
}

int Run::dynamical_systems() const { return static_cast<int>(impl_->systems.size()); }
int Run::interactions() const { return static_cast<int>(impl_->interactions.size()); }

struct CircuitRun::Impl {
  int n = 0, k = 0;
  SP::FirstOrderLinearTIDS system;
  SP::Interaction interaction;
  SP::NonSmoothDynamicalSystem nsds;
  SP::EulerMoreauOSI osi;
  SP::TimeStepping simulation;
};

CircuitRun::CircuitRun(const CircuitModel& model, double h, double theta, double t_end) : impl_(std::make_unique<Impl>()) {
  Impl& im = *impl_;
  im.n = model.n;
  im.k = model.k;
  const auto un = static_cast<std::size_t>(model.n), uk = static_cast<std::size_t>(model.k);
  try {
    im.nsds.reset(new NonSmoothDynamicalSystem(0.0, t_end));
    im.system.reset(new FirstOrderLinearTIDS(vector_of(model.x0, 0, un), dense(model.n, model.n, model.A)));
    im.nsds->insertDynamicalSystem(im.system);
    SP::SimpleMatrix C(new SimpleMatrix(*dense(model.k, model.n, model.C)));
    SP::SimpleMatrix B(new SimpleMatrix(*dense(model.n, model.k, model.B)));
    SP::FirstOrderLinearTIR relation(new FirstOrderLinearTIR(C, B));
    relation->setDPtr(SP::SimpleMatrix(new SimpleMatrix(*dense(model.k, model.k, model.D))));
    if (!model.f0.empty()) relation->setePtr(vector_of(model.f0, 0, uk));
    SP::NonSmoothLaw law(new ComplementarityConditionNSL(static_cast<unsigned>(model.k)));
    im.interaction.reset(new Interaction(law, relation));
    im.nsds->link(im.interaction, im.system);
    im.osi.reset(new EulerMoreauOSI(theta));
    SP::TimeDiscretisation td(new TimeDiscretisation(0.0, h));
    SP::OneStepNSProblem lcp(new LCP());  // default solver: Lemke
    im.simulation.reset(new TimeStepping(im.nsds, td, im.osi, lcp));
    im.simulation->initialize();
  } catch (...) {
    rethrow_as_runtime_error("building the circuit simulation");
  }
}

CircuitRun::~CircuitRun() = default;

void CircuitRun::step() {
  try {
    impl_->simulation->computeOneStep();
    impl_->simulation->nextStep();
  } catch (...) {
    rethrow_as_runtime_error("circuit step");
  }
}

double CircuitRun::time() const { return impl_->simulation->startingTime(); }

std::vector<double> CircuitRun::x() const {
  const SiconosVector& x = *impl_->system->x();
  std::vector<double> out(static_cast<std::size_t>(impl_->n));
  for (int i = 0; i < impl_->n; ++i) out[static_cast<std::size_t>(i)] = x(static_cast<unsigned>(i));
  return out;
}

std::vector<double> CircuitRun::lambda() const {
  const SiconosVector& l = *impl_->interaction->lambda(0);
  std::vector<double> out(static_cast<std::size_t>(impl_->k));
  for (int i = 0; i < impl_->k; ++i) out[static_cast<std::size_t>(i)] = l(static_cast<unsigned>(i));
  return out;
}

}  // namespace siconos_twin
