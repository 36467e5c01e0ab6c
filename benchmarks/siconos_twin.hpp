#pragma once
// The Siconos side of impact_siconos_benchmark: a linear mechanical system with unilateral
// contacts (the data of hysim's LinearMechanicalSystem, as plain arrays) simulated by Siconos'
// MoreauJeanOSI + LCP (its default solver, Lemke) + TimeStepping; and a first-order linear
// complementarity system (a circuit) by EulerMoreauOSI + LCP.
//
// This header is plain C++17 and includes neither hysim nor Siconos: siconos_twin.cpp is the only
// file that sees Siconos' headers, and it is compiled as C++17 because Boost 1.74's uBLAS (which
// Siconos 4.4's matrices are built on) calls std::allocator::construct, removed in C++20.
//
//   M q'' + C q' + K q = f0 + W P,   g = W^T q + g0 >= 0,   Newton's law with e_i per contact
//
// Formulation::one_system: one LagrangianLinearTIDS of n dofs and one LagrangianLinearTIR per
// contact with H = w_i^T (1 x n) and offset b = g0_i, as hysim holds it.
// Formulation::system_per_dof: one LagrangianLinearTIDS per dof (M, C, K must be diagonal) and
// each contact linked to the one or two systems its gap depends on (H 1 x 1 or 1 x 2): the way a
// Siconos user writes a chain of balls, with sparse coupling in Siconos' graphs.
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace siconos_twin {

struct Model {
  int n = 0;                        ///< dofs
  int c = 0;                        ///< contacts
  std::vector<double> M, C, K;      ///< n x n, row-major; C and K empty for none
  std::vector<double> f0;           ///< n constant force, or empty
  std::vector<double> W;            ///< n x c, column-major: gradient of gap i at [i n, (i + 1) n)
  std::vector<double> g0;           ///< c
  std::vector<double> restitution;  ///< c
  std::vector<double> q0, v0;       ///< n
};

enum class Formulation { one_system, system_per_dof };

struct Options {
  double h = 1e-3;
  double theta = 0.5;
  double gamma = 0.5;  ///< the activation prediction g + gamma h U <= 0, set explicitly (setGamma)
  double t0 = 0.0;
  double t_end = 1.0;  ///< the horizon given to the NonSmoothDynamicalSystem
  Formulation formulation = Formulation::one_system;
};

/// A Siconos simulation built and initialized (Simulation::initialize) in the constructor, so
/// that step() is the step alone. Siconos' errors come out as std::runtime_error.
class Run {
 public:
  Run(const Model& model, const Options& options);
  ~Run();
  Run(const Run&) = delete;
  Run& operator=(const Run&) = delete;

  void step();  ///< TimeStepping::computeOneStep(); TimeStepping::nextStep();
  double time() const;  ///< the start of the next step
  std::vector<double> q() const;
  std::vector<double> v() const;
  int dynamical_systems() const;
  int interactions() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A first-order linear complementarity system (hysim's LinearComplementaritySystem without e0
/// and inputs): x' = A x + B lambda, w = C x + D lambda + f0, 0 <= w ⊥ lambda >= 0, as Siconos
/// writes it: FirstOrderLinearTIDS(x0, A), FirstOrderLinearTIR(C, B) with D and e = f0,
/// ComplementarityConditionNSL, EulerMoreauOSI(theta) and an LCP (Lemke).
struct CircuitModel {
  int n = 0, k = 0;
  std::vector<double> A, B, C, D;  ///< row-major: n x n, n x k, k x n, k x k
  std::vector<double> f0;          ///< k, or empty
  std::vector<double> x0;          ///< n
};

class CircuitRun {
 public:
  CircuitRun(const CircuitModel& model, double h, double theta, double t_end);
  ~CircuitRun();
  CircuitRun(const CircuitRun&) = delete;
  CircuitRun& operator=(const CircuitRun&) = delete;

  void step();
  double time() const;
  std::vector<double> x() const;
  std::vector<double> lambda() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace siconos_twin
