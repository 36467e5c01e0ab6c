#pragma once
// How `hysim simulate` runs a mechanical model of the catalogue (hysim/models/catalogue.hpp):
//   --solver event        : ImpactEventDriven (impacts as jumps, Zeno completed), on CVODE
//   --solver moreau-jean  : Moreau–Jean time-stepping (--h, --theta, --gamma)
//   --solver hybrid       : event-driven between accumulations, Moreau–Jean through them
//                           (simulate_impacts_hybrid; both sets of options apply), switches in
//                           the JSON under `switches`
// Both give the same RunReport (run_report.hpp) with events labelled alike ("impact",
// "free->contact", ...); the event-driven JSON adds `accumulations` ({contact, t_inf, impacts,
// ratio, spread, skipped_height}), Moreau–Jean its step figures.
//
//   const MechanicalModelEntry* osc = find_mechanical_model("impact-oscillator");
//   RunReport run = run_mechanical_model(*osc, osc->defaults(), request);
#include "hysim/runs/model_arguments.hpp"
#include "hysim/runs/run_report.hpp"
#include "hysim/runs/simulate_request.hpp"

namespace hysim::runs {

/// Runs the model with request.solver ("event", "moreau-jean" or "hybrid"). Throws ArgumentError /
/// ModelError for bad input.
RunReport run_mechanical_model(const models::MechanicalModelEntry& entry, const ParameterValues& parameters,
                               const SimulateRequest& request);

}  // namespace hysim::runs
