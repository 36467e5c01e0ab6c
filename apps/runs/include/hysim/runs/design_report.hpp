#pragma once
// `hysim design beam|rotor|fe-beam` and Python's hysim.design(): LMI synthesis (or, with verify_paper,
// verification) of the paper's observer gains, with the certificate re-checked in the model's
// original coordinates; the result as the JSON object `hysim design --json` prints and as its text.
//
//   DesignRequest request{.system = "rotor"};
//   request.nu = 0.05;
//   const DesignOutcome d = design_observer(request);   // ArgumentError for arguments that do not fit
//   d.json["certificate"]["alpha"];  d.feasible;
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "hysim/observers/lure_observer_design.hpp"
#include "hysim/observers/pwl_circle_design.hpp"
#include "hysim/observers/pwl_observer_design.hpp"

namespace hysim::runs {

struct DesignRequest {
  /// "beam" (PWL observer, LMIs (4a)-(4b)) or "rotor" (Lur'e observer, LMI (14))
  std::string system;
  std::string objective = "decay";
  bool objective_given = false;
  std::optional<double> mu;
  std::optional<double> nu;
  std::optional<double> kappa;
  std::optional<double> gain_bound;
  bool verify_paper = false;
  bool solver_output = false;
  std::string loop_slope = "exact";  ///< rotor: "exact" (from the friction law) or "paper" (m = -0.02)
  /// fe-beam: the modal reduction's number of modes (2 states each), 1..112; default 24
  std::optional<int> modes;
  bool full = false;                  ///< fe-beam: all 112 modes, the 224-state model (in its modal basis)
  bool physical = false;              ///< fe-beam with full: the model in its physical coordinates (w, theta per node) instead
  std::optional<double> gain_weight;  ///< fe-beam: CircleDesignOptions::gain_weight
  std::optional<double> target_alpha; ///< fe-beam: CircleDesignOptions::target_alpha (a slower design, smaller gains)
  bool compare_sdp = false;           ///< fe-beam: also CSDP's largest alpha for the same gain (verify_pwl_gains_rate)
};

struct DesignOutcome {
  nlohmann::json json;  ///< what `hysim design --json` prints
  std::string text;     ///< what `hysim design` prints
  bool feasible = false;
  /// fe-beam: the matrices anyone can re-check the certificate with (A1, A2, C, H, L, P, lambda);
  /// what --certificate-out writes. Null otherwise.
  nlohmann::json certificate_matrices;
};

/// The PWL design options of a request (objective, mu, kappa, gain_bound, solver output), checked:
/// ArgumentError naming the problem. For a PWL plant of the user's as for the paper's beam.
PwlDesignOptions pwl_design_options(const DesignRequest& request);
/// A PWL observer design (synthesis or verification) as `hysim design beam --json` prints it, less
/// the beam's own keys (system, paper_gains, problem): mode, objective, status, message, feasible,
/// gains, gain_norms, certificate, bound, solve_time_s, solver, scaling.
nlohmann::json pwl_design_json(const PwlObserverDesign& design, const PwlDesignOptions& options);

/// A Lur'e observer design as `hysim design rotor --json` prints it, less the rotor's own keys
/// (system, paper_gains, problem, monotonicity).
nlohmann::json lure_design_json(const LureObserverDesign& design, const LureDesignOptions& options);

/// A circle-criterion design (pwl_circle_design.hpp) as `hysim design fe-beam --json` prints it,
/// less the beam's keys (system, modes, states, model): the PWL design's keys (no solver) and
/// method, gain_weight, alpha_bracket, hamiltonian_tests, riccati_residual, synthesis_alpha,
/// times_s, basis, basis_condition, similarity_residual.
nlohmann::json circle_design_json(const CircleObserverDesign& design, const CircleDesignOptions& options);
/// The matrices the certificate of a circle design speaks about, as --certificate-out writes them:
/// A1, A2, C, H, L (in the eigen-basis when the design used one), V (or null), plant_coordinates,
/// P, lambda, alpha, passed, how_to_check.
nlohmann::json circle_certificate_matrices(const PwlSystem& plant, const CircleObserverDesign& design);

/// `hysim design fe-beam`: the finite-element beam (models/fe_beam.hpp) in its modal basis, reduced
/// to request.modes modes or full; a common gain designed and certified by the circle criterion
/// (pwl_circle_design.hpp), no SDP unless compare_sdp. Throws ArgumentError for options that do not
/// belong to it.
DesignOutcome design_fe_beam(const DesignRequest& request);

/// Checks the request (which options belong to which system, objective against a fixed mu/nu)
/// and runs it. Throws ArgumentError naming the problem; an infeasible design is not an error
/// (feasible is false, the status says why).
DesignOutcome design_observer(DesignRequest request);

}  // namespace hysim::runs
