// Turns an arbitrary chunked byte stream into messages, counting everything it rejects.
// Wraps the board half's byte-at-a-time receiver (wmr_link_rx) so host and board share one
// decoder; adds 64-bit counters and sequence-gap tracking. Pure: no I/O.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "wmr/serial/messages.h"
#include "wmr_link.h"

namespace wmr::serial {

struct DecoderCounters {
  std::uint64_t bytes = 0;      // all bytes pushed
  std::uint64_t frames_ok = 0;  // messages delivered
  std::uint64_t crc_errors = 0;
  std::uint64_t length_errors = 0;      // runt, or length wrong for the id
  std::uint64_t version_errors = 0;     // CRC-valid frame of another protocol version
  std::uint64_t unknown_id_errors = 0;  // CRC-valid frame with an id this version lacks
  std::uint64_t cobs_errors = 0;
  std::uint64_t overlong_errors = 0;
  std::uint64_t range_errors = 0;         // A/D above 1023, reserved bits set
  std::uint64_t garbage_bytes = 0;        // bytes of rejected frames and bytes discarded
  std::uint64_t resyncs = 0;              // hunts for a delimiter after an over-long frame
  std::uint64_t sequence_gaps = 0;        // times seq did not advance by exactly 1
  std::uint64_t frames_missed = 0;        // sum of the gaps (mod 256)
  std::uint8_t last_foreign_version = 0;  // version byte of the last version error

  std::uint64_t rejected_frames() const {
    return crc_errors + length_errors + version_errors + unknown_id_errors + cobs_errors +
           overlong_errors + range_errors;
  }
};

class StreamDecoder {
 public:
  StreamDecoder();

  // Decodes `bytes`, appending each accepted message to `out`. Real-time safe when `out` has
  // capacity (at most bytes.size() / 8 + 1 messages can complete).
  void Push(std::span<const std::uint8_t> bytes, std::vector<Message>& out);
  std::vector<Message> Push(std::span<const std::uint8_t> bytes);

  const DecoderCounters& counters() const { return counters_; }
  // Counters of the wrapped board receiver (16-bit, wrapping): for cross-checks.
  const wmr_link_counters& link_counters() const { return rx_.counters; }

  // Forgets the partial frame, the sequence baseline and the counters.
  void Reset();

 private:
  void OnMessage(const wmr_msg& wire, std::vector<Message>& out);

  wmr_link_rx rx_{};
  DecoderCounters counters_{};
  std::size_t bytes_since_delimiter_ = 0;
  bool have_seq_ = false;
  std::uint8_t last_seq_ = 0;
};

}  // namespace wmr::serial
