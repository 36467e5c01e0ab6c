#include "arc_json.hpp"

namespace hysim::cli {

nlohmann::json events_json(const HybridArc& arc) {
  nlohmann::json events = nlohmann::json::array();
  for (std::size_t k = 0; k < arc.events().size(); ++k) {
    const EventRecord& e = arc.events()[k];
    events.push_back({{"t", e.time},
                      {"j", e.jump_index},
                      {"from", arc.mode_names()[e.from]},
                      {"to", arc.mode_names()[e.to]},
                      {"guard", arc.event_label(k)}});
  }
  return events;
}

}  // namespace hysim::cli
