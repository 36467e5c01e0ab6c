#pragma once
// The flow of a LinearMechanicalSystem with its held contacts, as CVODE calls it (the
// right-hand side, one root function per contact, the exact Jacobian), and the contact problems
// at a given state: the impact LCP's operators and the acceleration-level sorting of which
// contacts carry a force. The event handling that changes the phases lives in
// impact_event_driven.cpp; this file knows only the current phases and state.
#include <exception>
#include <string>
#include <vector>

#include "cvode_integrator.hpp"
#include "hysim/core/input.hpp"
#include "hysim/core/mechanics/contact_phase.hpp"
#include "hysim/core/complementarity/lcp.hpp"
#include "hysim/core/mechanics/linear_mechanical_system.hpp"

namespace hysim::detail {

struct ImpactModel : CvodeProblem {
  /// Sizes every work vector and forms M^{-1}, M^{-1} W and the Delassus matrix once.
  explicit ImpactModel(const LinearMechanicalSystem& system);

  LinearMechanicalSystem sys;
  int n = 0, c = 0, m = 0;
  Matrix Minv, MinvW, Delassus, MinvK, MinvC, MinvF;
  Vector Minv_f0;
  std::vector<int> single_coordinate;  // per contact: the one q_j its gap depends on, or -1

  // The held set and its operators (recomputed when the set changes).
  std::vector<ContactPhase> phases;
  std::vector<int> held;
  Eigen::LLT<Matrix> held_llt;
  Matrix projector;  // I - MinvW_C D_CC^{-1} W_C^T: the accelerations the held contacts allow
  Matrix projected_MinvK, projected_MinvC;  // projector M^{-1} K, projector M^{-1} C (the Jacobian)

  // The current state and work space.
  Vector u, a_free, lambda_held, rhs_k, x, x_minus;
  LcpSolver lcp;
  Matrix D_sub;
  Vector b_sub, z_sub, w_sub;
  std::vector<char> basis;
  std::vector<int> subset;
  std::exception_ptr callback_error;
  const InputSignal* input = nullptr;

  /// a_free = M^{-1}(f0 + F u(t) - C v - K q), into a_free.
  void free_acceleration(double t, ConstVectorRef q, ConstVectorRef v);
  /// lambda_C = -D_CC^{-1} W_C^T a_free, into lambda_held (by position in `held`).
  void held_forces();
  /// The held set and its projector from `phases`.
  void set_held_operators();

  int rhs(double t, ConstVectorRef xs, VectorRef xdot) override;
  int roots(double t, ConstVectorRef xs, VectorRef g) override;
  int jacobian(double t, ConstVectorRef xs, MatrixRef jac) override;

  /// Solves w = D_SS z + b on `subset` (b in b_sub, z into z_sub); false with `why` on failure.
  bool solve_subset(std::string& why);
  /// Puts held contact i on its gap and at rest along its coordinate, when it has one.
  void pin(int i);
  /// The acceleration-level problem on `candidates` (at g = 0, U = 0) with the held contacts:
  /// which of them carry a force. Sets phases; false with `why` on failure.
  bool sort_contacts(double t, const std::vector<int>& candidates, std::string& why);

  double velocity_tolerance(double scale) const { return 1e-9 * std::max(scale, 1e-300); }
  double gap_tolerance() const { return 1e-9 * std::max(1.0, x.head(n).cwiseAbs().maxCoeff()); }
};

}  // namespace hysim::detail
