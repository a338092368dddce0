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

std::string ProfilesFileName(const std::string& transport) {
  if (transport == "shm") return "shm.xml";
  if (transport == "datasharing") return "datasharing.xml";
  return "loopback.xml";
}

bool UsesPlainBlobs(const std::string& transport) { return transport == "datasharing"; }

void CheckPayloadForTransport(const std::string& transport, const std::string& payload) {
  const std::size_t bytes = ParsePayloadBytes(payload);
  if (!UsesPlainBlobs(transport)) return;
  if (bytes == 0) {
    throw std::invalid_argument(
        "payload 'sensor' with --transport " + transport +
        ": wmr::msg::SensorSample and Command are keyed (robot_id) and Fast DDS 2.9.1 refuses "
        "data sharing for keyed types; the payloads data sharing supports are 1k, 16k and 64k "
        "(the unkeyed fixed-size PlainPing/PlainEcho types)");
  }
  for (const std::size_t allowed : kPlainBlobSizes) {
    if (bytes == allowed) return;
  }
  throw std::invalid_argument("payload '" + payload + "' with --transport " + transport +
                              ": data sharing needs a plain (fixed-size) type; the payloads it "
                              "supports are 1k, 16k and 64k");
}

std::string ProfileFor(const std::string& stem, const std::string& reliability, const char* role) {
  return stem + (reliability == "reliable" ? "_lockstep_" : "_") + role;
}

}  // namespace wmr::latency
