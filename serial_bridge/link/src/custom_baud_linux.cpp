// termios2 with BOTHER: the one translation unit that includes <asm/termbits.h> (its struct
// termios and constants clash with glibc's <termios.h>, so nothing else here includes either).
#include <sys/stat.h>
#include <sys/sysmacros.h>

#include <cerrno>

#include "wmr/serial/baud_rate.hpp"

#if defined(__linux__)
#include <asm/termbits.h>
#include <sys/ioctl.h>
#endif

namespace wmr::serial {

std::error_code ApplyCustomBaudRate(int fd, unsigned baud, unsigned& applied, int& os_error) {
  applied = 0;
  os_error = 0;
  if (ClassifyBaudRate(baud) == BaudRateKind::kInvalid) {
    return make_error_code(BaudRateErrc::kInvalidRate);
  }
#if defined(__linux__) && defined(TCGETS2) && defined(BOTHER)
  struct termios2 tio {};
  if (::ioctl(fd, TCGETS2, &tio) != 0) {
    os_error = errno;
    return make_error_code(BaudRateErrc::kCustomRateRefused);
  }
  tio.c_cflag &= ~static_cast<tcflag_t>(CBAUD);
  tio.c_cflag |= BOTHER;
  tio.c_ospeed = baud;
  // The input rate follows the output rate (CIBAUD = 0: "same as output").
  tio.c_cflag &= ~static_cast<tcflag_t>(CBAUD << IBSHIFT);
  tio.c_ispeed = baud;
  if (::ioctl(fd, TCSETS2, &tio) != 0) {
    os_error = errno;
    return make_error_code(BaudRateErrc::kCustomRateRefused);
  }
  struct termios2 back {};
  if (::ioctl(fd, TCGETS2, &back) != 0) {
    os_error = errno;
    return make_error_code(BaudRateErrc::kCustomRateRefused);
  }
  applied = back.c_ospeed;
  if (!BaudRateApplied(baud, applied)) {
    return make_error_code(BaudRateErrc::kCustomRateNotApplied);
  }
  return {};
#else
  (void)fd;
  return make_error_code(BaudRateErrc::kCustomRateUnsupported);
#endif
}

std::error_code ReadBaudRate(int fd, unsigned& baud, int& os_error) {
  baud = 0;
  os_error = 0;
#if defined(__linux__) && defined(TCGETS2)
  struct termios2 tio {};
  if (::ioctl(fd, TCGETS2, &tio) != 0) {
    os_error = errno;
    return make_error_code(BaudRateErrc::kCustomRateRefused);
  }
  baud = tio.c_ospeed;
  return {};
#else
  (void)fd;
  return make_error_code(BaudRateErrc::kCustomRateUnsupported);
#endif
}

bool IsPseudoTerminal(int fd) {
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISCHR(st.st_mode)) return false;
  const unsigned m = major(st.st_rdev);
  return m >= 136 && m <= 143;
}

}  // namespace wmr::serial
