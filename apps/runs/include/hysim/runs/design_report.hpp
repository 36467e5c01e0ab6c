#pragma once
// `hysim design beam|rotor` and Python's hysim.design(): LMI synthesis (or, with verify_paper,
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
};

struct DesignOutcome {
  nlohmann::json json;  ///< what `hysim design --json` prints
  std::string text;     ///< what `hysim design` prints
  bool feasible = false;
};

/// Checks the request (which options belong to which system, objective against a fixed mu/nu)
/// and runs it. Throws ArgumentError naming the problem; an infeasible design is not an error
/// (feasible is false, the status says why).
DesignOutcome design_observer(DesignRequest request);

}  // namespace hysim::runs
