#include "wmr/app/cli_checks.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace wmr::app {
namespace {

std::string Shown(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

CLI::Validator Bounded(double lo, bool lo_open, double hi) {
  const std::string range = std::string(lo_open ? "(" : "[") + Shown(lo) + ", " + Shown(hi) + "]";
  return CLI::Validator(
      [=](std::string& input) -> std::string {
        const std::optional<double> v = FiniteNumber(input);
        const bool in = v && (lo_open ? *v > lo : *v >= lo) && *v <= hi;
        return in ? std::string{} : "must be a number in " + range + ", got '" + input + "'";
      },
      "NUMBER in " + range);
}

}  // namespace

std::optional<double> FiniteNumber(std::string_view text) {
  const auto blank = [](char c) { return c == ' ' || c == '\t'; };
  while (!text.empty() && blank(text.front())) text.remove_prefix(1);
  while (!text.empty() && blank(text.back())) text.remove_suffix(1);
  if (text.starts_with('+')) text.remove_prefix(1);
  double v = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc{} || end != text.data() + text.size() || !std::isfinite(v))
    return std::nullopt;
  return v;
}

CLI::Validator NumberIn(double lo, double hi) { return Bounded(lo, false, hi); }

CLI::Validator PositiveUpTo(double hi) { return Bounded(0.0, true, hi); }

CLI::Validator NonNegativeUpTo(double hi) { return Bounded(0.0, false, hi); }

}  // namespace wmr::app
