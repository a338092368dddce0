#include "wmr/gate/gate_json.hpp"

namespace wmr::gate {

nlohmann::json ToJson(const CommandGate& gate) {
  const GateCounters& n = gate.counters();
  nlohmann::json by_verdict = nlohmann::json::object();
  for (int i = 0; i < kVerdictCount; ++i) {
    by_verdict[Name(static_cast<Verdict>(i))] = n.by_verdict[i];
  }
  nlohmann::json events = nlohmann::json::array();
  for (const FollowEvent& e : gate.events()) {
    events.push_back({{"event", e.first ? "follow" : "switch"},
                      {"sample", e.sample},
                      {"writer", ToString(e.writer)}});
  }
  return {
      {"commands", by_verdict},
      {"writer_switches", n.writer_switches},
      {"followed_writer", gate.following() ? nlohmann::json(ToString(gate.followed())) : nullptr},
      {"events", events}};
}

}  // namespace wmr::gate
