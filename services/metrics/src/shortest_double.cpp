#include "wmr/metrics/shortest_double.hpp"

#include <array>
#include <bit>
#include <charconv>
#include <cstdint>
#include <cstring>

namespace wmr::metrics {
namespace {

__extension__ using U128 = unsigned __int128;

// 5^0 .. 5^31, exact (5^31 < 2^72).
constexpr std::array<U128, 32> kPow5 = [] {
  std::array<U128, 32> p{};
  p[0] = 1;
  for (std::size_t i = 1; i < p.size(); ++i) p[i] = p[i - 1] * 5;
  return p;
}();

char* Fallback(double value, char* out) {
  return std::to_chars(out, out + kShortestDoubleBuffer, value).ptr;
}

constexpr std::array<char, 200> kPairs = [] {
  std::array<char, 200> t{};
  for (std::size_t i = 0; i < 100; ++i) {
    t[2 * i] = static_cast<char>('0' + i / 10);
    t[2 * i + 1] = static_cast<char>('0' + i % 10);
  }
  return t;
}();

void Write2(std::uint32_t v, char* p) { std::memcpy(p, &kPairs[2 * v], 2); }

void Write8(std::uint32_t v, char* p) {  // v < 10^8, with leading zeros
  const std::uint32_t hi = v / 10000;
  const std::uint32_t lo = v % 10000;
  Write2(hi / 100, p);
  Write2(hi % 100, p + 2);
  Write2(lo / 100, p + 4);
  Write2(lo % 100, p + 6);
}

// The decimal digits of c (0 < c < 10^18) in buf[0, 18), leading zeros skipped; returns the
// first digit. Two digits a step: the plain c % 10 loop was half of the formatting time.
const char* Digits(std::uint64_t c, char* buf) {
  const auto low = static_cast<std::uint32_t>(c % 100000000);
  const std::uint64_t rest = c / 100000000;
  Write2(static_cast<std::uint32_t>(rest / 100000000), buf);
  Write8(static_cast<std::uint32_t>(rest % 100000000), buf + 2);
  Write8(low, buf + 10);
  const char* p = buf;
  while (*p == '0') ++p;
  return p;
}

}  // namespace

char* FormatShortest(double value, char* out) {
  const auto bits = std::bit_cast<std::uint64_t>(value);
  const auto biased = static_cast<int>((bits >> 52) & 0x7ff);
  const std::uint64_t fraction = bits & ((std::uint64_t{1} << 52) - 1);
  // Zeros, subnormals, infinities, NaN and powers of two (whose lower neighbour is closer than
  // the upper one) are left to the library, and so are magnitudes of 2^53 and more: the
  // library writes those integers exactly in fixed form, not as their shortest digits.
  if (biased == 0 || biased >= 1075 + 1 || fraction == 0) return Fallback(value, out);
  const std::uint64_t m = fraction | (std::uint64_t{1} << 52);
  const int e = biased - 1075;  // |value| = m 2^e, 2^52 <= m < 2^53, e <= 0
  // k = floor(log10(2^(e + 52))), so |value| is in [10^k, 2 10^(k+1)).
  const int k = ((e + 52) * 78913) >> 18;
  const int s = 16 - k;  // |value| 10^s is in [10^16, 2 10^17)
  if (s < 0 || s >= static_cast<int>(kPow5.size())) return Fallback(value, out);

  // Scaled by 10^s, exactly: |value| = B / 2^u, and the values that read back to it lie in
  // [(B - W) / 2^u, (B + W) / 2^u], ends included when m is even (reading rounds ties to even).
  const U128 w = kPow5[static_cast<std::size_t>(s)];
  const U128 b = static_cast<U128>(2 * m) * w;
  const int u = 1 - (s + e);
  const bool ends_in = (m & 1) == 0;
  std::uint64_t vr, vm, vp;  // value (floor), smallest and largest integers of the interval
  U128 rem = 0, half = 0;    // value - vr = rem / 2^u; half = 2^u / 2
  if (u > 0) {
    if (u >= 127) return Fallback(value, out);
    const U128 mask = (static_cast<U128>(1) << u) - 1;
    vr = static_cast<std::uint64_t>(b >> u);
    rem = b & mask;
    half = static_cast<U128>(1) << (u - 1);
    const U128 hi = b + w;
    const U128 lo = b - w;
    vp = static_cast<std::uint64_t>(hi >> u);
    if ((hi & mask) == 0 && !ends_in) --vp;
    vm = static_cast<std::uint64_t>(lo >> u);
    if ((lo & mask) != 0 || !ends_in) ++vm;
  } else {
    vr = static_cast<std::uint64_t>(b << -u);
    vp = static_cast<std::uint64_t>((b + w) << -u) - (ends_in ? 0 : 1);
    vm = static_cast<std::uint64_t>((b - w) << -u) + (ends_in ? 0 : 1);
  }

  // The most trailing decimal places j such that a multiple of 10^j lies in [vm, vp].
  int j = 0;
  while (true) {
    const std::uint64_t np = vp / 10;
    const std::uint64_t nm = (vm + 9) / 10;
    if (np < nm) break;
    vp = np;
    vm = nm;
    ++j;
  }
  // The multiple of 10^j nearest to the value, ties to even.
  std::uint64_t c = vr;
  bool up;
  if (j == 0) {
    up = rem > half || (rem == half && half != 0 && (c & 1) != 0);
  } else {
    bool below = rem != 0;  // anything under the last digit removed
    unsigned last = 0;
    for (int i = 0; i < j; ++i) {
      below = below || last != 0;
      last = static_cast<unsigned>(c % 10);
      c /= 10;
    }
    up = last > 5 || (last == 5 && (below || (c & 1) != 0));
  }
  c += up ? 1 : 0;
  // Proven not to happen; kept as a guard so a slip can only cost speed, never a wrong digit.
  if (c < vm || c > vp || c % 10 == 0) return Fallback(value, out);

  // The digits in [d, d + n), with slack after them: the copies below move a fixed 18 bytes
  // (no call to memcpy for a variable length) and then advance by the real count.
  char digits[18 + 18];
  const char* const d = Digits(c, digits);
  const int n = static_cast<int>(digits + 18 - d);
  const int exp10 = n - 1 + j - s;  // |value| ~ d.ddd 10^exp10
  const int abs_exp = exp10 < 0 ? -exp10 : exp10;
  const int sci_len = n + (n > 1 ? 1 : 0) + 2 + (abs_exp >= 100 ? 3 : 2);
  const int fixed_len = exp10 >= 0 ? (n <= exp10 + 1 ? exp10 + 1 : n + 1) : n + 1 - exp10;

  char* p = out;
  if (bits >> 63) *p++ = '-';
  if (fixed_len <= sci_len) {
    if (exp10 < 0) {
      *p++ = '0';
      *p++ = '.';
      for (int i = 0; i < -exp10 - 1; ++i) *p++ = '0';
      std::memcpy(p, d, 18);
      p += n;
    } else if (n <= exp10 + 1) {
      std::memcpy(p, d, 18);
      p += n;
      for (int i = n; i < exp10 + 1; ++i) *p++ = '0';
    } else {
      std::memcpy(p, d, 18);
      p += exp10 + 1;
      *p++ = '.';
      std::memcpy(p, d + exp10 + 1, 18);
      p += n - exp10 - 1;
    }
  } else {
    *p++ = d[0];
    if (n > 1) {
      *p++ = '.';
      std::memcpy(p, d + 1, 18);
      p += n - 1;
    }
    *p++ = 'e';
    *p++ = exp10 < 0 ? '-' : '+';
    if (abs_exp >= 100) *p++ = static_cast<char>('0' + abs_exp / 100);
    *p++ = static_cast<char>('0' + abs_exp / 10 % 10);
    *p++ = static_cast<char>('0' + abs_exp % 10);
  }
  return p;
}

}  // namespace wmr::metrics
