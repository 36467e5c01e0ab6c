#pragma once
// The phases of a mechanical system's contacts and the names both paradigms give them, so the
// event logs of Moreau–Jean (moreau_jean.hpp) and of the event-driven impact solver
// (impact_event_driven.hpp) compare label for label:
//   modes   "free" (no contact held), "contact" (the one contact of a system held), "slip" (held
//           and sliding, with friction), "contact:c0+c4" (the held contacts of a system with
//           several), "contact:c0,slip:c1+c2" (held, sticking or frictionless; held, sliding);
//   events  "impact", "free->contact", "contact->free", and with friction "contact->slip",
//           "slip->contact", "free->slip", "slip->free", prefixed "<contact>:" when the system
//           has more than one contact ("b3|b4:impact").
#include <string>
#include <string_view>
#include <vector>

#include "hysim/core/mechanics/linear_mechanical_system.hpp"

namespace hysim {

/// free: open, or touching without force; contact: held (g = 0, U = 0, a compressive force),
/// and for a contact with friction, sticking (U_T = 0); slip: held and sliding (U_T != 0, the
/// friction impulse on the boundary of its cone).
enum class ContactPhase : char { free = 0, contact = 1, slip = 2 };
/// "free", "contact" or "slip"; "unknown" for a value outside the enumeration.
std::string_view to_string(ContactPhase phase);

/// A contact's events, as contact_event_label names them: impact (a Newton impact, "impact"), closes (free -> contact,
/// "free->contact"), opens (contact -> free, "contact->free"); prefixed "<contact>:" when the system has several contacts.
enum class ContactEvent { impact, closes, opens };

/// The mode name of a phase combination (see above), written into `name` (its capacity reused).
/// contact_names: one per contact, or empty for "c0", "c1", ... (the Lagrangian description's
/// names go here; the linear one's through the overloads).
void append_contact_phase_name(const std::vector<std::string>& contact_names, const std::vector<ContactPhase>& phases, std::string& name);
/// The same, with the contact names of `system` (LinearMechanicalSystem::contact_names).
void append_contact_phase_name(const LinearMechanicalSystem& system, const std::vector<ContactPhase>& phases, std::string& name);
/// The mode name of a phase combination of `system`, returned as a new string (see append_contact_phase_name).
std::string contact_phase_name(const LinearMechanicalSystem& system, const std::vector<ContactPhase>& phases);
/// The mode name of a phase combination, returned as a new string; contact_names as for append_contact_phase_name.
std::string contact_phase_name(const std::vector<std::string>& contact_names, const std::vector<ContactPhase>& phases);

/// The event label of contact i (see above), of a system with `contacts` contacts.
std::string contact_event_label(int contacts, const std::string& contact_name, ContactEvent event);
/// The event label of contact `contact` of `system`, which names it by LinearMechanicalSystem::contact_name().
std::string contact_event_label(const LinearMechanicalSystem& system, int contact, ContactEvent event);
/// The label of contact i's phase change from -> to ("contact->slip", "b0:free->slip").
std::string contact_transition_label(int contacts, const std::string& contact_name, ContactPhase from, ContactPhase to);
/// The label of the phase change from -> to of contact `contact` of `system`, named by LinearMechanicalSystem::contact_name().
std::string contact_transition_label(const LinearMechanicalSystem& system, int contact, ContactPhase from, ContactPhase to);

}  // namespace hysim
