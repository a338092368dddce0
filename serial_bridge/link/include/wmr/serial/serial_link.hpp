// The serial link to the board: the hardware boundary's interface (STYLE.md 6). Implemented by
// AsioSerialLink (a real port or a pseudo-terminal) and FakeSerialLink (in memory, for tests).
//
// Every operation reports errors through std::error_code and never throws, so the bridge's
// cycle can call it. All calls but Wake() come from one thread (the bridge's loop).
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <system_error>

namespace wmr::serial {

enum class LinkState : std::uint8_t {
  kClosed,        // never opened, or closed by the caller
  kOpen,          // reads and writes go to the device
  kDisconnected,  // the device failed or vanished; Open() again to reconnect
};
std::string_view ToString(LinkState state);

class SerialLink {
 public:
  virtual ~SerialLink() = default;

  // Opens the device (again, after kDisconnected). On failure the state is kDisconnected.
  virtual std::error_code Open() = 0;
  virtual void Close() = 0;
  virtual LinkState state() const = 0;

  // Waits at most `timeout` for received bytes and copies what has arrived into `buffer`.
  // Returns the number of bytes (0 on timeout, on Wake() and on error). A device error sets
  // `ec` and the state kDisconnected.
  virtual std::size_t Read(std::span<std::uint8_t> buffer, std::chrono::nanoseconds timeout,
                           std::error_code& ec) = 0;

  // Writes all of `bytes` (blocking for at most the device's output time). A device error sets
  // `ec` and the state kDisconnected.
  virtual std::size_t Write(std::span<const std::uint8_t> bytes, std::error_code& ec) = 0;

  // From any thread: makes a Read() in progress (or the next one) return at once, so the loop
  // can serve other input (a DDS sample) without waiting for its timeout.
  virtual void Wake() = 0;

  // What the last Open() did beyond its error code, for the log ("250000 baud (custom, termios2
  // BOTHER)", the errno of a refused rate); "" when there is nothing to say.
  virtual std::string detail() const { return {}; }

  SerialLink() = default;
  SerialLink(const SerialLink&) = delete;
  SerialLink& operator=(const SerialLink&) = delete;
};

// Reopening a vanished device with exponential backoff: first retry after `initial`, doubling up
// to `max`; reset by a successful open. Pure bookkeeping on a caller-supplied clock.
class ReconnectBackoff {
 public:
  ReconnectBackoff(std::chrono::nanoseconds initial, std::chrono::nanoseconds max);
  // True if an attempt is due at `now`.
  bool Due(std::chrono::nanoseconds now) const { return now >= next_attempt_; }
  // Records a failed attempt at `now`: the next one is due one (doubled) delay later.
  void Failed(std::chrono::nanoseconds now);
  // Records a success (or a fresh disconnection at `now`): the next failure waits `initial`.
  void Reset(std::chrono::nanoseconds now);
  std::chrono::nanoseconds delay() const { return delay_; }

 private:
  std::chrono::nanoseconds initial_;
  std::chrono::nanoseconds max_;
  std::chrono::nanoseconds delay_;
  std::chrono::nanoseconds next_attempt_{0};
};

// Keeps a link open: Service() reopens a closed or disconnected link when the backoff allows.
// Returns true if the link is open after the call; `reopened` is set when it was opened now.
bool ServiceLink(SerialLink& link, ReconnectBackoff& backoff, std::chrono::nanoseconds now,
                 bool& reopened, std::error_code& last_error);

}  // namespace wmr::serial
