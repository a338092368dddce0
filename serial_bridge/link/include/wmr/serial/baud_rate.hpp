// The line rate of a serial port: the termios B-rates (Boost.Asio's serial_port_base::baud_rate
// takes only these) against custom rates, which Linux sets through termios2 with BOTHER
// (custom_baud_linux.cpp: <asm/termbits.h> cannot share a translation unit with <termios.h>).
// The classification, the tolerance and the error texts are pure; ApplyCustomBaudRate is the one
// ioctl pair.
#pragma once

#include <string>
#include <system_error>

namespace wmr::serial {

enum class BaudRateKind {
  kStandard,  // a termios B-rate (50 .. 4 000 000): set with cfsetspeed / Asio
  kCustom,    // any other rate up to kMaxBaudRate: termios2 BOTHER
  kInvalid,   // 0 or above kMaxBaudRate
};

// The highest rate accepted (the largest termios B-rate; no UART of a board goes faster).
inline constexpr unsigned kMaxBaudRate = 4000000;
// A rate the driver reads back within this fraction of the one asked is taken as applied (an
// 8N1 receiver samples mid-bit and tolerates about 2 % of difference between the two ends).
inline constexpr double kBaudRateTolerance = 0.02;

BaudRateKind ClassifyBaudRate(unsigned baud);
// "standard", "custom" or "invalid".
const char* ToString(BaudRateKind kind);
// True when `applied` (what the driver reports after the change) is within kBaudRateTolerance of
// `asked`.
bool BaudRateApplied(unsigned asked, unsigned applied);
// "" for a rate the link can open, else why not (for a configuration error: names the value and
// the accepted range).
std::string BaudRateProblem(unsigned baud);

// The errors of setting a line rate (category "wmr-serial-baud"); the message says what to do.
enum class BaudRateErrc {
  kInvalidRate = 1,        // ClassifyBaudRate gave kInvalid
  kCustomRateRefused,      // TCGETS2 / TCSETS2 failed: the driver has no custom rates
  kCustomRateNotApplied,   // TCSETS2 succeeded but the rate read back is another one
  kCustomRateUnsupported,  // built without termios2 (not Linux)
};
const std::error_category& BaudRateCategory();
std::error_code make_error_code(BaudRateErrc e);

// Sets the line rate of the open terminal `fd` to `baud` with termios2 (c_cflag CBAUD = BOTHER,
// c_ispeed = c_ospeed = baud) and reads it back into `applied`. Returns kCustomRateRefused when
// the ioctls fail (e.g. ENOTTY, or a driver without BOTHER: EINVAL), kCustomRateNotApplied when
// the rate read back is not within kBaudRateTolerance of `baud`; `os_error` then holds errno
// (0 for a rate not applied). A pseudo-terminal stores any rate and ignores it (no wire).
std::error_code ApplyCustomBaudRate(int fd, unsigned baud, unsigned& applied, int& os_error);

// The output rate of the terminal `fd` as termios2 reports it (TCGETS2: c_ospeed, for a B-rate
// too); kCustomRateRefused with `os_error` when the ioctl fails.
std::error_code ReadBaudRate(int fd, unsigned& baud, int& os_error);

// True when `fd` is the slave side of a Unix 98 pseudo-terminal (device major 136..143): its
// baud rate is stored but never emulated.
bool IsPseudoTerminal(int fd);

}  // namespace wmr::serial

template <>
struct std::is_error_code_enum<wmr::serial::BaudRateErrc> : std::true_type {};
