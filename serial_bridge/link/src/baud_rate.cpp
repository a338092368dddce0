#include "wmr/serial/baud_rate.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>

namespace wmr::serial {

namespace {

// The rates Boost.Asio's serial_port_base::baud_rate maps to a termios B-constant on Linux
// (boost/asio/impl/serial_port_base.ipp): B1500000 and B2500000 exist in termios but not there,
// so they go through termios2 like any custom rate.
constexpr unsigned kStandardRates[] = {
    50,     75,     110,     134,     150,     200,     300,     600,    1200,   1800,
    2400,   4800,   9600,    19200,   38400,   57600,   115200,  230400, 460800, 500000,
    576000, 921600, 1000000, 1152000, 2000000, 3000000, 3500000, 4000000};

class BaudRateCategoryImpl final : public std::error_category {
 public:
  const char* name() const noexcept override { return "wmr-serial-baud"; }
  std::string message(int value) const override {
    switch (static_cast<BaudRateErrc>(value)) {
      case BaudRateErrc::kInvalidRate:
        return "invalid baud rate (accepted: 1.." + std::to_string(kMaxBaudRate) + ")";
      case BaudRateErrc::kCustomRateRefused:
        return "the device refused a custom (non-termios) baud rate: termios2 BOTHER (TCSETS2) "
               "failed, so its driver cannot run a non-standard rate; use a standard rate "
               "(--baud 115200, 230400, 460800, 500000 ...) on both ends or an adapter whose "
               "driver supports custom rates (FTDI, CP210x)";
      case BaudRateErrc::kCustomRateNotApplied:
        return "the device did not apply the custom baud rate: after termios2 BOTHER the driver "
               "reports a rate more than 2 % away (its divisor cannot make it); pick a rate the "
               "adapter can divide exactly";
      case BaudRateErrc::kCustomRateUnsupported:
        return "custom (non-termios) baud rates need Linux termios2; this build has none";
    }
    return "unknown baud rate error " + std::to_string(value);
  }
};

}  // namespace

BaudRateKind ClassifyBaudRate(unsigned baud) {
  if (baud == 0 || baud > kMaxBaudRate) return BaudRateKind::kInvalid;
  return std::find(std::begin(kStandardRates), std::end(kStandardRates), baud) !=
                 std::end(kStandardRates)
             ? BaudRateKind::kStandard
             : BaudRateKind::kCustom;
}

const char* ToString(BaudRateKind kind) {
  switch (kind) {
    case BaudRateKind::kStandard:
      return "standard";
    case BaudRateKind::kCustom:
      return "custom";
    case BaudRateKind::kInvalid:
      break;
  }
  return "invalid";
}

bool BaudRateApplied(unsigned asked, unsigned applied) {
  if (asked == 0) return false;
  const double diff = std::abs(static_cast<double>(applied) - static_cast<double>(asked));
  return diff <= kBaudRateTolerance * static_cast<double>(asked);
}

std::string BaudRateProblem(unsigned baud) {
  if (ClassifyBaudRate(baud) != BaudRateKind::kInvalid) return "";
  return "baud rate " + std::to_string(baud) + " is out of range: give 1.." +
         std::to_string(kMaxBaudRate) +
         " (a termios rate such as 115200, or a custom one such "
         "as 250000, set with termios2)";
}

const std::error_category& BaudRateCategory() {
  static const BaudRateCategoryImpl category;
  return category;
}

std::error_code make_error_code(BaudRateErrc e) {
  return {static_cast<int>(e), BaudRateCategory()};
}

}  // namespace wmr::serial
