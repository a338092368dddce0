#include "options.hpp"

#include <cctype>
#include <stdexcept>

namespace wmr::latency {

std::size_t ParsePayloadBytes(const std::string& payload) {
  if (payload == "sensor") return 0;
  std::size_t used = 0;
  unsigned long long n = 0;
  try {
    n = std::stoull(payload, &used);
  } catch (const std::exception&) {
    throw std::invalid_argument("payload '" + payload + "': want 'sensor' or a size like 4k");
  }
  const std::string suffix = payload.substr(used);
  if (suffix == "k" || suffix == "K") {
    n *= 1024;
  } else if (!suffix.empty()) {
    throw std::invalid_argument("payload '" + payload + "': unknown suffix '" + suffix + "'");
  }
  if (n == 0 || n > 65536) {
    throw std::invalid_argument("payload '" + payload + "': size must be 1..65536 bytes");
  }
  return static_cast<std::size_t>(n);
}

std::string ProfileFor(const std::string& stem, const std::string& reliability, const char* role) {
  return stem + (reliability == "reliable" ? "_lockstep_" : "_") + role;
}

}  // namespace wmr::latency
