#pragma once
// The shortest text of a double that reads back to the same double: the characters of
// std::to_chars(first, last, value) (no format, no precision; C++17 [charconv.to.chars]), which
// samples.csv has always used, about four times as fast. Pure, no allocation, real-time safe.

namespace wmr::metrics {

/// The longest text FormatShortest writes ("-2.2250738585072014e-308").
inline constexpr int kShortestDoubleMaxChars = 24;
/// The room FormatShortest needs at `out`: it may write scratch bytes after the text's end.
inline constexpr int kShortestDoubleBuffer = 40;

/// Writes `value` at `out` exactly as std::to_chars(out, out + 24, value) does and returns the
/// end of the text; [out, out + kShortestDoubleBuffer) must be writable. The digits are the fewest
/// that read back to `value`, the nearest to it among those (ties to even); the form is fixed
/// ("0.0123") or scientific ("1.5e-05"), whichever is shorter, fixed on a tie. Exact integer
/// arithmetic for finite values of magnitude in [1e-15, 1e17) that are not a power of two; other
/// values (zeros, powers of two, subnormals, infinities, NaN, and magnitudes outside that range) go
/// to std::to_chars itself.
char* FormatShortest(double value, char* out);

}  // namespace wmr::metrics
