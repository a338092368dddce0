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
};

// "42": domain 42; anything else: a session file (LoadSession), its domain_id, dds_profiles and
// dds_security. Throws std::runtime_error (config::ConfigError for a bad session) naming the
// argument: a number out of 0..232, a file that does not exist.
ToolTarget ResolveToolTarget(const std::string& session_or_domain);

}  // namespace wmr::launcher
