#include "wmr/gate/command_gate.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace wmr::gate {
namespace {

[[noreturn]] void Bad(std::string_view key, std::string_view value, std::string_view want) {
  throw std::invalid_argument("command gate: " + std::string(key) + "=" + std::string(value) +
                              ": " + std::string(want));
}

std::uint64_t ParseCount(std::string_view key, std::string_view value) {
  std::uint64_t n = 0;
  const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), n);
  if (ec != std::errc{} || end != value.data() + value.size() || n == 0) {
    Bad(key, value, "expected a whole number >= 1");
  }
  return n;
}

double ParseLimit(std::string_view key, std::string_view value) {
  const std::string text(value);
  char* end = nullptr;
  const double x = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(x) || x <= 0.0) {
    Bad(key, value, "expected a finite number > 0");
  }
  return x;
}

bool Within(double x, double limit) { return std::fabs(x) <= limit; }

}  // namespace

std::string ToString(const WriterId& id) {
  std::string s;
  s.reserve(33);
  char hex[3];
  for (std::size_t i = 0; i < id.bytes.size(); ++i) {
    if (i == 12) s += '.';
    std::snprintf(hex, sizeof hex, "%02x", id.bytes[i]);
    s += hex;
  }
  return s;
}

const char* Name(Verdict v) {
  switch (v) {
    case Verdict::kAccepted:
      return "accepted";
    case Verdict::kWrongRobot:
      return "wrong_robot";
    case Verdict::kNotFinite:
      return "not_finite";
    case Verdict::kUnknownMode:
      return "unknown_mode";
    case Verdict::kOutOfRange:
      return "out_of_range";
    case Verdict::kFutureSample:
      return "future_sample";
    case Verdict::kOldSample:
      return "old_sample";
    case Verdict::kDuplicate:
      return "duplicate";
    case Verdict::kOtherWriter:
      return "other_writer";
  }
  return "unknown";
}

std::uint64_t GateCounters::rejected() const {
  std::uint64_t n = 0;
  for (int i = 1; i < kVerdictCount; ++i) n += by_verdict[i];
  return n;
}

void Validate(const GateConfig& c) {
  auto positive = [](const char* name, double x) {
    if (!(std::isfinite(x) && x > 0.0)) {
      throw std::invalid_argument(std::string("command gate: ") + name + " = " + std::to_string(x) +
                                  ": expected a finite number > 0");
    }
  };
  if (c.window_samples == 0) {
    throw std::invalid_argument("command gate: window_samples = 0: expected >= 1");
  }
  if (c.writer_switch_cycles == 0) {
    throw std::invalid_argument("command gate: writer_switch_cycles = 0: expected >= 1");
  }
  if (c.writer_takeover_cycles < c.writer_switch_cycles) {
    throw std::invalid_argument(
        "command gate: writer_takeover_cycles = " + std::to_string(c.writer_takeover_cycles) +
        ": expected >= writer_switch_cycles (" + std::to_string(c.writer_switch_cycles) + ")");
  }
  positive("max_abs_torque_nm", c.max_abs_torque_nm);
  positive("max_abs_wheel_speed_rad_s", c.max_abs_wheel_speed_rad_s);
  positive("max_abs_ldot_m_s", c.max_abs_ldot_m_s);
}

void ApplySetting(GateConfig& c, std::string_view kv) {
  const std::size_t eq = kv.find('=');
  if (eq == std::string_view::npos || eq == 0) {
    Bad(kv, "",
        "expected KEY=VALUE (window_samples, writer_switch_cycles, on_invalid, "
        "max_abs_torque_nm, max_abs_wheel_speed_rad_s, max_abs_ldot_m_s)");
  }
  const std::string_view key = kv.substr(0, eq);
  const std::string_view value = kv.substr(eq + 1);
  if (key == "window_samples") {
    c.window_samples = ParseCount(key, value);
  } else if (key == "writer_switch_cycles") {
    c.writer_switch_cycles = ParseCount(key, value);
  } else if (key == "writer_takeover_cycles") {
    c.writer_takeover_cycles = ParseCount(key, value);
  } else if (key == "on_invalid") {
    if (value == "hold") {
      c.on_invalid = OnInvalid::kHold;
    } else if (value == "safe") {
      c.on_invalid = OnInvalid::kSafe;
    } else {
      Bad(key, value, "expected hold or safe");
    }
  } else if (key == "max_abs_torque_nm") {
    c.max_abs_torque_nm = ParseLimit(key, value);
  } else if (key == "max_abs_wheel_speed_rad_s") {
    c.max_abs_wheel_speed_rad_s = ParseLimit(key, value);
  } else if (key == "max_abs_ldot_m_s") {
    c.max_abs_ldot_m_s = ParseLimit(key, value);
  } else {
    Bad(key, value,
        "unknown key (window_samples, writer_switch_cycles, writer_takeover_cycles, "
        "on_invalid, max_abs_torque_nm, max_abs_wheel_speed_rad_s, max_abs_ldot_m_s)");
  }
}

