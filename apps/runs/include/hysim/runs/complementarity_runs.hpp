#pragma once
// How `hysim simulate` runs a complementarity model of the catalogue (a circuit with ideal diodes,
// hysim/models/complementarity_model.hpp): --solver moreau, the only paradigm these have, is the
// complementarity time-stepping (complementarity_stepping.hpp; --h, default the model's own, and
// --theta, default 1/2). Events are pair switches ("D1:off->on"), modes the pairs that are on.
//
//   const ComplementarityModelEntry* bridge = find_complementarity_model("diode-bridge");
//   RunReport run = run_complementarity_model(*bridge, bridge->defaults(), request);
#include "hysim/runs/model_arguments.hpp"
#include "hysim/runs/run_report.hpp"
#include "hysim/runs/simulate_request.hpp"

namespace hysim::runs {

/// Throws ArgumentError / ModelError for bad input (an initial state the circuit cannot be in).
RunReport run_complementarity_model(const models::ComplementarityModelEntry& entry, const ParameterValues& parameters,
                                    const SimulateRequest& request);

}  // namespace hysim::runs
