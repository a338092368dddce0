// Fuzz target on the link decoder (fuzz/README.md). Built two ways (cmake/Fuzz.cmake): with
// libFuzzer under clang (scripts/fuzz.sh) and as the unit test serial_decoder_fuzz_corpus_replay.
// The decoder never throws: bad bytes are counted, so every input must simply return.
//
// Beyond "no crash, no sanitizer report", it checks the decoder's contracts:
//  - chunking does not matter: one-shot and chunked StreamDecoders agree on messages and
//    counters;
//  - host and board halves agree: the raw wmr_link_rx fed byte by byte yields the same
//    messages and its 16-bit counters equal the low bits of the host's;
//  - every delivered message re-encodes, and the re-encoded frame decodes to itself;
//  - SI conversion is lossless on decoded values (wire -> SI -> wire is the identity).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <variant>
#include <vector>

#include "fuzz_target.hpp"
#include "wmr/serial/codec.h"
#include "wmr/serial/stream_decoder.h"
#include "wmr_link.h"

namespace {

using wmr::serial::Message;

std::vector<Message> DecodeWithBoardHalf(std::span<const std::uint8_t> bytes,
                                         wmr_link_counters& counters) {
  wmr_link_rx rx;
  wmr_link_rx_init(&rx);
  std::vector<Message> out;
  for (const std::uint8_t b : bytes) {
    wmr_msg msg;
    if (wmr_link_rx_push(&rx, b, &msg) == WMR_LINK_MSG_READY) {
      FUZZ_CHECK(msg.version == WMR_LINK_VERSION);
      out.push_back(wmr::serial::FromWire(msg));
    }
  }
  counters = rx.counters;
  return out;
}

void CheckReencodes(const Message& message) {
  wmr_msg wire;
  const wmr::serial::EncodeStatus status = wmr::serial::ToWire(message, wire);
  // Only a Hello with a role this host does not know may be refused; nothing saturates,
  // because every decoded value is already on the wire grid.
  if (status == wmr::serial::EncodeStatus::kInvalidField) {
    FUZZ_CHECK(std::holds_alternative<wmr::serial::Hello>(message.payload));
    return;
  }
  FUZZ_CHECK(status == wmr::serial::EncodeStatus::kOk);
  FUZZ_CHECK(wmr::serial::FromWire(wire) == message);
  const std::vector<std::uint8_t> frame = wmr::serial::Encode(message);
  FUZZ_CHECK(!frame.empty() && frame.size() <= wmr::serial::kMaxEncodedFrame);
  wmr::serial::StreamDecoder again;
  const std::vector<Message> back = again.Push(frame);
  FUZZ_CHECK(back.size() == 1 && back[0] == message);
  FUZZ_CHECK(again.counters().rejected_frames() == 0);
}

}  // namespace

WMR_FUZZ_TARGET(wmr::fuzz::NeverThrows) {
  const std::uint8_t* data = bytes.data();
  const std::size_t size = bytes.size();

  wmr::serial::StreamDecoder whole;
  const std::vector<Message> messages = whole.Push(bytes);

  // Chunk sizes 1..32 drawn from the input itself, so the fuzzer explores splits too.
  wmr::serial::StreamDecoder chunked;
  std::vector<Message> chunked_messages;
  std::size_t pos = 0;
  std::size_t k = 0;
  while (pos < size) {
    const std::size_t n = std::min<std::size_t>(size - pos, 1u + (data[k++ % size] & 31u));
    chunked.Push(bytes.subspan(pos, n), chunked_messages);
    pos += n;
  }
  FUZZ_CHECK(chunked_messages == messages);
  const wmr::serial::DecoderCounters& a = whole.counters();
  const wmr::serial::DecoderCounters& b = chunked.counters();
  FUZZ_CHECK(a.frames_ok == b.frames_ok && a.garbage_bytes == b.garbage_bytes &&
             a.rejected_frames() == b.rejected_frames() && a.frames_missed == b.frames_missed);
  FUZZ_CHECK(a.bytes == size && a.frames_ok == messages.size());
  FUZZ_CHECK(a.garbage_bytes <= a.bytes);

  wmr_link_counters board{};
  FUZZ_CHECK(DecodeWithBoardHalf(bytes, board) == messages);
  FUZZ_CHECK(board.frames_ok == static_cast<std::uint16_t>(a.frames_ok));
  FUZZ_CHECK(board.crc_errors == static_cast<std::uint16_t>(a.crc_errors));
  FUZZ_CHECK(board.length_errors == static_cast<std::uint16_t>(a.length_errors));
  FUZZ_CHECK(board.overlong_errors == static_cast<std::uint16_t>(a.overlong_errors));

  for (const Message& m : messages) {
    CheckReencodes(m);
  }
}
