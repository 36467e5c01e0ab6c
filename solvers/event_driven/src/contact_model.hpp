#pragma once
// The flow of a Lur'e inclusion with l contacts in one region vector, as CVODE calls it: the
// multipliers (on its branch for a slipping contact, the solution of H_S xdot = 0 for the stuck
// ones), xdot, the 2 l root functions and the exact Jacobian; and the step-end check that catches
// a root CVODE cannot see. The event handling that changes the region vector lives in
// contact_event_driven.cpp; this file knows only the current one.
#include <Eigen/LU>
#include <Eigen/SparseCore>
#include <exception>
#include <memory>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "cvode_integrator.hpp"
#include "hysim/core/context.hpp"
#include "hysim/core/lure_inclusion.hpp"
#include "hysim/solvers/contact_event_driven.hpp"

namespace hysim::detail {

// One contact: its map, its set-valued points and the ends of the set values there.
struct Contact {
  std::shared_ptr<const ScalarSetValuedMap> map;
  std::vector<double> points, lo, hi;
  std::vector<std::pair<int, double>> h_row;  // non-zeros of row i of H: v_i = sum h x_j (+ (D u)_i)
  std::vector<std::pair<int, double>> g_col;  // non-zeros of column i of G
  int region_count = 1;
};

// Regions are numbered as ScalarSetValuedMap::region: even = a branch, odd = a set-valued point.
inline bool region_is_stuck(int region) { return region % 2 == 1; }

struct ContactModel final : CvodeProblem {
  /// Checks the model (ModelError, see contact_event_driven.hpp) and sizes every work vector.
  ContactModel(const LureInclusion& inclusion);

  int n = 0, m = 0, l = 0;
  Matrix A, B, G, D;  // D: l x m (zero if the system has none)
  bool has_D = false;
  Eigen::SparseMatrix<double> A_sparse;  // used for A x when A is mostly zeros (chains)
  bool use_sparse_A = false;
  Matrix HG;
  bool hg_diagonal = false;
  std::vector<Contact> contacts;
  int max_regions = 1;

  // The current region vector.
  std::vector<int> regions, stuck;  // stuck: indices of the stuck contacts, ascending
  const Eigen::PartialPivLU<Matrix>* factor = nullptr;  // of H_S G_S (general H G only)
  const InputSignal* input = nullptr;
  std::exception_ptr callback_error;
  long factorizations = 0;  // LU factorizations of stuck sets so far

  // Work space, sized once.
  Vector u, v, lambda, w, rs, ls;
  Matrix Z, Z2;  // rows k: H_i J of stuck contact i = stuck[k], then (H_S G_S)^{-1} of them
  std::vector<int> directions;  // CVODE's root directions: -1, +1 per contact
  std::vector<int> missed_flags;  // the step-end check's roots, as CVODE's root flags

  // Points `input` at a caller's signal for one call; never left dangling, exceptions included.
  struct InputScope {
    ContactModel& model;
    InputScope(ContactModel& owner, const InputSignal* signal) : model(owner) { model.input = signal; }
    ~InputScope() { model.input = nullptr; }
    InputScope(const InputScope&) = delete;
    InputScope& operator=(const InputScope&) = delete;
  };

  /// lambda_i on slipping contact i's branch, continued by the set value's end beyond the branch.
  double branch_value(int i, double vi) const;
  double branch_slope(int i, double vi) const;
  double point_of(int i, int region) const {
    return contacts[static_cast<std::size_t>(i)].points[static_cast<std::size_t>((region - 1) / 2)];
  }
  /// u(t) into u; ArgumentError for a non-finite input.
  void eval_input(double t);
  double velocity(int i, ConstVectorRef xs) const {
    double vi = 0.0;
    for (auto [j, h] : contacts[static_cast<std::size_t>(i)].h_row) vi += h * xs[j];
    if (has_D) vi += D.row(i).dot(u);
    return vi;
  }
  /// v, lambda and w = xdot at (t, xs) in the current region vector.
  void evaluate(double t, ConstVectorRef xs);
  /// Rebuilds the stuck list and (general H G) finds or makes the factor of H_S G_S; ModelError
  /// for a singular one.
  void refresh_stuck();

  // CVODE callbacks: no exception may cross CVODE's C frames.
  int rhs(double t, ConstVectorRef xs, VectorRef xdot) override;
  int roots(double t, ConstVectorRef xs, VectorRef g) override;
  /// J = P_S (A - sum_F rho_i'(v_i) G_i H_i), P_S = I - G_S (H_S G_S)^{-1} H_S.
  int jacobian(double t, ConstVectorRef xs, MatrixRef J) override;

  /// The safety net behind CVODE's root-finding, at every step end: a root CVODE cannot see (one
  /// that was exactly zero at a restart and left to its firing side at once: CVODE then takes the
  /// new side as the start value) leaves a slipping contact beyond its branch's end point or a
  /// stuck contact's multiplier outside its set value (beyond 1e-10 relative). Such contacts are
  /// flagged in missed_flags; true if there is one.
  bool find_missed_crossings(double t, ConstVectorRef xs);
  /// ArgumentError unless v at (t, xs) lies where the regions say (stuck: on the point;
  /// slipping: on the branch's closure).
  void check_regions_match(double t, ConstVectorRef xs);

 private:
  std::string stuck_key;
  std::unordered_map<std::string, std::unique_ptr<Eigen::PartialPivLU<Matrix>>> factors;
};

}  // namespace hysim::detail
