// An in-memory SerialLink for unit tests: two FakeSerialLinks made by MakeFakeLinkPair() are the
// two ends of one full-duplex cable. A test can unplug and replug the cable (the device vanishes
// and comes back), make Open() fail, and look at the bytes in flight.
#pragma once

#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>

#include "wmr/serial/serial_link.hpp"

namespace wmr::serial {

// The cable between two fake ends: two byte queues and the plugged state.
struct FakeCable {
  std::mutex mutex;
  std::condition_variable cv;
  std::deque<std::uint8_t> to_end[2];  // bytes waiting to be read by end 0 / end 1
  bool plugged = true;
  bool wake[2] = {false, false};
};

class FakeSerialLink final : public SerialLink {
 public:
  FakeSerialLink(std::shared_ptr<FakeCable> cable, int end);

  std::error_code Open() override;
  void Close() override;
  LinkState state() const override;
  std::size_t Read(std::span<std::uint8_t> buffer, std::chrono::nanoseconds timeout,
                   std::error_code& ec) override;
  std::size_t Write(std::span<const std::uint8_t> bytes, std::error_code& ec) override;
  void Wake() override;

  // The device vanishes (both ends see an error on their next operation) or comes back.
  void Unplug();
  void Plug();

 private:
  std::shared_ptr<FakeCable> cable_;
  int end_;
  mutable std::mutex state_mutex_;
  LinkState state_ = LinkState::kClosed;
};

struct FakeLinkPair {
  std::shared_ptr<FakeCable> cable;
  std::unique_ptr<FakeSerialLink> host;
  std::unique_ptr<FakeSerialLink> board;
};
FakeLinkPair MakeFakeLinkPair();

}  // namespace wmr::serial
