#pragma once
// wmr-hil recorder: asks a running wmr-record to pause, resume, split, write a snapshot or say its
// state, over wmr/recorder/request, and prints its answer from wmr/recorder/status.
// recorder/README.md, "Control".

#include <chrono>
#include <iosfwd>
#include <string>

#include "wmr/launcher/tool_target.hpp"

namespace wmr::launcher {

struct RecorderRequestOptions {
  ToolTarget target;
  std::string recorder = "wmr-record";      // its --name
  std::string command;                      // pause, resume, split, snapshot, status
  std::string reason;                       // kept in the file with the request
  std::chrono::milliseconds timeout{5000};  // for the recorder to appear and to answer
};

// Sends one request and waits for the status that answers it (its request id). Prints the status
// to `out`. Exit codes (app::ExitCode): 0 done, 1 refused by the recorder, 2 bad arguments,
// 3 no recorder of that name answered within the timeout.
int SendRecorderRequest(const RecorderRequestOptions& o, std::ostream& out, std::ostream& err);

}  // namespace wmr::launcher
