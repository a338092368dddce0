#include "wmr/launcher/tool_target.hpp"

#include <charconv>
#include <stdexcept>

#include "wmr/launcher/session.hpp"

namespace wmr::launcher {

ToolTarget ResolveToolTarget(const std::string& arg) {
  std::uint32_t domain = 0;
  const char* end = arg.data() + arg.size();
  const auto [ptr, ec] = std::from_chars(arg.data(), end, domain);
  if (!arg.empty() && ptr == end) {
    if (ec != std::errc() || domain > 232) {
      throw std::runtime_error("domain id " + arg + " is out of range (0..232)");
    }
    return {.domain_id = domain, .dds_profiles = {}, .dds_security = {}};
  }
  if (!std::filesystem::exists(arg)) {
    throw std::runtime_error(arg + ": neither a domain id (0..232) nor a session file that exists");
  }
  const Session s = LoadSession(arg);
  return {.domain_id = s.domain_id, .dds_profiles = s.dds_profiles, .dds_security = s.dds_security};
}

}  // namespace wmr::launcher
