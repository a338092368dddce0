#pragma once
// What a run-time tool (wmr-hil recorder, ...) joins: a session's domain, profiles and PKI, or a
// bare domain id with the shipped loopback profile.

#include <cstdint>
#include <filesystem>
#include <string>

namespace wmr::launcher {

struct ToolTarget {
  std::uint32_t domain_id = 0;
  std::filesystem::path dds_profiles;  // empty: the shipped loopback profile
  std::filesystem::path dds_security;  // empty: off
  std::uint16_t robot_id = 1;          // the session's, else 1
  bool recorder_enabled = false;       // the session records (a tool may wait for its reader)
  // Who answers live parameter requests (wmr-hil set): the controller's process, which is the
  // serial bridge when the controller is a board (a serial kind).
  std::string parameter_process = "wmr-controller";
};

// A session file (LoadSession): its domain_id, dds_profiles, dds_security, robot_id and whether
// it records; else a domain id "0".."232" with the shipped loopback profile. Throws
// std::runtime_error whose message says what is wrong: "bad session: ..." for a session that does
// not load, "'X' is neither a session file nor a DDS domain id (0..232)" otherwise.
ToolTarget ResolveToolTarget(const std::string& session_or_domain);

}  // namespace wmr::launcher
