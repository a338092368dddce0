#pragma once
// The command gate's counters and events as the stats files of wmr-plant and wmr-serial-bridge
// hold them ("command_gate", README.md).

#include <nlohmann/json.hpp>

#include "wmr/gate/command_gate.hpp"

namespace wmr::gate {

// {"commands": {verdict: count, ...}, "writer_switches", "followed_writer", "events"}.
nlohmann::json ToJson(const CommandGate& gate);

}  // namespace wmr::gate
