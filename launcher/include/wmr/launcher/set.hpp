#pragma once
// wmr-hil set: sends one live parameter change (issue 15) to a running wmr-controller over
// wmr/parameter_request and waits for its answer on wmr/parameter_answer. launcher/README.md,
// "Live parameters".

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "wmr/msg/wmr.h"

namespace wmr::launcher {

struct SetOptions {
  /// A session file (its domain_id, robot_id, dds_profiles, dds_security) or a domain id.
  std::string target;
  std::vector<std::string> assignments;   ///< "controller.gains.k1=2.0" ...
  std::optional<std::uint64_t> at_seq;    ///< apply before this sample's update; none: next one
  std::optional<std::uint16_t> robot_id;  ///< overrides the session's (default 1)
  std::filesystem::path profiles;         ///< overrides the session's dds_profiles
  /// The process the request is for; none: the session's (wmr-serial-bridge when its controller
  /// is a board, else wmr-controller), or wmr-controller for a bare domain id.
  std::optional<std::string> process;
  double timeout_s{10.0};  ///< for the controller to appear, then for the answer
  /// wmr/parameter_request readers to wait for before writing: the controller's, and the
  /// recorder's when the session records (so the request is in the recording). Default: 1, or
  /// with a session file 1 + components.recorder.enabled.
  std::optional<int> readers;
};

/// The line printed for an answer: "applied at seq 1200 (t = 12 s): request 7", "rejected (out of
/// range): ...".
std::string DescribeAnswer(const msg::ParameterAnswer& answer);

/// Sends the change and prints its answers on stdout. Returns 0 when applied; 2 for a malformed
/// command line or a rejection (the reason printed); 3 when no controller answered within the
/// timeout (what was waited for printed). Throws std::runtime_error if DDS set-up fails.
int RunSet(const SetOptions& options);

}  // namespace wmr::launcher
