#pragma once
// What `hysim observe` and `hysim reproduce` print and write of the paper's observer experiments
// (experiments/paper_observe.hpp runs them): the JSON summary and the CSV of a run.
//
//   const BeamOutcome beam = run_beam({.system = PaperSystem::beam, .integration = ObserverIntegration::sampled});
//   fmt::print("{}\n", beam_json(beam).dump(2));
//   write_beam_csv("out/beam_sampled.csv", beam);
#include <nlohmann/json.hpp>
#include <string>

#include "hysim/experiments/paper_observe.hpp"

namespace hysim::runs {

using experiments::BeamOutcome;
using experiments::run_beam;
using experiments::run_rotor;
using experiments::ObserveRequest;
using experiments::PaperSystem;
using experiments::RotorOutcome;

nlohmann::json beam_json(const BeamOutcome& outcome);
nlohmann::json rotor_json(const RotorOutcome& outcome);

/// t, y2, yhat2, e_o, error mode; atomically (OutputFile).
void write_beam_csv(const std::string& path, const BeamOutcome& outcome);
/// t, x1..xn, xhat1..xhatn, e'e, bound; atomically.
void write_rotor_csv(const std::string& path, const RotorOutcome& outcome);

}  // namespace hysim::runs
