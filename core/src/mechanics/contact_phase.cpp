#include "hysim/core/mechanics/contact_phase.hpp"

#include <fmt/format.h>

#include <iterator>

namespace hysim {

void append_contact_phase_name(const LinearMechanicalSystem& system, const std::vector<ContactPhase>& phases, std::string& name) {
  name.clear();
  for (std::size_t i = 0; i < phases.size(); ++i) {
    if (phases[i] != ContactPhase::contact) continue;
    name += name.empty() ? "contact:" : "+";
    if (i < system.contact_names.size()) name += system.contact_names[i];
    else fmt::format_to(std::back_inserter(name), "c{}", i);
  }
  if (name.empty()) name = "free";
  else if (phases.size() == 1) name = "contact";
}

std::string contact_phase_name(const LinearMechanicalSystem& system, const std::vector<ContactPhase>& phases) {
  std::string name;
  append_contact_phase_name(system, phases, name);
  return name;
}

std::string contact_event_label(const LinearMechanicalSystem& system, int contact, ContactEvent event) {
  const char* what = event == ContactEvent::impact ? "impact" : event == ContactEvent::closes ? "free->contact" : "contact->free";
  return system.contacts() == 1 ? std::string(what) : fmt::format("{}:{}", system.contact_name(contact), what);
}

}  // namespace hysim
