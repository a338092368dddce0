#pragma once
// CommandGate: which wmr/command samples the robot side (the plant, the serial bridge in robot
// role) applies. Pure: no DDS, no clock; the caller gives each received command with the identity
// of the DDS writer that sent it and the newest sample it has published. README.md beside this
// folder states the rule; in short:
//
// - A command must be for this robot (else kWrongRobot) and answer a sample the robot side has
//   published, one of the last `window_samples` (else kFutureSample: a seq not yet published, or
//   kOldSample); it must be finite, of a known mode and within the configured limits (else
//   kNotFinite, kUnknownMode, kOutOfRange), whoever wrote it: these are counted by reason.
// - It must answer a later sample than the last command applied from the same writer (else
//   kDuplicate).
// - One writer is followed at a time: the first whose command passes. Another writer's commands
//   are ignored (kOtherWriter) until the followed one is gone (DDS told the caller its liveliness
//   was lost or it unmatched: OnWriterGone) and no command of it was accepted while the robot
//   side published `writer_switch_cycles` samples, or, gone or not, none was accepted over
//   `writer_takeover_cycles` samples (a live but silent controller). Then the next writer whose
//   command passes and answers a later sample than the last one applied is followed (a switch).
//
// So no seq, however large, locks the robot out of its controller: a seq beyond the robot's own
// samples is refused, and a restarted controller (a new writer) is followed again within
// writer_switch_cycles samples of the old one's loss. Silence is counted in samples published
// while no command of the followed writer was accepted (not in the seqs it answered), so a burst
// of late commands after a host stall does not hand the robot to another writer. The gate does
// not tell a legitimate writer from an intruder that came first, or that answers while the real
// controller is gone: that is DDS Security's job (access control on wmr/command).

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "wmr/model/command.hpp"

namespace wmr::gate {

// The DDS writer's GUID (16 bytes: prefix and entity id), as SampleInfo gives it.
struct WriterId {
  std::array<std::uint8_t, 16> bytes{};
  friend bool operator==(const WriterId&, const WriterId&) = default;
};
std::string ToString(const WriterId& id);  // hex, prefix.entity

enum class Verdict : std::uint8_t {
  kAccepted,
  kWrongRobot,
  kNotFinite,
  kUnknownMode,
  kOutOfRange,
  kFutureSample,
  kOldSample,
  kDuplicate,
  kOtherWriter,
};
inline constexpr int kVerdictCount = 9;
// Snake-case names, as in the stats files: "accepted", "wrong_robot", ...
const char* Name(Verdict v);

// What the robot side does with an invalid command (not finite, unknown mode, out of range) from
// the writer it follows. Commands from other writers, old or duplicate ones never change its
// state.
enum class OnInvalid : std::uint8_t {
  kHold,  // ignore it: the last good command is held (the command timeout still runs)
  kSafe,  // the safe state at once (wheels stopped, torch held) until a good command
};

struct GateConfig {
  std::uint16_t robot_id = 1;
  std::uint64_t window_samples = 8;  // a command may answer one of the last N samples
  // The followed writer gone (liveliness lost, unmatched) and silent this many samples: another
  // may be followed. Default: the process's command timeout.
  std::uint64_t writer_switch_cycles = 5;
  // Silent this many samples although alive: another may be followed (5 s at 10 ms).
  std::uint64_t writer_takeover_cycles = 500;
  OnInvalid on_invalid = OnInvalid::kHold;
  double max_abs_torque_nm = 50.0;          // |tau_rw|, |tau_lw| (mode TORQUE)
  double max_abs_wheel_speed_rad_s = 50.0;  // |set-point| (mode WHEEL_SPEED)
  double max_abs_ldot_m_s = 0.5;            // |l-dot| (both modes)
};

// Throws std::invalid_argument naming the field and the value.
void Validate(const GateConfig& config);

// Sets one field from "key=value" (keys as the struct's fields, on_invalid=hold|safe); throws
// std::invalid_argument with the key, the value and what is accepted. For the --command-gate
// flag of wmr-plant and wmr-serial-bridge (launcher/README.md: the session's command_gate map).
void ApplySetting(GateConfig& config, std::string_view key_equals_value);
// The help text of that flag.
inline constexpr const char* kSettingHelp =
    "KEY=VALUE, repeatable: which wmr/command samples are applied (services/gate/README.md): "
    "window_samples, writer_switch_cycles, writer_takeover_cycles, on_invalid=hold|safe, "
    "max_abs_torque_nm, "
    "max_abs_wheel_speed_rad_s, max_abs_ldot_m_s";

// The configuration of a robot-side process: `base` (the process's defaults) with its robot_id,
// writer_switch_cycles = its command timeout (a controller silent that long is replaced, as the
// safe state is entered), then the KEY=VALUE settings in order (ApplySetting). Throws
// std::invalid_argument.
GateConfig GateConfigFor(GateConfig base, std::uint16_t robot_id, int command_timeout_cycles,
                         const std::vector<std::string>& settings);

// A received command as the transport decoded it.
struct Offered {
  WriterId writer;
  std::uint16_t robot_id = 0;
  std::uint64_t seq = 0;  // the sample it answers
  model::Command command;
  bool mode_known = true;  // false: the wire carried a mode this build does not know
};

struct GateCounters {
  std::array<std::uint64_t, kVerdictCount> by_verdict{};
  std::uint64_t writer_switches = 0;
  std::uint64_t count(Verdict v) const { return by_verdict[static_cast<int>(v)]; }
  std::uint64_t rejected() const;  // everything but kAccepted
};

// The first writer followed, or a switch to another.
struct FollowEvent {
  bool first = true;         // false: a switch
  std::uint64_t sample = 0;  // the seq of the command that made the writer followed
  WriterId writer;
};

class CommandGate {
 public:
  // Throws std::invalid_argument for a bad configuration.
  explicit CommandGate(const GateConfig& config);

