#pragma once
// Vocabulary shared by the LMI observer designs (PWL: pwl_observer_design.hpp, Lur'e:
// lure_observer_design.hpp): what a design is asked to optimise, how it ended, and the error
// bound its certificate gives.
//
//   PwlObserverDesign d = design_pwl_observer(beam, options);
//   if (d.status == DesignStatus::certified) use(d.L);
//   fmt::print("{}\n", d.brief_report());
//   double bound = d.bound.squared_error_bound(e0.squaredNorm(), t);   // e'e(t) <= this
#include <optional>
#include <string>
#include <string_view>

namespace hysim {

/// The trade-off of Section V of the paper: fast convergence versus small gains.
enum class DesignObjective {
  /// Maximise the coordinate-free decay rate alpha: the LMIs with mu I replaced by alpha P, so
  /// that Vdot <= -alpha V whatever the units of x. Quasi-convex (a generalised eigenvalue
  /// problem), solved by bisection over feasibility problems, with P's conditioning and the gains
  /// bounded. The default: maximising mu itself rewards whatever the units make large and lets
  /// alpha collapse (for the beam, about 1e-4 1/s against 70 1/s).
  max_decay,
  max_mu,       ///< maximise mu (or nu) of the paper's LMIs, P normalised, gains bounded by gain_bound
  min_gain,     ///< minimise the gain size ||P L|| for a fixed mu (or nu)
  feasibility,  ///< any certificate for a fixed mu (or nu), as far inside the LMIs as allowed
};
/// The enumerator's name: "max_decay", "max_mu", "min_gain" or "feasibility".
std::string_view to_string(DesignObjective objective);
/// "decay", "mu" (or "nu"), "gain", "feasible" (the CLI words) or the enum names; nullopt otherwise.
std::optional<DesignObjective> design_objective_from_string(std::string_view text);

/// How a design (or a verification of given gains) ended; `message` of the design says more.
enum class DesignStatus {
  not_run,               ///< no design was attempted (a default-constructed result)
  certified,             ///< gains found (or given) and the certificate passed the independent re-check
  infeasible,            ///< the LMIs have no solution (with the given gains, or at all)
  not_detectable,        ///< some (A_j, C) has an unobservable mode that is not stable: no gain can work
  not_monotone,          ///< the map's slope is below the loop-transformation slope
  solver_failed,         ///< the SDP solver did not converge (its status says why); no gains returned
  certificate_rejected,  ///< the solver converged but the re-check in original coordinates failed
};
/// The enumerator's name ("certified", "infeasible", ...).
std::string_view to_string(DesignStatus status);

/// e(t)'e(t) <= prefactor * e(0)'e(0) * exp(-rate * t), derived from a certificate.
struct ExponentialBound {
  double prefactor = 0.0;  ///< dimensionless
  double rate = 0.0;       ///< 1/s
  std::string formula;     ///< how prefactor and rate follow from the certificate

  /// prefactor * initial_squared_error * exp(-rate * t): the bound on e'e(t) given e'e(0) = initial_squared_error, t in s.
  double squared_error_bound(double initial_squared_error, double t) const;

  /// e'e(t) <= (lambda_max(P) / lambda_min(P)) e'e(0) exp(-alpha t), the bound both designs derive
  /// from V = e'Pe with Vdot <= -alpha V; `derivation` says where alpha comes from. No bound
  /// (prefactor = rate = 0) unless lambda_min(P) > 0 and alpha > 0.
  static ExponentialBound from_lyapunov(double lambda_min_P, double lambda_max_P, double alpha, std::string derivation);
};

}  // namespace hysim
