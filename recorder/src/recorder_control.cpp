#include "wmr/recorder/recorder_control.hpp"

namespace wmr::recorder {

std::optional<ControlCommand> ParseControlCommand(std::string_view name) {
  if (name == "pause") return ControlCommand::kPause;
  if (name == "resume") return ControlCommand::kResume;
  if (name == "split") return ControlCommand::kSplit;
  if (name == "snapshot") return ControlCommand::kSnapshot;
  if (name == "status") return ControlCommand::kStatus;
  return std::nullopt;
}

std::string_view ControlCommandName(ControlCommand c) {
  switch (c) {
    case ControlCommand::kPause:
      return "pause";
    case ControlCommand::kResume:
      return "resume";
    case ControlCommand::kSplit:
      return "split";
    case ControlCommand::kSnapshot:
      return "snapshot";
    case ControlCommand::kStatus:
      return "status";
  }
  return "?";
}

ControlDecision Decide(const ControlState& state, ControlCommand command) {
  switch (command) {
    case ControlCommand::kPause:
      if (state.paused) return {true, false, "already paused"};
      return {true, true,
              state.snapshot_mode ? "paused: nothing is buffered or written until resume"
                                  : "paused: nothing is written until resume"};
    case ControlCommand::kResume:
      if (!state.paused) return {true, false, "not paused"};
      return {true, true, "resumed"};
    case ControlCommand::kSplit:
      if (state.snapshot_mode) {
        return {false, false,
                "refused: a recorder in snapshot mode writes one file per event (ask for a "
                "snapshot)"};
      }
      return {true, true, "split"};
    case ControlCommand::kSnapshot:
      if (!state.snapshot_mode) {
        return {false, false,
                "refused: this recorder records everything (start it with --mode snapshot to keep "
                "only the seconds around an event; ask for a split to start a new file)"};
      }
      if (state.paused) return {false, false, "refused: paused (resume first)"};
      return {true, true, "snapshot"};
    case ControlCommand::kStatus:
      return {true, false, "status"};
  }
  return {false, false, "refused: unknown command"};
}

}  // namespace wmr::recorder
