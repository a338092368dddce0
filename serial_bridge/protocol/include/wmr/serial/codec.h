// Translation between the SI messages and the fixed-point wire structs, and frame encoding.
// Pure functions over bytes: no I/O. All functions are real-time safe except Encode(), which
// allocates its result vector (EncodeTo() into a reserved vector does not).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "wmr/serial/messages.h"
#include "wmr_link.h"

namespace wmr::serial {

// Wire scalings: SI value = integer * LSB. Ranges follow from the integer types (PROTOCOL.md).
inline constexpr double kWheelSpeedLsbRadS = 1e-3;  // int16: +-32.767 rad/s
inline constexpr double kTorchRateLsbMS = 2e-6;     // int16: +-0.065534 m/s
inline constexpr double kTorchLengthLsbM = 1e-5;    // uint16: 0 .. 0.65535 m
inline constexpr double kOmegaRefLsbRadS = 1e-4;    // int16: +-3.2767 rad/s
inline constexpr double kS1LsbMS = 1e-4;            // int16: +-3.2767 m/s
inline constexpr double kS2LsbRadS = 1e-3;          // int16: +-32.767 rad/s
inline constexpr double kErrorLengthLsbM = 1e-5;    // int16: +-0.32767 m
inline constexpr double kErrorAngleLsbRad = 1e-4;   // int16: +-3.2767 rad

inline constexpr std::size_t kMaxEncodedFrame = WMR_LINK_MAX_ENCODED;

// Ordered by severity; a conversion reports the most severe outcome over its fields.
enum class EncodeStatus : std::uint8_t {
  kOk = 0,
  kSaturated,     // encoded; a measurement or diagnostic was clipped to its wire range
  kOutOfRange,    // refused: a set-point beyond its wire range, or a raw A/D above 1023
  kNotFinite,     // refused: NaN or infinity in any field
  kInvalidField,  // refused: an enumerated field outside its values (e.g. Hello.role)
};

// True if the message was (or would be) put on the wire.
constexpr bool IsEncoded(EncodeStatus status) {
  return status == EncodeStatus::kOk || status == EncodeStatus::kSaturated;
}
const char* ToString(EncodeStatus status);

// SI -> wire. Set-points (Setpoint, BoardSetpoint wheel and torch fields) are refused when not
// finite or outside the wire range: a refused set-point never reaches the wire as a plausible
// value. Measurements and diagnostics saturate at the range ends; NaN is refused everywhere.
// On refusal `out` is unspecified.
EncodeStatus ToWire(const Message& message, wmr_msg& out);

// Wire -> SI. Total for any message the decoder accepted (the decoder range-checks first).
Message FromWire(const wmr_msg& wire);

// Appends 0x00 | COBS(frame) | 0x00 to `out` (at most kMaxEncodedFrame bytes). Appends nothing
// if the status is a refusal.
EncodeStatus EncodeTo(const Message& message, std::vector<std::uint8_t>& out);

// The frame's bytes, or an empty vector if the message is refused (see ToWire).
std::vector<std::uint8_t> Encode(const Message& message);

}  // namespace wmr::serial
