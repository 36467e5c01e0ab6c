#pragma once
// The paper's two observer experiments (Doris et al. 2008, Fig. 3 and Fig. 6) set up from the
// models and run through observer_experiment.hpp, shared by `hysim observe` and `hysim reproduce`.
// Findings (where the framework disagrees with the paper) are computed here from the design
// functions, never hard-coded.
//
//   ObserveRequest request{.system = "beam", .coupling = Coupling::sampled, .h = 1e-4};
//   BeamOutcome beam = run_beam(request);
//   fmt::print("{}\n", beam_json(beam).dump(2));
//   write_beam_csv("out/beam_sampled.csv", beam);
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "hysim/observers/observer_experiment.hpp"

namespace hysim::cli {

struct ObserveRequest {
  std::string system;                   ///< "beam" or "rotor"
  Coupling coupling = Coupling::monolithic;
  std::optional<double> h = std::nullopt;      ///< default: 1e-4 (beam), 1e-3 (rotor)
  std::optional<double> t_end = std::nullopt;  ///< default: 2 s (beam), 10 s (rotor), as in the paper
  std::string gains = "paper";          ///< "paper", "designed" or a JSON file
};

/// Throws ArgumentError for an unknown system, a non-positive h or t_end.
void validate(const ObserveRequest& request);

struct BeamOutcome {
  ObserveRequest request;
  double h = 0.0, t_end = 0.0;
  std::vector<Matrix> gains;
  bool gains_certified = false;        ///< (4a)-(4b) hold for the gains used
  std::string certificate_message;
  PwlExperimentResult result;
  std::vector<std::string> findings;
};

struct RotorOutcome {
  ObserveRequest request;
  double h = 0.0, t_end = 0.0;
  Matrix L, K;
  bool gains_certified = false;        ///< (14) holds for the gains used
  double certified_rate = 0.0, printed_rate = 0.0, prefactor = 0.0;
  LureExperimentResult result;
  std::vector<std::string> findings;
};

BeamOutcome run_beam(const ObserveRequest& request);
RotorOutcome run_rotor(const ObserveRequest& request);

nlohmann::json beam_json(const BeamOutcome& outcome);
nlohmann::json rotor_json(const RotorOutcome& outcome);

/// t, y2, yhat2, e_o, error mode; atomically (OutputFile).
void write_beam_csv(const std::string& path, const BeamOutcome& outcome);
/// t, x1..xn, xhat1..xhatn, e'e, bound; atomically.
void write_rotor_csv(const std::string& path, const RotorOutcome& outcome);

}  // namespace hysim::cli
