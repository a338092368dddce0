// SerialLink on a Boost.Asio serial_port: a real UART (USB adapter) or a pseudo-terminal.
// Opened in raw mode (Asio's open() clears the termios processing flags), 8N1, no flow control,
// at the given baud rate: a termios B-rate through Asio, any other (e.g. 250 000, the firmware's)
// through termios2 BOTHER on the native handle (baud_rate.hpp); a pseudo-terminal stores the
// rate and ignores it. The path is opened afresh on every Open(), so a symlink that now names
// another device (a board emulator restarted on a new pty, a re-enumerated USB adapter) is
// followed.
#pragma once

#include <atomic>
#include <boost/asio/io_context.hpp>
#include <boost/asio/serial_port.hpp>
#include <string>

#include "wmr/serial/serial_link.hpp"

namespace wmr::serial {

struct AsioSerialLinkOptions {
  std::string path;
  unsigned baud_rate = 115200;
};

class AsioSerialLink final : public SerialLink {
 public:
  explicit AsioSerialLink(AsioSerialLinkOptions options);
  ~AsioSerialLink() override;

  std::error_code Open() override;
  void Close() override;
  LinkState state() const override { return state_; }
  std::size_t Read(std::span<std::uint8_t> buffer, std::chrono::nanoseconds timeout,
                   std::error_code& ec) override;
  std::size_t Write(std::span<const std::uint8_t> bytes, std::error_code& ec) override;
  void Wake() override;
  // What the last Open() did with the rate ("250000 baud (custom, termios2 BOTHER)", "; a
  // pseudo-terminal ..."), or why it failed on it (the errno text, the rate read back).
  std::string detail() const override { return rate_detail_; }

 private:
  void StartRead();
  void Fail(const std::error_code& ec);

  AsioSerialLinkOptions options_;
  std::string rate_detail_;
  boost::asio::io_context io_;
  boost::asio::serial_port port_;
  LinkState state_ = LinkState::kClosed;
  std::atomic<bool> wake_{false};
  // One async_read_some is kept outstanding into rx_; Read() runs the io_context until it
  // completes, then hands its bytes out.
  bool read_pending_ = false;
  bool read_done_ = false;
  std::size_t rx_size_ = 0;
  std::size_t rx_offset_ = 0;
  std::error_code rx_error_;
  std::uint8_t rx_[512]{};
};

}  // namespace wmr::serial
