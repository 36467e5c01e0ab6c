#pragma once
// JSON views of a hybrid arc, shared by the subcommands that print runs.
#include <nlohmann/json.hpp>

#include "hysim/core/hybrid_arc.hpp"

namespace hysim::cli {

/// The event log as [{t, j, from, to, guard}, ...].
nlohmann::json events_json(const HybridArc& arc);

}  // namespace hysim::cli
