#pragma once

// The exit codes of every wmr-hil process (wmr-plant, wmr-controller, wmr-record, wmr-replay,
// wmr-export, wmr-plot, wmr-latency, wmr-sim, wmr-board-sim, wmr-serial-bridge, wmr-hil): one
// number, one meaning, so the launcher (and a shell script) can decode any child's exit. The
// numbers are the ones these processes returned before they shared this table; the one clash
// (wmr-replay and wmr-export --compare used 3 for "another error") moved to kError.

namespace wmr::app {

enum class ExitCode : int {
  kOk = 0,
  // An error: set-up failed (DDS, I/O), a process of a session failed, or the result is not what
  // was asked for (wmr-replay diverged, wmr-export --compare found a difference, wmr-verdict).
  kError = 1,
  kBadInput = 2,     // bad configuration, command line, input file or installation
  kMissingPeer = 3,  // a DDS peer never appeared within the startup timeout
  kPeerLost = 4,     // a DDS peer was lost during the run
  // The DDS teardown did not return within its bound (dds::Node); the process exits anyway.
  kTeardownHung = 70,
  kInterrupted = 130,  // SIGINT or SIGTERM to wmr-hil (the shell's 128 + SIGINT)
};

constexpr int ToInt(ExitCode code) noexcept { return static_cast<int>(code); }

// What a code means, in a few words ("a peer never appeared within the startup timeout").
constexpr const char* Describe(ExitCode code) noexcept {
  switch (code) {
    case ExitCode::kOk:
      return "ok";
    case ExitCode::kError:
      return "error";
    case ExitCode::kBadInput:
      return "bad configuration or usage";
    case ExitCode::kMissingPeer:
      return "a peer never appeared within the startup timeout";
    case ExitCode::kPeerLost:
      return "a peer was lost during the run";
    case ExitCode::kTeardownHung:
      return "the DDS teardown hung";
    case ExitCode::kInterrupted:
      return "interrupted";
  }
  return nullptr;
}

// Describe() of an exit status as a process returned it; nullptr for a number not in the table.
constexpr const char* DescribeExit(int code) noexcept {
  switch (code) {
    case ToInt(ExitCode::kOk):
    case ToInt(ExitCode::kError):
    case ToInt(ExitCode::kBadInput):
    case ToInt(ExitCode::kMissingPeer):
    case ToInt(ExitCode::kPeerLost):
    case ToInt(ExitCode::kTeardownHung):
    case ToInt(ExitCode::kInterrupted):
      return Describe(static_cast<ExitCode>(code));
    default:
      return nullptr;
  }
}

}  // namespace wmr::app
