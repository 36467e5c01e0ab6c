#include "hysim/core/mechanics/contact_phase.hpp"

#include <fmt/format.h>

#include <iterator>

namespace hysim {

std::string_view to_string(ContactPhase phase) {
  switch (phase) {
    case ContactPhase::free: return "free";
    case ContactPhase::contact: return "contact";
    case ContactPhase::slip: return "slip";
  }
  return "unknown";
}

void append_contact_phase_name(const LinearMechanicalSystem& system, const std::vector<ContactPhase>& phases, std::string& name) {
  append_contact_phase_name(system.contact_names, phases, name);
}

std::string contact_phase_name(const std::vector<std::string>& contact_names, const std::vector<ContactPhase>& phases) {
  std::string name;
  append_contact_phase_name(contact_names, phases, name);
  return name;
}

void append_contact_phase_name(const std::vector<std::string>& contact_names, const std::vector<ContactPhase>& phases, std::string& name) {
  name.clear();
  if (phases.size() == 1) {
    name = to_string(phases[0]);
    return;
  }
  for (const ContactPhase phase : {ContactPhase::contact, ContactPhase::slip}) {
    bool first = true;
    for (std::size_t i = 0; i < phases.size(); ++i) {
      if (phases[i] != phase) continue;
      if (first) {
        if (!name.empty()) name += ',';
        name += to_string(phase);
        name += ':';
        first = false;
      } else {
        name += '+';
      }
      if (i < contact_names.size()) name += contact_names[i];
      else fmt::format_to(std::back_inserter(name), "c{}", i);
    }
  }
  if (name.empty()) name = "free";
}

std::string contact_phase_name(const LinearMechanicalSystem& system, const std::vector<ContactPhase>& phases) {
  std::string name;
  append_contact_phase_name(system, phases, name);
  return name;
}

std::string contact_event_label(int contacts, const std::string& contact_name, ContactEvent event) {
  if (event == ContactEvent::closes) return contact_transition_label(contacts, contact_name, ContactPhase::free, ContactPhase::contact);
  if (event == ContactEvent::opens) return contact_transition_label(contacts, contact_name, ContactPhase::contact, ContactPhase::free);
  return contacts == 1 ? std::string("impact") : fmt::format("{}:impact", contact_name);
}

std::string contact_event_label(const LinearMechanicalSystem& system, int contact, ContactEvent event) {
  return contact_event_label(system.contacts(), system.contact_name(contact), event);
}

std::string contact_transition_label(int contacts, const std::string& contact_name, ContactPhase from, ContactPhase to) {
  return contacts == 1 ? fmt::format("{}->{}", to_string(from), to_string(to))
                       : fmt::format("{}:{}->{}", contact_name, to_string(from), to_string(to));
}

std::string contact_transition_label(const LinearMechanicalSystem& system, int contact, ContactPhase from, ContactPhase to) {
  return contact_transition_label(system.contacts(), system.contact_name(contact), from, to);
}

}  // namespace hysim
