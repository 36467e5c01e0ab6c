#pragma once
// The models the catalogue (hysim/models/catalogue.hpp) starts with; catalogue.cpp adds them, with
// the same checks as a user's model, when the catalogue is first used.
//
//   for (HybridModelEntry& e : built_in_hybrid_models()) ...;   // thermostat, box-billiard
#include <vector>

#include "hysim/models/catalogue.hpp"

namespace hysim::models {

std::vector<HybridModelEntry> built_in_hybrid_models();
std::vector<InclusionModelEntry> built_in_inclusion_models();
std::vector<MechanicalModelEntry> built_in_mechanical_models();
std::vector<ComplementarityModelEntry> built_in_complementarity_models();

}  // namespace hysim::models
