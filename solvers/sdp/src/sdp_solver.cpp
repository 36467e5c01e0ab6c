#include <fmt/format.h>

#include <chrono>
#include <cmath>

#include "csdp_problem.hpp"
#include "csdp_session.hpp"
#include "equality_elimination.hpp"
#include "hysim/core/errors.hpp"
#include "hysim/core/lmi/eigen_checks.hpp"
#include "hysim/solvers/sdp.hpp"

namespace hysim {
namespace {

SdpStatus status_of_csdp(int code) {
  switch (code) {
    case 0: return SdpStatus::solved;
    case 1: return SdpStatus::unbounded;   // CSDP: primal infeasible, so our (dual) LMI problem is unbounded
    case 2: return SdpStatus::infeasible;  // CSDP: dual infeasible, i.e. no y satisfies the LMIs
    case 3: return SdpStatus::partial_success;
    case 4: return SdpStatus::max_iterations;
    default: return SdpStatus::numerical_failure;
  }
}

std::string_view csdp_code_text(int code) {
  switch (code) {
    case 0: return "success";
    case 1: return "primal infeasible";
    case 2: return "dual infeasible";
    case 3: return "partial success: solution found, full accuracy not achieved";
    case 4: return "maximum iterations reached";
    case 5: return "stuck at the edge of primal feasibility";
    case 6: return "stuck at the edge of dual feasibility";
    case 7: return "lack of progress";
    case 8: return "X, Z or O singular";
    case 9: return "NaN or Inf detected";
    default: return "unknown return code";
  }
}

double max_equality_residual(const lmi::LmiProblem& problem, const Vector& y) {
  double worst = 0.0;
  for (const auto& eq : problem.equalities()) worst = std::max(worst, eq.E.evaluate(y).cwiseAbs().maxCoeff());
  return worst;
}

}  // namespace

std::string_view to_string(SdpStatus status) {
  switch (status) {
    case SdpStatus::not_run: return "not_run";
    case SdpStatus::solved: return "solved";
    case SdpStatus::infeasible: return "infeasible";
    case SdpStatus::unbounded: return "unbounded";
    case SdpStatus::partial_success: return "partial_success";
    case SdpStatus::max_iterations: return "max_iterations";
    case SdpStatus::numerical_failure: return "numerical_failure";
    case SdpStatus::invalid_problem: return "invalid_problem";
    case SdpStatus::environment_error: return "environment_error";
  }
  return "unknown";
}

std::string SdpOptions::validate() const {
  std::string problems;
  auto note = [&](const std::string& line) { problems += (problems.empty() ? "" : "\n") + line; };
  auto positive = [&](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) note(fmt::format("SdpOptions: {} = {} must be positive and finite", name, v));
  };
  positive(axtol, "axtol");
  positive(atytol, "atytol");
  positive(objtol, "objtol");
  positive(pinftol, "pinftol");
  positive(dinftol, "dinftol");
  if (max_iterations < 1) note(fmt::format("SdpOptions: max_iterations = {} must be >= 1", max_iterations));
  if (print_level < 0 || print_level > 4) note(fmt::format("SdpOptions: print_level = {} must be in 0..4", print_level));
  return problems;
}

std::string SdpSummary::brief_report() const {
  return fmt::format("SDP {}: {} (CSDP code {}, {} variables -> {} after {} equalities, {} blocks, objective {:.6g}, {:.3f} s)",
                     to_string(status), message, csdp_return_code, variables_given, variables_used, equalities_given, blocks,
                     dual_objective, solve_time_s);
}

SdpSolution solve_sdp(const lmi::LmiProblem& problem, const SdpOptions& options) {
  if (const std::string bad = options.validate(); !bad.empty()) throw ArgumentError(bad);
  const auto start = std::chrono::steady_clock::now();
  SdpSolution solution;
  SdpSummary& summary = solution.summary;
  summary.variables_given = problem.variable_count();
  auto finish = [&](SdpStatus status, std::string message) {
    summary.status = status;
    summary.partial_accepted = status == SdpStatus::partial_success && options.accept_partial_success;
    summary.message = std::move(message);
    summary.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!summary.usable()) solution.y = Vector();
    return solution;
  };

  if (const std::string bad = problem.validate(); !bad.empty()) return finish(SdpStatus::invalid_problem, bad);
  sdp_detail::ReductionOutcome reduction = sdp_detail::reduce(problem);
  for (const auto& eq : problem.equalities()) summary.equalities_given += eq.E.rows() * eq.E.cols();
  if (reduction.infeasible) return finish(SdpStatus::infeasible, reduction.failure);
  if (reduction.unbounded) return finish(SdpStatus::unbounded, reduction.failure);
  const sdp_detail::ReducedProblem& reduced = *reduction.problem;
  summary.variables_used = reduced.variable_count();
  summary.blocks = static_cast<int>(reduced.blocks.size());

  if (reduced.variable_count() == 0) {
    // Nothing to optimise: the equalities fix every variable; the LMIs hold or they do not.
    solution.y = reduced.y_particular;
    double worst = 0.0;
    for (const auto& b : reduced.blocks) worst = std::min(worst, lmi::min_eigenvalue(b.constant));
    summary.dual_objective = summary.primal_objective = problem.objective_gradient().dot(solution.y) + problem.objective_constant();
    summary.equality_residual = max_equality_residual(problem, solution.y);
    if (worst < -1e-12) return finish(SdpStatus::infeasible, fmt::format("{} (smallest eigenvalue {:.3g})", reduction.failure, worst));
    return finish(SdpStatus::solved, reduction.failure);
  }
  if (const std::string bad = sdp_detail::validate_for_csdp(reduced); !bad.empty())
    return finish(SdpStatus::invalid_problem, "not handed to CSDP: " + bad);

  sdp_detail::CsdpOutcome outcome;
  {
    sdp_detail::CsdpSession session(options);
    if (!session.failure().empty()) {
      session.finish();
      return finish(SdpStatus::environment_error, session.failure());
    }
    outcome = sdp_detail::run_csdp(reduced);
    summary.solver_log = session.finish();
  }
  summary.csdp_return_code = outcome.return_code;
  summary.blocks = outcome.blocks;
  summary.primal_objective = outcome.primal_objective;
  summary.dual_objective = outcome.dual_objective;
  if (outcome.w.allFinite()) {
    solution.y = reduced.original_variables(outcome.w);
    summary.equality_residual = max_equality_residual(problem, solution.y);
  }
  const SdpStatus status = status_of_csdp(outcome.return_code);
  if (!solution.y.allFinite() && status == SdpStatus::solved)
    return finish(SdpStatus::numerical_failure, "CSDP reported success but returned non-finite values");
  return finish(status, std::string(csdp_code_text(outcome.return_code)));
}

}  // namespace hysim
