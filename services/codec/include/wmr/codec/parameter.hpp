#pragma once
// wmr/parameter_request and wmr/parameter_answer samples <-> the controller's parameter changes
// (controller/config's parameter_change.hpp). No participant.

#include <cstdint>
#include <string_view>

#include "wmr/control/parameter_change.hpp"
#include "wmr/msg/wmr.h"

namespace wmr::codec {

/// The longest name or value one assignment can carry on the wire (string<64>).
inline constexpr std::size_t kMaxParameterTextChars = 64;

/// A request for `process` of robot `robot_id`. Throws std::invalid_argument when a name or a value
/// is longer than kMaxParameterTextChars or there are more than kMaxAssignmentsPerChange
/// assignments (the wire would cut them).
msg::ParameterRequest ToParameterRequestMsg(const control::ParameterChange& change,
                                            std::uint16_t robot_id, std::string_view process,
                                            std::int64_t stamp_ns);
control::ParameterChange ToParameterChange(const msg::ParameterRequest& request);

/// The answer of `process` for one outcome; t_s: the simulated time of the sample it applied
/// before (kApplied), else 0. The message is cut to the wire's 255 characters.
msg::ParameterAnswer ToParameterAnswerMsg(const control::ChangeOutcome& outcome,
                                          std::uint16_t robot_id, std::string_view process,
                                          double t_s, std::int64_t stamp_ns);

/// "applied", "scheduled", "rejected".
const char* OutcomeName(msg::ParameterOutcome outcome);
/// The wire's reason as the controller's problem name ("unknown name", ...).
const char* ReasonName(msg::ParameterReason reason);

}  // namespace wmr::codec
