#include "wmr/serial/asio_serial_link.hpp"

#include <algorithm>
#include <boost/asio/write.hpp>
#include <cstring>
#include <utility>

#include "wmr/serial/baud_rate.hpp"

namespace wmr::serial {

namespace asio = boost::asio;

AsioSerialLink::AsioSerialLink(AsioSerialLinkOptions options)
    : options_(std::move(options)), port_(io_) {}

AsioSerialLink::~AsioSerialLink() { Close(); }

std::error_code AsioSerialLink::Open() {
  Close();
  boost::system::error_code bec;
  // Asio's open() puts the terminal in raw mode (no echo, no line editing, no CR/LF mapping).
  rate_detail_.clear();
  const BaudRateKind kind = ClassifyBaudRate(options_.baud_rate);
  if (kind == BaudRateKind::kInvalid) {
    rate_detail_ = BaudRateProblem(options_.baud_rate);
    state_ = LinkState::kDisconnected;
    return make_error_code(BaudRateErrc::kInvalidRate);
  }
  port_.open(options_.path, bec);
  // Asio takes only the termios B-rates; a custom rate is set last, below, with termios2 (the
  // options set here rewrite c_cflag through tcsetattr, which would drop BOTHER).
  if (!bec && kind == BaudRateKind::kStandard) {
    port_.set_option(asio::serial_port_base::baud_rate(options_.baud_rate), bec);
  }
  if (!bec) port_.set_option(asio::serial_port_base::character_size(8), bec);
  if (!bec) {
    port_.set_option(asio::serial_port_base::parity(asio::serial_port_base::parity::none), bec);
  }
  if (!bec) {
    port_.set_option(asio::serial_port_base::stop_bits(asio::serial_port_base::stop_bits::one),
                     bec);
  }
  if (!bec) {
    port_.set_option(
        asio::serial_port_base::flow_control(asio::serial_port_base::flow_control::none), bec);
  }
  if (bec) {
    boost::system::error_code ignored;
    port_.close(ignored);
    state_ = LinkState::kDisconnected;
    return bec;
  }
  const bool pty = IsPseudoTerminal(port_.native_handle());
  if (kind == BaudRateKind::kCustom) {
    unsigned applied = 0;
    int os_error = 0;
    if (const std::error_code ec =
            ApplyCustomBaudRate(port_.native_handle(), options_.baud_rate, applied, os_error)) {
      rate_detail_ = std::to_string(options_.baud_rate) + " baud (custom, termios2 BOTHER): " +
                     (os_error != 0 ? std::string("ioctl: ") + std::strerror(os_error)
                                    : "the driver reports " + std::to_string(applied) + " baud");
      boost::system::error_code ignored;
      port_.close(ignored);
      state_ = LinkState::kDisconnected;
      return ec;
    }
  }
  rate_detail_ = std::to_string(options_.baud_rate) + " baud (" + ToString(kind) +
                 (kind == BaudRateKind::kCustom ? ", termios2 BOTHER" : "") + ")" +
                 (pty ? "; a pseudo-terminal: the rate is stored, not emulated" : "");
  state_ = LinkState::kOpen;
  return {};
}

void AsioSerialLink::Close() {
  if (port_.is_open()) {
    boost::system::error_code ignored;
    port_.cancel(ignored);
    port_.close(ignored);
  }
  // Let a cancelled read's handler run, so nothing refers to rx_ afterwards.
  io_.restart();
  io_.poll();
  io_.restart();
  read_pending_ = false;
  read_done_ = false;
  rx_size_ = rx_offset_ = 0;
  if (state_ == LinkState::kOpen) state_ = LinkState::kClosed;
}

void AsioSerialLink::Fail(const std::error_code& ec) {
  (void)ec;
  Close();
  state_ = LinkState::kDisconnected;
}

void AsioSerialLink::StartRead() {
  read_pending_ = true;
  read_done_ = false;
  port_.async_read_some(asio::buffer(rx_),
                        [this](const boost::system::error_code& e, std::size_t n) {
                          read_done_ = true;
                          rx_error_ = e;
                          rx_size_ = n;
                          rx_offset_ = 0;
                        });
}

std::size_t AsioSerialLink::Read(std::span<std::uint8_t> buffer, std::chrono::nanoseconds timeout,
                                 std::error_code& ec) {
  ec.clear();
  if (state_ != LinkState::kOpen) {
    ec = std::make_error_code(std::errc::not_connected);
    return 0;
  }
  if (!read_pending_) StartRead();
  if (!read_done_) {
    io_.restart();
    // A Wake() between restart() and run_for() leaves the stop flag set: run_for returns at once.
    if (wake_.exchange(false)) {
      io_.poll();
    } else {
      io_.run_for(timeout);
      wake_.store(false);
    }
  }
  if (!read_done_) return 0;
  if (rx_error_) {
    ec = rx_error_;
    Fail(ec);
    return 0;
  }
  if (rx_size_ == 0) {  // end of file: the other side of a pty went away
    ec = std::make_error_code(std::errc::io_error);
    Fail(ec);
    return 0;
  }
  const std::size_t n = std::min(buffer.size(), rx_size_ - rx_offset_);
  std::memcpy(buffer.data(), rx_ + rx_offset_, n);
  rx_offset_ += n;
  if (rx_offset_ == rx_size_) read_pending_ = read_done_ = false;
  return n;
}

std::size_t AsioSerialLink::Write(std::span<const std::uint8_t> bytes, std::error_code& ec) {
  ec.clear();
  if (state_ != LinkState::kOpen) {
    ec = std::make_error_code(std::errc::not_connected);
    return 0;
  }
  boost::system::error_code bec;
  const std::size_t n = asio::write(port_, asio::buffer(bytes.data(), bytes.size()), bec);
  if (bec) {
    ec = bec;
    Fail(ec);
  }
  return n;
}

void AsioSerialLink::Wake() {
  wake_.store(true);
  io_.stop();
}

}  // namespace wmr::serial
