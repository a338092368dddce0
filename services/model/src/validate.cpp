#include "wmr/model/validate.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace wmr::model {
namespace {

[[noreturn]] void Fail(std::string_view name, double value, std::string_view what) {
  std::ostringstream os;
  os.precision(17);
  os << name << " = " << value << ": " << what;
  throw std::invalid_argument(os.str());
}

}  // namespace

void RequireFinite(std::string_view name, double value) {
  if (!std::isfinite(value)) Fail(name, value, "must be a finite number");
}

void RequirePositive(std::string_view name, double value) {
  RequireFinite(name, value);
  if (!(value > 0.0)) Fail(name, value, "must be > 0");
}

void RequireNonNegative(std::string_view name, double value) {
  RequireFinite(name, value);
  if (!(value >= 0.0)) Fail(name, value, "must be >= 0");
}

void RequireInRange(std::string_view name, double value, double lo, double hi) {
  RequireFinite(name, value);
  if (value < lo || value > hi) {
    std::ostringstream os;
    os.precision(17);
    os << "must be in [" << lo << ", " << hi << "]";
    Fail(name, value, os.str());
  }
}

}  // namespace wmr::model
