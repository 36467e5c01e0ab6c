#pragma once
// Solves an lmi::LmiProblem with CSDP (Borchers' primal-dual interior-point SDP solver).
//
//   lmi::LmiProblem lmi = ...;                 // F_i(y) >= 0, E_j(y) = 0, minimise c^T y
//   SdpOptions options;                          // defaults are CSDP's own
//   SdpSolution solution = solve_sdp(lmi, options);
//   if (solution.summary.usable()) use(solution.y);
//   fmt::print("{}\n", solution.summary.brief_report());
//
// How the problem reaches CSDP:
//  - The LMI variables y are free, which is exactly CSDP's *dual* form
//      min a^T z  s.t.  sum_k z_k A_k - C = Z >= 0,
//    so no variable is split into a difference of nonnegatives: each PSD constraint is one block
//    of Z (1x1 constraints are gathered into one diagonal, i.e. LP, block) with A_k = F_k, C = -F_0.
//  - Linear equalities E(y) = 0 are eliminated before the solve, y = y_p + N z with N an
//    orthonormal basis of their null space (SVD): the SDP stays strictly feasible, which an
//    equality written as two opposite inequalities would destroy. Inconsistent equalities are
//    reported as infeasible without calling CSDP.
//  - Everything CSDP would abort on with exit() (an empty constraint matrix, an unsymmetric or
//    empty block, out-of-range indices) is ruled out by construction and checked before the call.
//  - CSDP reads its parameters from ./param.csdp; the call runs in a private temporary directory
//    holding a param.csdp written from SdpOptions, so a stray file in the user's directory has
//    no effect. Its console output goes to a log (SdpSummary::solver_log) unless
//    print_solver_output is set. Calls are serialised by a mutex, since the working directory and
//    file descriptor 1 are process-wide.
#include <string>
#include <string_view>

#include "hysim/core/lmi/lmi_problem.hpp"
#include "hysim/core/types.hpp"

namespace hysim {

/// How a solve_sdp() call ended.
enum class SdpStatus {
  not_run,            ///< solve_sdp has not filled this summary yet (the default)
  solved,             ///< CSDP converged to the requested tolerances (return code 0)
  infeasible,         ///< the LMI problem has no solution (CSDP: dual infeasible, or inconsistent equalities)
  unbounded,          ///< the objective is unbounded below on the feasible set (CSDP: primal infeasible)
  partial_success,    ///< CSDP stopped near a solution without full accuracy (return code 3)
  max_iterations,     ///< iteration limit reached (return code 4)
  numerical_failure,  ///< CSDP stuck or singular (return codes 5-9)
  invalid_problem,    ///< the problem failed validation; CSDP was not called
  environment_error,  ///< the private working directory or the output redirection could not be set up
};
/// The enumerator's name, e.g. "solved" or "partial_success".
std::string_view to_string(SdpStatus status);

/// CSDP's parameters (written to its param.csdp) and how solve_sdp() treats a partial success and CSDP's output.
struct SdpOptions {
  double axtol = 1e-8;     ///< primal feasibility tolerance (CSDP default)
  double atytol = 1e-8;    ///< dual feasibility tolerance
  double objtol = 1e-8;    ///< relative duality gap tolerance
  double pinftol = 1e8;    ///< primal infeasibility detection threshold
  double dinftol = 1e8;    ///< dual infeasibility detection threshold
  int max_iterations = 100;  ///< CSDP maxiter: interior-point iteration limit (>= 1; reaching it gives SdpStatus::max_iterations)
  /// Accept CSDP's "partial success" (return code 3) as usable. Off: gains must come from a solve
  /// that converged; callers that re-check the certificate independently may turn it on.
  bool accept_partial_success = false;
  bool print_solver_output = false;  ///< let CSDP print its iteration log to stdout
  int print_level = 1;               ///< CSDP printlevel (0 silent, 1 iterations, up to 4)

  /// Empty string when valid, otherwise every problem, one per line.
  std::string validate() const;
};

/// What happened in one solve_sdp() call: status, CSDP's figures, problem sizes and timing.
struct SdpSummary {
  SdpStatus status = SdpStatus::not_run;  ///< The outcome; see usable() for whether y may be used
  /// The reason in words: CSDP's return-code text, the validation problems, or why the equalities or the environment failed.
  std::string message = "solve_sdp was never called";
  int csdp_return_code = -1;        ///< -1: CSDP was not called
  double primal_objective = 0.0;    ///< CSDP's primal objective tr(C X) + c0 (a lower bound; = dual at the optimum)
  double dual_objective = 0.0;      ///< CSDP's dual objective = c^T y + c0 at the returned y (the LMI objective)
  int variables_given = 0;          ///< decision variables of the LmiProblem
  int variables_used = 0;           ///< after eliminating the equalities
  int equalities_given = 0;         ///< scalar equality rows
  double equality_residual = 0.0;   ///< max |E(y)| at the returned y
  int blocks = 0;                   ///< CSDP blocks (PSD constraints, with 1x1 ones merged)
  double solve_time_s = 0.0;        ///< wall time of the whole call, CSDP included
  std::string solver_log;           ///< CSDP's console output (empty if it was printed instead)

  /// True when y may be used: a converged solve, or partial success if the options accepted it.
  bool usable() const { return status == SdpStatus::solved || (status == SdpStatus::partial_success && partial_accepted); }
  bool partial_accepted = false;  ///< status is partial_success and SdpOptions::accept_partial_success was set
  /// One line: status, message, CSDP code, variables given -> used, equalities, blocks, dual objective and time.
  std::string brief_report() const;
};

/// The result of solve_sdp(): the summary and the LMI problem's variables.
struct SdpSolution {
  SdpSummary summary;  ///< How the solve ended; check summary.usable() before reading y
  Vector y;  ///< the LMI problem's variables; empty unless summary.usable()
};

/// Throws ArgumentError for invalid options; problems with the LmiProblem itself come back as
/// SdpStatus::invalid_problem with the reason.
SdpSolution solve_sdp(const lmi::LmiProblem& problem, const SdpOptions& options = {});

}  // namespace hysim
