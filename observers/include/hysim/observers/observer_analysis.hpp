#pragma once
// Figures of a plant + observer run, read off its hybrid arc (either paradigm):
//
//   HybridArc arc;  simulate_event_driven(couple_pwl_plant_and_observer(beam, {L1, L2}), ctx, opt, arc);
//   for (auto& [mode, seconds] : mode_times(arc)) ...           // "mode1|mode2" -> 0.31 s (error mode of (3))
//   long plant = component_switches(arc, 0, '|');               // switches of the plant's mode
//   long observer = component_switches(arc, 1, '|');            // ... of the observer's
//   // a Moreau run of plant_and_observer(): phases "slip+,stick", separator ','
//   double ts = settling_time(times, e_o, 0.01);                // last |e_o| > 1 % of its peak
//
// A mode name of a coupled run joins the component modes with '|' (couple()), a phase of a
// Moreau run joins the map components' regions with ',' (DiagonalMap::phase_names()).
#include <string>
#include <utility>
#include <vector>

#include "hysim/core/hybrid_arc.hpp"

namespace hysim {

/// Time spent in each mode of the arc, in the arc's mode order (modes never visited get 0). The
/// interval between two consecutive samples counts for the mode of the later one (at a jump the
/// two samples share their time, so nothing is counted twice).
std::vector<std::pair<std::string, double>> mode_times(const HybridArc& arc);

/// Number of events at which field `component` of the mode name (split at `separator`) changes:
/// the switches of one component of a product run. Throws ArgumentError if a mode name has no
/// such field.
long component_switches(const HybridArc& arc, std::size_t component, char separator);

/// The last time t_i with |signal_i| > fraction * max |signal| (the settling time of an error
/// signal; t.front() if it never exceeds, NaN for empty input). Throws ArgumentError for
/// different lengths or fraction outside (0, 1).
double settling_time(const std::vector<double>& t, const std::vector<double>& signal, double fraction = 0.01);

}  // namespace hysim
