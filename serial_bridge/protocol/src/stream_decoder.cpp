#include "wmr/serial/stream_decoder.h"

#include "wmr/serial/codec.h"

namespace wmr::serial {

StreamDecoder::StreamDecoder() { wmr_link_rx_init(&rx_); }

void StreamDecoder::Reset() {
  wmr_link_rx_init(&rx_);
  counters_ = {};
  bytes_since_delimiter_ = 0;
  have_seq_ = false;
  last_seq_ = 0;
}

std::vector<Message> StreamDecoder::Push(std::span<const std::uint8_t> bytes) {
  std::vector<Message> out;
  Push(bytes, out);
  return out;
}

void StreamDecoder::Push(std::span<const std::uint8_t> bytes, std::vector<Message>& out) {
  for (const std::uint8_t byte : bytes) {
    ++counters_.bytes;
    if (byte != 0) {
      ++bytes_since_delimiter_;
    }
    wmr_msg wire;
    const wmr_link_status status = wmr_link_rx_push(&rx_, byte, &wire);
    // Garbage accounting: the bytes since the last delimiter belong to whatever frame ends or
    // fails here; delimiters themselves are never counted.
    const std::size_t frame_bytes = bytes_since_delimiter_;
    if (status != WMR_LINK_NEED_MORE || byte == 0) {
      bytes_since_delimiter_ = 0;
    }
    switch (status) {
      case WMR_LINK_NEED_MORE:
        break;
      case WMR_LINK_MSG_READY:
        ++counters_.frames_ok;
        OnMessage(wire, out);
        break;
      case WMR_LINK_DISCARDED:
        ++counters_.garbage_bytes;
        break;
      case WMR_LINK_ERR_CRC:
        ++counters_.crc_errors;
        counters_.garbage_bytes += frame_bytes;
        break;
      case WMR_LINK_ERR_LENGTH:
        ++counters_.length_errors;
        counters_.garbage_bytes += frame_bytes;
        break;
      case WMR_LINK_ERR_VERSION:
        ++counters_.version_errors;
        counters_.last_foreign_version = rx_.last_foreign_version;
        counters_.garbage_bytes += frame_bytes;
        break;
      case WMR_LINK_ERR_UNKNOWN_ID:
        ++counters_.unknown_id_errors;
        counters_.garbage_bytes += frame_bytes;
        break;
      case WMR_LINK_ERR_COBS:
        ++counters_.cobs_errors;
        counters_.garbage_bytes += frame_bytes;
        break;
      case WMR_LINK_ERR_OVERLONG:
        ++counters_.overlong_errors;
        ++counters_.resyncs;
        counters_.garbage_bytes += frame_bytes;
        break;
      case WMR_LINK_ERR_RANGE:
        ++counters_.range_errors;
        counters_.garbage_bytes += frame_bytes;
        break;
      case WMR_LINK_ERR_BUFFER:  // encode-only status
        break;
    }
  }
}

void StreamDecoder::OnMessage(const wmr_msg& wire, std::vector<Message>& out) {
  // A Hello or HelloAck opens a session: the peer restarts its counter, so no gap is counted.
  const bool opens_session = wire.id == WMR_MSG_HELLO || wire.id == WMR_MSG_HELLO_ACK;
  if (have_seq_ && !opens_session) {
    const auto gap = static_cast<std::uint8_t>(wire.seq - last_seq_ - 1u);
    if (gap != 0) {
      ++counters_.sequence_gaps;
      counters_.frames_missed += gap;
    }
  }
  have_seq_ = true;
  last_seq_ = wire.seq;
  out.push_back(FromWire(wire));
}

}  // namespace wmr::serial
