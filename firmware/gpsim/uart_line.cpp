#include "uart_line.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace wmr::firmware {

namespace {

std::uint32_t CheckedBitTime(std::uint32_t cycles_per_bit) {
  if (cycles_per_bit < 4) {
    throw std::invalid_argument("cycles_per_bit = " + std::to_string(cycles_per_bit) +
                                ": must be at least 4");
  }
  return cycles_per_bit;
}

}  // namespace

UartTransmitter::UartTransmitter(std::uint32_t cycles_per_bit)
    : cycles_per_bit_(CheckedBitTime(cycles_per_bit)) {}

UartTransmitter::Step UartTransmitter::Advance(std::uint64_t now) {
  Step s;
  if (bit_ == 9) {  // the stop bit has ended
    s.finished = byte_;
    bit_ = -1;
  }
  if (bit_ < 0) {
    if (queue_.empty()) return s;  // idle at 1
    byte_ = queue_.front();
    queue_.pop_front();
    bit_ = 0;
    s.level = false;  // start bit
  } else {
    ++bit_;
    s.level = bit_ == 9 ? true : ((byte_ >> (bit_ - 1)) & 1u) != 0;
  }
  s.next = now + cycles_per_bit_;
  return s;
}

UartReceiver::UartReceiver(std::uint32_t cycles_per_bit)
    : cycles_per_bit_(CheckedBitTime(cycles_per_bit)) {}

std::optional<std::uint64_t> UartReceiver::OnFallingEdge(std::uint64_t now) {
  if (bit_ >= 0) return std::nullopt;
  bit_ = 0;
  byte_ = 0;
  return now + cycles_per_bit_ / 2;
}

UartReceiver::Sample UartReceiver::OnSample(std::uint64_t now, bool level) {
  Sample s;
  if (bit_ < 0) return s;
  if (bit_ == 0) {
    if (level) {  // not a start bit after all
      bit_ = -1;
      s.glitch = true;
      return s;
    }
  } else if (bit_ <= 8) {
    if (level) byte_ = static_cast<std::uint8_t>(byte_ | (1u << (bit_ - 1)));
  } else {
    bit_ = -1;
    if (level) {
      s.byte = byte_;
    } else {
      s.framing_error = true;
    }
    return s;
  }
  ++bit_;
  s.next = now + cycles_per_bit_;
  return s;
}

std::int64_t WallPacer::WaitNs(std::int64_t sim_ns, std::int64_t wall_ns, std::int64_t lead_ns) {
  const std::int64_t ahead = sim_ns + offset_ns_ - wall_ns;
  if (ahead >= 0) {
    if (ahead > worst_lead_ns_) worst_lead_ns_ = ahead;
    return ahead > lead_ns ? ahead - std::max<std::int64_t>(lead_ns, 0) : 0;
  }
  const std::int64_t lag = -ahead;
  if (lag > worst_lag_ns_) worst_lag_ns_ = lag;
  if (lag > max_lag_ns_) {
    offset_ns_ += lag;  // from now on, sim time sim_ns is wall time wall_ns
    ++resyncs_;
  }
  return 0;
}

void ReleaseQueue::Hold(std::uint8_t byte, std::int64_t due_ns) {
  // Due times never go back (a resync moves them forward only): the queue stays in order.
  if (!held_.empty() && due_ns < held_.back().due_ns) due_ns = held_.back().due_ns;
  held_.push_back({byte, due_ns});
}

std::deque<std::uint8_t> ReleaseQueue::TakeDue(std::int64_t now_ns) {
  std::deque<std::uint8_t> out;
  while (!held_.empty() && held_.front().due_ns <= now_ns) {
    out.push_back(held_.front().byte);
    held_.pop_front();
  }
  return out;
}

}  // namespace wmr::firmware
