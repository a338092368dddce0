#include "wmr/serial/serial_link.hpp"

#include <algorithm>

namespace wmr::serial {

std::string_view ToString(LinkState state) {
  switch (state) {
    case LinkState::kClosed:
      return "closed";
    case LinkState::kOpen:
      return "open";
    case LinkState::kDisconnected:
      return "disconnected";
  }
  return "?";
}

ReconnectBackoff::ReconnectBackoff(std::chrono::nanoseconds initial, std::chrono::nanoseconds max)
    : initial_(initial), max_(std::max(initial, max)), delay_(initial) {}

void ReconnectBackoff::Failed(std::chrono::nanoseconds now) {
  next_attempt_ = now + delay_;
  delay_ = std::min(delay_ * 2, max_);
}

void ReconnectBackoff::Reset(std::chrono::nanoseconds now) {
  delay_ = initial_;
  next_attempt_ = now;
}

bool ServiceLink(SerialLink& link, ReconnectBackoff& backoff, std::chrono::nanoseconds now,
                 bool& reopened, std::error_code& last_error) {
  reopened = false;
  if (link.state() == LinkState::kOpen) return true;
  if (!backoff.Due(now)) return false;
  const std::error_code ec = link.Open();
  if (ec) {
    last_error = ec;
    backoff.Failed(now);
    return false;
  }
  backoff.Reset(now);
  reopened = true;
  return true;
}

}  // namespace wmr::serial
