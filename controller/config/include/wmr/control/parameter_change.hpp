#pragma once
// Live parameter changes of a running controller (issue 15): "name=value" assignments, their
// validation by the scenario file's own reader (ReadControllerParams: a change is checked exactly
// as the same key in a scenario's controller: map would be) and the schedule that applies changes
// at a cycle boundary, before the update of a given sample. Pure: no clock, no DDS, no I/O.
// wmr-controller (requests over wmr/parameter_request, --change) and wmr-sim (--change) share it,
// so a scheduled change gives the same trajectory in both.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "wmr/control/sliding_mode.hpp"

namespace wmr::control {

/// Why a change was refused. The numbering is the wire's (wmr::msg::ParameterReason).
enum class ParameterProblem : std::uint8_t {
  kNone,
  kUnknownName,   ///< not a live parameter (live: LiveParameterNames())
  kOutOfRange,    ///< outside the key's range or choices (a negative gain, switching: foo)
  kNotFinite,     ///< NaN or infinite
  kWrongType,     ///< not a number where a number belongs, a list, a map...
  kMalformed,     ///< not "name=value", no value, not YAML, too many assignments
  kTooLate,       ///< its seq has already been updated
  kInvalid,       ///< refused by the controller's own check for another reason
  kNotSupported,  ///< the target cannot take it (a board without PARAM_SET, a name not on it)
  kNoAnswer,      ///< the board behind a serial bridge did not acknowledge it
};

/// "unknown name", "out of range", ... (what the answer and the launcher print).
const char* ProblemName(ParameterProblem problem);

/// The keys a running controller accepts, in the scenario's dotted form: controller.gains.<k>
/// (k1 k2 k3 k4 k22 p1 p2 q1 q2), controller.boundary_layer, controller.switching. The law, the
/// output mode and the printed variant are not live: they change what the controller is.
const std::vector<std::string>& LiveParameterNames();

/// The most assignments one change may hold (the wire's bound).
inline constexpr std::size_t kMaxAssignmentsPerChange = 16;

/// One "name=value"; the value is YAML text, as in a scenario file or a --set override.
struct ParameterAssignment {
  std::string name;
  std::string value;
};

/// The result of checking a change: kNone, or the problem, the name it is about and a message
/// naming the key and the value ("request: controller.gains.k1 = '-1': must be >= 0").
struct ParameterVerdict {
  ParameterProblem problem{ParameterProblem::kNone};
  std::string name;
  std::string message;
  bool ok() const { return problem == ParameterProblem::kNone; }
};

/// Splits "name=value" (spaces around either trimmed). C's spellings nan, inf, -inf (any case)
/// are taken as YAML's .nan, .inf, -.inf, so they are refused as not finite rather than as not a
/// number. kMalformed when there is no '=', no name or no value.
ParameterVerdict ParseAssignment(std::string_view text, ParameterAssignment& out);

/// `current` with every assignment applied, all or none: each name must be live, and the values
/// are read by ReadControllerParams (the scenario's reader, same ranges, same messages) and the
/// result by the SlidingModeController constructor. `source` starts the messages ("request 7").
/// Never throws; on a problem `out` is left as it was.
ParameterVerdict ApplyAssignments(const ControllerParams& current,
                                  const std::vector<ParameterAssignment>& assignments,
                                  const std::string& source, ControllerParams& out);

/// One change: its assignments and when it applies.
struct ParameterChange {
  std::uint64_t request_id{0};
  /// Applied before the update of the first sample whose seq >= at_seq; none: the next sample.
  std::optional<std::uint64_t> at_seq;
  std::vector<ParameterAssignment> assignments;
};

/// "SEQ:name=value[,name=value...]", the form of wmr-controller's and wmr-sim's --change and of
/// the session's scheduled_changes. Throws config::ConfigError naming what is wrong.
ParameterChange ParseScheduledChange(std::string_view text);
/// Parses every "SEQ:..." text and checks each change against `initial` (in force before the
/// first); the changes in the order given. Throws config::ConfigError naming the bad one.
std::vector<ParameterChange> CheckedScheduledChanges(const std::vector<std::string>& texts,
                                                     const ControllerParams& initial);
/// The same change written back in that form.
std::string FormatScheduledChange(const ParameterChange& change);

enum class ChangeState : std::uint8_t { kScheduled, kApplied, kRejected };

struct ChangeOutcome {
  std::uint64_t request_id{0};
  ChangeState state{ChangeState::kRejected};
  /// kRejected: why. Otherwise problem kNone and the message lists the change, "name=value,...".
  ParameterVerdict verdict;
  /// kApplied: the seq of the first sample updated with it. kScheduled: the seq it waits for.
  std::uint64_t seq{0};
};

/// The parameters in force and the changes waiting for their seq. The owner calls Submit when a
/// change arrives and DueBefore(seq) at the cycle boundary before it updates sample `seq`; a
/// change therefore never takes effect inside an update. Not thread-safe: one thread owns it.
class ParameterSchedule {
 public:
  explicit ParameterSchedule(const ControllerParams& initial) : params_(initial) {}

  /// Checks `change` against the parameters in force now. kRejected (with the verdict), or
  /// kScheduled: held until DueBefore reaches it. `last_updated` is the seq of the last sample
  /// updated (none before the first); a change for a seq at or before it is kTooLate.
  ChangeOutcome Submit(const ParameterChange& change, std::optional<std::uint64_t> last_updated);

  /// Applies, in the order of their seq and then of their submission, every held change due
  /// before the update of sample `seq` (at_seq <= seq, or no at_seq), appending an outcome per
  /// change (kApplied with seq, or kRejected if it no longer fits the parameters in force).
  /// Returns true when the parameters changed.
  bool DueBefore(std::uint64_t seq, std::vector<ChangeOutcome>& outcomes);

  const ControllerParams& params() const { return params_; }
  std::size_t held() const { return held_.size(); }

 private:
  ControllerParams params_;
  std::vector<ParameterChange> held_;  // in submission order
};

}  // namespace wmr::control
