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

struct ObserveRequest {
  PaperSystem system = PaperSystem::beam;
  ObserverIntegration integration = ObserverIntegration::monolithic;
  std::optional<double> h = std::nullopt;      ///< default: 1e-4 (beam), 1e-3 (rotor)
  std::optional<double> t_end = std::nullopt;  ///< default: 2 s (beam), 10 s (rotor), as in the paper
  std::string gains = "paper";                 ///< "paper", "designed" or a gains file (load_gains)

  /// Throws ArgumentError for a non-positive or non-finite h or t_end, or h > t_end.
  void validate() const;
};

struct BeamOutcome {
  ObserveRequest request;
  double h = 0.0, t_end = 0.0;
  ObserverGains gains;  ///< certified: (4a)-(4b) hold for them
  PwlExperimentResult result;
  std::vector<std::string> findings;
};

struct RotorOutcome {
  ObserveRequest request;
  double h = 0.0, t_end = 0.0;
  ObserverGains gains;  ///< certified: (14) holds for them; gains.bound is the bound the run is held to
  double printed_rate = 0.0;  ///< (12) as printed: lambda_min(Q) / lambda_min(P) (when certified)
  LureExperimentResult result;
  std::vector<std::string> findings;
};

BeamOutcome run_beam(const ObserveRequest& request);
RotorOutcome run_rotor(const ObserveRequest& request);

}  // namespace hysim::experiments
