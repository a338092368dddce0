#pragma once
// What wmr-record does with a request (pause, resume, split, snapshot, status) in the state it is
// in: pure, so the rules are tested without a participant. recorder/README.md, "Control".

#include <optional>
#include <string>
#include <string_view>

namespace wmr::recorder {

enum class ControlCommand { kPause, kResume, kSplit, kSnapshot, kStatus };

// "pause", "resume", "split", "snapshot", "status"; empty for anything else.
std::optional<ControlCommand> ParseControlCommand(std::string_view name);
std::string_view ControlCommandName(ControlCommand c);

struct ControlState {
  bool snapshot_mode = false;
  bool paused = false;
};

struct ControlDecision {
  bool ok = false;      // the request is accepted (false: refused, `message` says why)
  bool act = false;     // there is something to do (an accepted request can be a no-op)
  std::string message;  // what is done, or why not
};

ControlDecision Decide(const ControlState& state, ControlCommand command);

}  // namespace wmr::recorder