  // Judges one command. `newest_sample`: the seq of the newest sample published (a command may
  // answer newest_sample - window_samples + 1 .. newest_sample); `have_sample`: false before the
  // first one (everything is then kFutureSample).
  Verdict Offer(const Offered& command, std::uint64_t newest_sample, bool have_sample = true);

  // DDS says writer `id` went away (liveliness lost, unmatched). Only the followed one matters.
  void OnWriterGone(const WriterId& id);
  bool followed_gone() const { return followed_gone_; }

  // True when the last Offer switched the followed writer, or followed the first one (the
  // caller logs it; events() has it).
  bool switched() const { return switched_; }
  bool followed_first() const { return followed_first_; }
  // True when the last Offer was an invalid command of the followed writer and on_invalid is
  // kSafe: the caller enters the safe state.
  bool wants_safe_state() const { return wants_safe_; }

  bool following() const { return following_; }
  const WriterId& followed() const { return followed_; }
  // The seq answered by the followed writer's last accepted command (valid if following()).
  std::uint64_t last_accepted_seq() const { return last_seq_; }
  const GateConfig& config() const { return c_; }
  const GateCounters& counters() const { return n_; }
  // Every follow and switch, up to kMaxEvents (then only counted).
  static constexpr std::size_t kMaxEvents = 1000;
  const std::vector<FollowEvent>& events() const { return events_; }

 private:
  Verdict Count(Verdict v);
  Verdict Check(const Offered& o) const;

  const GateConfig c_;
  GateCounters n_;
  bool following_ = false;
  WriterId followed_{};
  std::uint64_t last_seq_ = 0;
  std::uint64_t accepted_at_ = 0;  // newest sample when the followed writer's last was accepted
  bool followed_gone_ = false;
  bool switched_ = false;
  bool followed_first_ = false;
  bool wants_safe_ = false;
  std::vector<FollowEvent> events_;
};

}  // namespace wmr::gate
