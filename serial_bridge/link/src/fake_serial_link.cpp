#include "wmr/serial/fake_serial_link.hpp"

#include <algorithm>
#include <utility>

namespace wmr::serial {

FakeSerialLink::FakeSerialLink(std::shared_ptr<FakeCable> cable, int end)
    : cable_(std::move(cable)), end_(end) {}

std::error_code FakeSerialLink::Open() {
  std::lock_guard lock(cable_->mutex);
  std::lock_guard slock(state_mutex_);
  if (!cable_->plugged) {
    state_ = LinkState::kDisconnected;
    return std::make_error_code(std::errc::no_such_device);
  }
  state_ = LinkState::kOpen;
  return {};
}

void FakeSerialLink::Close() {
  std::lock_guard slock(state_mutex_);
  state_ = LinkState::kClosed;
}

LinkState FakeSerialLink::state() const {
  std::lock_guard slock(state_mutex_);
  return state_;
}

std::size_t FakeSerialLink::Read(std::span<std::uint8_t> buffer, std::chrono::nanoseconds timeout,
                                 std::error_code& ec) {
  ec.clear();
  std::unique_lock lock(cable_->mutex);
  auto& queue = cable_->to_end[end_];
  auto& wake = cable_->wake[end_];
  cable_->cv.wait_for(lock, timeout, [&] { return !queue.empty() || wake || !cable_->plugged; });
  wake = false;
  {
    std::lock_guard slock(state_mutex_);
    if (state_ != LinkState::kOpen || !cable_->plugged) {
      if (state_ == LinkState::kOpen) state_ = LinkState::kDisconnected;
      ec = std::make_error_code(std::errc::not_connected);
      return 0;
    }
  }
  const std::size_t n = std::min(buffer.size(), queue.size());
  std::copy_n(queue.begin(), n, buffer.begin());
  queue.erase(queue.begin(), queue.begin() + static_cast<std::ptrdiff_t>(n));
  return n;
}

std::size_t FakeSerialLink::Write(std::span<const std::uint8_t> bytes, std::error_code& ec) {
  ec.clear();
  std::lock_guard lock(cable_->mutex);
  {
    std::lock_guard slock(state_mutex_);
    if (state_ != LinkState::kOpen || !cable_->plugged) {
      if (state_ == LinkState::kOpen) state_ = LinkState::kDisconnected;
      ec = std::make_error_code(std::errc::not_connected);
      return 0;
    }
  }
  auto& queue = cable_->to_end[1 - end_];
  queue.insert(queue.end(), bytes.begin(), bytes.end());
  cable_->cv.notify_all();
  return bytes.size();
}

void FakeSerialLink::Wake() {
  std::lock_guard lock(cable_->mutex);
  cable_->wake[end_] = true;
  cable_->cv.notify_all();
}

void FakeSerialLink::Unplug() {
  std::lock_guard lock(cable_->mutex);
  cable_->plugged = false;
  cable_->to_end[0].clear();
  cable_->to_end[1].clear();
  cable_->cv.notify_all();
}

void FakeSerialLink::Plug() {
  std::lock_guard lock(cable_->mutex);
  cable_->plugged = true;
}

FakeLinkPair MakeFakeLinkPair() {
  FakeLinkPair p;
  p.cable = std::make_shared<FakeCable>();
  p.host = std::make_unique<FakeSerialLink>(p.cable, 0);
  p.board = std::make_unique<FakeSerialLink>(p.cable, 1);
  return p;
}

}  // namespace wmr::serial
