#include "wmr/codec/health.hpp"

#include <string>

namespace wmr::codec {
namespace {

constexpr std::size_t kMessageBytes = 255;  // string<256> in idl/wmr.idl
constexpr std::size_t kProcessBytes = 64;   // string<64>

// The longest prefix of at most `max` bytes that does not cut a UTF-8 sequence.
std::string_view Utf8Prefix(std::string_view s, std::size_t max) {
  if (s.size() <= max) return s;
  std::size_t n = max;
  while (n > 0 && (static_cast<unsigned char>(s[n]) & 0xC0) == 0x80) --n;
  return s.substr(0, n);
}

}  // namespace

msg::Health ToHealthMsg(std::string_view process, std::uint16_t robot_id, std::int64_t stamp_ns,
                        msg::ProcessState state, const HealthFigures& f, std::string_view message) {
  msg::Health h;
  h.robot_id(robot_id);
  h.process(std::string(Utf8Prefix(process, kProcessBytes)));
  h.stamp_ns(stamp_ns);
  h.state(state);
  h.cycles(f.cycles);
  h.deadline_misses(f.deadline_misses);
  h.late_samples(f.late_samples);
  h.overruns(f.overruns);
  h.liveliness_lost(f.liveliness_lost);
  h.jitter_p50_us(f.jitter_p50_us);
  h.jitter_max_us(f.jitter_max_us);
  if (message.size() <= kMessageBytes) {
    h.message(std::string(message));
  } else {
    h.message(std::string(Utf8Prefix(message, kMessageBytes - 3)) + "...");
  }
  return h;
}

}  // namespace wmr::codec
