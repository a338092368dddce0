#pragma once
// Parameter checks used at construction time: a bad parameter throws std::invalid_argument
// with its name and value. Never used inside the control loop.

#include <string_view>

namespace wmr::model {

void RequireFinite(std::string_view name, double value);
void RequirePositive(std::string_view name, double value);
void RequireNonNegative(std::string_view name, double value);
/// lo < value < hi is not required; this checks lo <= value <= hi.
void RequireInRange(std::string_view name, double value, double lo, double hi);

}  // namespace wmr::model