GateConfig GateConfigFor(GateConfig c, std::uint16_t robot_id, int command_timeout_cycles,
                         const std::vector<std::string>& settings) {
  c.robot_id = robot_id;
  if (command_timeout_cycles >= 1) {
    c.writer_switch_cycles = static_cast<std::uint64_t>(command_timeout_cycles);
    c.writer_takeover_cycles = std::max(c.writer_takeover_cycles, c.writer_switch_cycles);
  }
  for (const std::string& s : settings) ApplySetting(c, s);
  Validate(c);
  return c;
}

CommandGate::CommandGate(const GateConfig& config) : c_(config) { Validate(c_); }

Verdict CommandGate::Count(Verdict v) {
  ++n_.by_verdict[static_cast<int>(v)];
  return v;
}

Verdict CommandGate::Check(const Offered& o) const {
  if (!o.mode_known) return Verdict::kUnknownMode;
  const model::Command& c = o.command;
  if (!model::IsFinite(c)) return Verdict::kNotFinite;
  if (!Within(c.torch_rate_m_s, c_.max_abs_ldot_m_s)) return Verdict::kOutOfRange;
  if (c.mode == model::CommandMode::kTorque) {
    if (!Within(c.tau_nm[0], c_.max_abs_torque_nm) || !Within(c.tau_nm[1], c_.max_abs_torque_nm)) {
      return Verdict::kOutOfRange;
    }
  } else if (!Within(c.wheel_speed_sp_rad_s[0], c_.max_abs_wheel_speed_rad_s) ||
             !Within(c.wheel_speed_sp_rad_s[1], c_.max_abs_wheel_speed_rad_s)) {
    return Verdict::kOutOfRange;
  }
  return Verdict::kAccepted;
}

void CommandGate::OnWriterGone(const WriterId& id) {
  if (following_ && id == followed_) followed_gone_ = true;
}

Verdict CommandGate::Offer(const Offered& o, std::uint64_t newest, bool have_sample) {
  switched_ = false;
  followed_first_ = false;
  wants_safe_ = false;
  if (o.robot_id != c_.robot_id) return Count(Verdict::kWrongRobot);
  if (!have_sample || o.seq > newest) return Count(Verdict::kFutureSample);
  if (newest - o.seq >= c_.window_samples) return Count(Verdict::kOldSample);
  const bool mine = following_ && o.writer == followed_;
  // Invalid commands are counted by their reason whoever sent them; only the followed writer's
  // can ask for the safe state.
  const Verdict v = Check(o);
  if (v != Verdict::kAccepted) {
    wants_safe_ = mine && c_.on_invalid == OnInvalid::kSafe;
    return Count(v);
  }
  // A newest sample below the last accepted: the robot side started again (a new run).
  const bool restarted = following_ && (accepted_at_ > newest || last_seq_ > newest);
  if (following_ && !mine && !restarted) {
    const std::uint64_t silent = newest - accepted_at_;
    const bool may_switch = (followed_gone_ && silent >= c_.writer_switch_cycles) ||
                            silent >= c_.writer_takeover_cycles;
    if (!may_switch) return Count(Verdict::kOtherWriter);
  }
  // Never back in time, whoever writes: a sample already answered is not answered again.
  if (following_ && !restarted && o.seq <= last_seq_) return Count(Verdict::kDuplicate);
  if (!mine) {
    switched_ = following_;
    followed_first_ = !following_;
    if (switched_) ++n_.writer_switches;
    following_ = true;
    followed_ = o.writer;
    followed_gone_ = false;
    if (events_.size() < kMaxEvents) events_.push_back({followed_first_, o.seq, o.writer});
  }
  last_seq_ = o.seq;
  accepted_at_ = newest;
  return Count(Verdict::kAccepted);
}

}  // namespace wmr::gate
