#pragma once
// The paper's two observer experiments (Doris et al. 2008, Fig. 3: beam, Fig. 6: rotor) set up
// from the models and the gains (paper_gains.hpp) and run through observer_experiment.hpp; what
// `hysim observe` and `hysim reproduce` run. Findings (where the framework disagrees with the
// paper) are computed from the design functions and the run, never hard-coded.
//
//   ObserveRequest request{.system = PaperSystem::beam, .integration = ObserverIntegration::sampled, .h = 1e-4};
//   BeamOutcome beam = run_beam(request);
//   beam.result.settling_time_s;  beam.findings;
#include <optional>
#include <string>
#include <vector>

#include "hysim/experiments/paper_gains.hpp"
#include "hysim/observers/observer_experiment.hpp"

namespace hysim::experiments {

/// What `hysim observe` asks for: which system, how plant and observer are integrated, the step, horizon and gains.
struct ObserveRequest {
  PaperSystem system = PaperSystem::beam;  ///< the beam (run_beam, Fig. 3) or the rotor (run_rotor, Fig. 6)
  ObserverIntegration integration = ObserverIntegration::monolithic;  ///< one coupled system, or the observer sampled every h
  std::optional<double> h = std::nullopt;      ///< default: 1e-4 (beam), 1e-3 (rotor)
  std::optional<double> t_end = std::nullopt;  ///< default: 2 s (beam), 10 s (rotor), as in the paper
  std::string gains = "paper";                 ///< "paper", "designed" or a gains file (load_gains)

  /// Throws ArgumentError for a non-positive or non-finite h or t_end, or h > t_end.
  void validate() const;
};

/// The beam experiment of Fig. 3 as run: the request, the values used, the gains, the run and the findings.
struct BeamOutcome {
  ObserveRequest request;  ///< as given
  /// The step used [s]: request.h, or its default.
  double h = 0.0, t_end = 0.0;  ///< the horizon used [s]: request.t_end, or its default
  ObserverGains gains;  ///< certified: (4a)-(4b) hold for them
  PwlExperimentResult result;  ///< the run of the plant and the observer (2) from the paper's x0 and xhat0
  std::vector<std::string> findings;  ///< where the framework disagrees with the paper or the gains fail their LMIs, one each
};

/// The rotor experiment of Fig. 6 as run: the request, the values used, the gains and their bounds, the run and the findings.
struct RotorOutcome {
  ObserveRequest request;  ///< as given
  /// The step used [s]: request.h, or its default.
  double h = 0.0, t_end = 0.0;  ///< the horizon used [s]: request.t_end, or its default
  ObserverGains gains;  ///< certified: (14) holds for them; gains.bound is the bound the run is held to
  double printed_rate = 0.0;  ///< (12) as printed: lambda_min(Q) / lambda_min(P) (when certified)
  LureExperimentResult result;  ///< the run of the plant and the observer (10) under the paper's constant input
  std::vector<std::string> findings;  ///< where the framework disagrees with the paper or the gains fail their LMIs, one each
};

/// Runs the beam experiment as `request` says (its system is not consulted); throws on a bad request, gains or run.
BeamOutcome run_beam(const ObserveRequest& request);
/// Runs the rotor experiment as `request` says (its system is not consulted); throws on a bad request, gains or run.
RotorOutcome run_rotor(const ObserveRequest& request);

}  // namespace hysim::experiments
