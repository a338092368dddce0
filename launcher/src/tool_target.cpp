#include "wmr/launcher/tool_target.hpp"

#include <charconv>
#include <stdexcept>
#include <system_error>

#include "wmr/launcher/session.hpp"

namespace wmr::launcher {

ToolTarget ResolveToolTarget(const std::string& arg) {
  std::error_code ec;
  if (std::filesystem::is_regular_file(arg, ec)) {
    Session s;
    try {
      s = LoadSession(arg);
    } catch (const std::exception& e) {
      throw std::runtime_error(std::string("bad session: ") + e.what());
    }
    const KindRow* controller = FindKind("controller", s.controller.kind);
    return {.domain_id = s.domain_id,
            .dds_profiles = s.dds_profiles,
            .dds_security = s.dds_security,
            .robot_id = s.robot_id,
            .recorder_enabled = s.recorder_enabled,
            .parameter_process = controller != nullptr && controller->serial ? "wmr-serial-bridge"
                                                                             : "wmr-controller"};
  }
  std::uint32_t domain = 0;
  const char* first = arg.data();
  const char* last = first + arg.size();
  const auto [end, err] = std::from_chars(first, last, domain);
  if (arg.empty() || err != std::errc{} || end != last || domain > 232) {
    throw std::runtime_error("'" + arg +
                             "' is neither a session file nor a DDS domain id (0..232)");
  }
  ToolTarget t;
  t.domain_id = domain;
  return t;
}

}  // namespace wmr::launcher
