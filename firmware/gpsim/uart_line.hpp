#pragma once
// The serial line at bit level, as the gpsim module sees it: 8N1 frames on one wire, timed in
// simulated instruction cycles. Pure (no gpsim, no I/O, no clock): the module feeds it cycle
// numbers and pin levels and executes what it returns, so the tests step it by hand.

#include <cstdint>
#include <deque>
#include <optional>

namespace wmr::firmware {

/// Drives a line (the PIC's RX pin) with queued bytes: start bit 0, eight data bits LSB first,
/// one stop bit 1; the line idles at 1. `cycles_per_bit` is the PIC's bit time in instruction
/// cycles (20 MHz, BRGH = 1: 4 (SPBRG + 1); SPBRG = 4: 20 cycles, 250 000 baud).
class UartTransmitter {
 public:
  explicit UartTransmitter(std::uint32_t cycles_per_bit);

  void Queue(std::uint8_t byte) { queue_.push_back(byte); }
  bool busy() const { return bit_ >= 0; }
  std::size_t queued() const { return queue_.size(); }

  /// What to do at cycle `now`: the level to drive and the cycle of the next call, or nothing
  /// (idle, line at 1) when no byte is queued. `finished` is set when a byte's stop bit ended.
  struct Step {
    bool level = true;
    std::optional<std::uint64_t> next;
    std::optional<std::uint8_t> finished;
  };
  Step Advance(std::uint64_t now);

 private:
  std::uint32_t cycles_per_bit_;
  std::deque<std::uint8_t> queue_;
  int bit_ = -1;  // -1 idle, 0 start, 1..8 data, 9 stop
  std::uint8_t byte_ = 0;
};

/// Samples a line (the PIC's TX pin) in the middle of each bit after a falling edge from idle.
class UartReceiver {
 public:
  explicit UartReceiver(std::uint32_t cycles_per_bit);

  /// A falling edge at `now` while idle: returns the cycle of the first sample (the middle of
  /// the start bit); otherwise nothing (the edge is inside a frame being sampled).
  std::optional<std::uint64_t> OnFallingEdge(std::uint64_t now);

  /// The line sampled at `now` (the cycle OnFallingEdge or the previous call returned).
  struct Sample {
    std::optional<std::uint64_t> next;  // the next sample, if the frame goes on
    std::optional<std::uint8_t> byte;   // a complete frame with a valid stop bit
    bool framing_error = false;         // stop bit 0 (the byte is dropped)
    bool glitch = false;                // start bit 1 in its middle (no frame)
  };
  Sample OnSample(std::uint64_t now, bool level);
  bool busy() const { return bit_ >= 0; }

 private:
  std::uint32_t cycles_per_bit_;
  int bit_ = -1;  // -1 idle, 0 start, 1..8 data, 9 stop
  std::uint8_t byte_ = 0;
};

/// Paces simulated time to the wall clock. Given the simulated time and the wall time (both ns
/// since the start), says how long to wait before simulating on. A lag beyond `max_lag_ns`
/// (the host stalled, or the simulator cannot keep up) is not caught up by running free: the
/// reference moves and the jump is counted. Simulated time may lead the wall clock by up to
/// `lead_ns` (the module allows it while an exchange with the PIC is under way, and holds what
/// the PIC sends until its wall time: ReleaseQueue), by the slice alone otherwise.
class WallPacer {
 public:
  explicit WallPacer(std::int64_t max_lag_ns) : max_lag_ns_(max_lag_ns) {}
  /// The wait in ns (0: simulate on at once): until simulated time leads by `lead_ns` at most.
  std::int64_t WaitNs(std::int64_t sim_ns, std::int64_t wall_ns, std::int64_t lead_ns = 0);
  /// The wall time (ns since the start) that simulated time `sim_ns` stands for.
  std::int64_t WallOf(std::int64_t sim_ns) const { return sim_ns + offset_ns_; }
  std::uint64_t resyncs() const { return resyncs_; }
  std::int64_t max_lag_ns() const { return worst_lag_ns_; }
  std::int64_t max_lead_ns() const { return worst_lead_ns_; }

 private:
  std::int64_t max_lag_ns_;
  std::int64_t offset_ns_ = 0;  // wall time of sim time 0 after resyncs
  std::uint64_t resyncs_ = 0;
  std::int64_t worst_lag_ns_ = 0;
  std::int64_t worst_lead_ns_ = 0;
};

/// The bytes the PIC sent while simulated time led the wall clock, each held until the wall
/// time it left the PIC (`due_ns`), so nothing reaches the host earlier than from the real chip.
/// Released in runs: a byte is taken once it is due; the module sleeps for the last one held
/// (one wake-up for a frame: the earlier bytes of the run go out with it, late by less than
/// the run's wire time).
class ReleaseQueue {
 public:
  void Hold(std::uint8_t byte, std::int64_t due_ns);
  /// The bytes due at `now_ns` (in order), removed from the queue.
  std::deque<std::uint8_t> TakeDue(std::int64_t now_ns);
  bool empty() const { return held_.empty(); }
  std::size_t size() const { return held_.size(); }
  /// The due time of the last byte held (the queue is not empty).
  std::int64_t last_due_ns() const { return held_.back().due_ns; }

 private:
  struct Held {
    std::uint8_t byte;
    std::int64_t due_ns;
  };
  std::deque<Held> held_;
};

}  // namespace wmr::firmware
