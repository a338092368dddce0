#pragma once
// Checks for the numeric command-line options of the process shells.
//
// CLI11's PositiveNumber, NonNegativeNumber and Range(double, double) let "nan" through (each
// compares, and every comparison with NaN is false), and PositiveNumber takes 1e300 or "inf". A
// shell that turns such a value into a count of milliseconds or nanoseconds converts a double
// outside the integer's range, which is undefined behaviour, and a timeout of NaN seconds is
// nonsense anyway. These validators accept only a finite number within the stated bounds and
// say which bounds in their error: "--startup-timeout: must be a number in (0, 3600], got 'nan'".
#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <string_view>

namespace wmr::app {

// The number `text` holds as a whole ("+" and surrounding blanks allowed), if it is finite.
std::optional<double> FiniteNumber(std::string_view text);

// A finite number in [lo, hi].
CLI::Validator NumberIn(double lo, double hi);

// A finite number in (0, hi]: a duration, timeout, rate or factor that must be positive.
CLI::Validator PositiveUpTo(double hi);

// A finite number in [0, hi]: as PositiveUpTo where 0 has a meaning ("until a signal", "as fast
// as possible").
CLI::Validator NonNegativeUpTo(double hi);

}  // namespace wmr::app
