// Test helpers: hand-built frames (any header, correct CRC and COBS) and seeded random
// messages covering every id.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "wmr_link.h"

namespace wmr::serial::test {

using Bytes = std::vector<std::uint8_t>;

// 0x00 | COBS(header || payload || crc) | 0x00 with a header of the caller's choice.
inline Bytes RawFrame(std::uint8_t version, std::uint8_t id, std::uint8_t seq, std::uint8_t len,
                      const Bytes& payload) {
  Bytes raw = {version, id, seq, len};
  raw.insert(raw.end(), payload.begin(), payload.end());
  const std::uint16_t crc = wmr_crc16(raw.data(), raw.size());
  raw.push_back(static_cast<std::uint8_t>(crc >> 8));
  raw.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  Bytes out(WMR_LINK_COBS_MAX_ENCODED(raw.size()) + 2);
  const std::size_t n = wmr_cobs_encode(raw.data(), raw.size(), out.data() + 1, out.size() - 2);
  out[0] = 0;
  out[n + 1] = 0;
  out.resize(n + 2);
  return out;
}

inline Bytes EncodeWire(const wmr_msg& m) {
  Bytes out(WMR_LINK_MAX_ENCODED);
  std::size_t n = 0;
  if (wmr_link_encode(&m, out.data(), out.size(), &n) != WMR_LINK_MSG_READY) return {};
  out.resize(n);
  return out;
}

inline constexpr std::uint8_t kAllIds[] = {
    WMR_MSG_HELLO,      WMR_MSG_HELLO_ACK,      WMR_MSG_SENSOR_REPORT, WMR_MSG_SETPOINT,
    WMR_MSG_SIM_SENSOR, WMR_MSG_BOARD_SETPOINT, WMR_MSG_HEARTBEAT,     WMR_MSG_FAULT,
    WMR_MSG_ESTOP,      WMR_MSG_PARAM_SET,      WMR_MSG_PARAM_ACK};

// A valid wire message of the given id with uniformly random fields (A/D within 0..1023,
// reserved bits clear).
template <typename Rng>
wmr_msg RandomWire(Rng& rng, std::uint8_t id, std::uint8_t seq) {
  std::uniform_int_distribution<int> u8(0, 255);
  std::uniform_int_distribution<int> u16(0, 65535);
  std::uniform_int_distribution<int> i16(-32768, 32767);
  std::uniform_int_distribution<int> adc(0, WMR_ADC_MAX);
  auto U8 = [&] { return static_cast<std::uint8_t>(u8(rng)); };
  auto U16 = [&] { return static_cast<std::uint16_t>(u16(rng)); };
  auto I16 = [&] { return static_cast<std::int16_t>(i16(rng)); };
  auto Adc = [&] { return static_cast<std::uint16_t>(adc(rng)); };
  wmr_msg m{};
  m.version = WMR_LINK_VERSION;
  m.id = id;
  m.seq = seq;
  switch (id) {
    case WMR_MSG_HELLO:
      m.u.hello = {static_cast<std::uint8_t>(1 + u8(rng) % 2), U8(), U16()};
      break;
    case WMR_MSG_HELLO_ACK:
      m.u.hello_ack = {U8(), U8(), U16(), U16(), static_cast<std::uint8_t>(u8(rng) % 3), U8()};
      break;
    case WMR_MSG_SENSOR_REPORT:
      m.u.sensor_report = {Adc(), Adc(), I16(), I16(), U16(), U8(), U8(), U16()};
      break;
    case WMR_MSG_SETPOINT:
      m.u.setpoint = {I16(), I16(), I16(), U8(), static_cast<std::uint8_t>(u8(rng) & 1)};
      break;
    case WMR_MSG_SIM_SENSOR:
      m.u.sim_sensor = {Adc(), Adc(), I16(), I16(), U16(), I16()};
      break;
    case WMR_MSG_BOARD_SETPOINT:
      m.u.board_setpoint = {I16(), I16(), I16(), I16(), I16(), I16(), I16(), I16(), U8(), U8()};
      break;
    case WMR_MSG_HEARTBEAT:
      m.u.heartbeat = {U16(), U8(), U8()};
      break;
    case WMR_MSG_PARAM_SET:
      m.u.param_set = {U16(), static_cast<std::uint32_t>(U16()) << 16 | U16(), U8(),
                       static_cast<std::uint8_t>(u8(rng) & 1),
                       static_cast<std::int32_t>(static_cast<std::uint32_t>(U16()) << 16 | U16())};
      break;
    case WMR_MSG_PARAM_ACK:
      m.u.param_ack = {U16(), U8(), U8(), static_cast<std::uint32_t>(U16()) << 16 | U16(), U8()};
      break;
    default:
      m.u.fault = {U8(), U8(), U16()};
      break;
  }
  return m;
}

}  // namespace wmr::serial::test
