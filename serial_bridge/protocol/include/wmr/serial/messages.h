// The board link messages in SI units: what the serial bridge and the board emulator use.
// Byte layouts, scalings and ranges are in serial_bridge/PROTOCOL.md; the wire structs are
// in wmr_link.h. Plain aggregates, comparable, no invariants beyond their documented ranges.
#pragma once

#include <cstdint>
#include <variant>

#include "wmr_link.h"

namespace wmr::serial {

enum class Role : std::uint8_t {
  kNone = WMR_ROLE_NONE,
  kRobot = WMR_ROLE_ROBOT,            // the board is the plant; the host sends Setpoint
  kController = WMR_ROLE_CONTROLLER,  // the board is the controller; the host sends SimSensor
};

// Host -> board: opens a session and selects the role.
struct Hello {
  Role role = Role::kRobot;
  std::uint8_t period_ms = 10;
  std::uint16_t nonce = 0;
  bool operator==(const Hello&) const = default;
};

// Board -> host: answers Hello.
struct HelloAck {
  std::uint8_t board_id = 0;
  std::uint8_t fw_version = 0;
  std::uint16_t capabilities = 0;  // WMR_CAP_*
  std::uint16_t nonce = 0;
  Role role = Role::kNone;
  std::uint8_t result = WMR_HELLO_OK;  // WMR_HELLO_*
  bool operator==(const HelloAck&) const = default;
};

// Board -> host, robot role, every 10 ms: what the plant's sensors read.
struct SensorReport {
  std::uint16_t adc_linear = 0;  // raw 10-bit A/D counts, 0..1023
  std::uint16_t adc_rotary = 0;  // raw 10-bit A/D counts, 0..1023
  double wheel_speed_right_rad_s = 0.0;
  double wheel_speed_left_rad_s = 0.0;
  double torch_length_m = 0.0;
  std::uint8_t status = 0;  // WMR_STATUS_*
  std::uint8_t faults = 0;  // WMR_FAULT_*
  std::uint16_t cycle = 0;  // board cycle counter, wraps
  bool operator==(const SensorReport&) const = default;
};

// Host -> board, robot role: the controller's set-points for the servo boards.
struct Setpoint {
  double wheel_speed_right_rad_s = 0.0;
  double wheel_speed_left_rad_s = 0.0;
  double torch_rate_m_s = 0.0;
  std::uint8_t answers = 0;  // seq of the SensorReport these were computed from
  bool enable = false;       // false: the board holds the safe state
  bool operator==(const Setpoint&) const = default;
};

// Host -> board, controller role: simulated sensor values for the board's control law.
struct SimSensor {
  std::uint16_t adc_linear = 0;  // 0..1023
  std::uint16_t adc_rotary = 0;  // 0..1023
  double wheel_speed_right_rad_s = 0.0;
  double wheel_speed_left_rad_s = 0.0;
  double torch_length_m = 0.0;
  double omega_ref_rad_s = 0.0;  // reference angular rate, Eq. (17)
  bool operator==(const SimSensor&) const = default;
};

// Board -> host, controller role: the board's set-points and its internals for diagnosis.
struct BoardSetpoint {
  double wheel_speed_right_rad_s = 0.0;
  double wheel_speed_left_rad_s = 0.0;
  double torch_rate_m_s = 0.0;
  double s1_m_s = 0.0;    // sliding surface s1, Eq. (33)
  double s2_rad_s = 0.0;  // sliding surface s2, Eq. (33)
  double e1_m = 0.0;      // tracking errors, Eq. (40)
  double e2_m = 0.0;
  double e3_rad = 0.0;
  std::uint8_t answers = 0;  // seq of the SimSensor these were computed from
  std::uint8_t status = 0;   // WMR_STATUS_*
  bool operator==(const BoardSetpoint&) const = default;
};

// Either direction, when no cyclic message flows.
struct Heartbeat {
  std::uint16_t cycle = 0;
  std::uint8_t status = 0;
  std::uint8_t faults = 0;
  bool operator==(const Heartbeat&) const = default;
};

// Board -> host: a fault; the board is in the safe state until the next Hello.
struct Fault {
  std::uint8_t reason = 0;  // WMR_REASON_*
  std::uint8_t detail = 0;
  std::uint16_t cycle = 0;
  bool operator==(const Fault&) const = default;
};

// Either direction: stop now; latched until the next accepted Hello.
struct Estop {
  std::uint8_t reason = 0;  // WMR_REASON_*
  std::uint8_t detail = 0;
  std::uint16_t cycle = 0;
  bool operator==(const Estop&) const = default;
};

// Host -> board, controller role, only to a board announcing WMR_CAP_PARAM_SET: one live
// constant of the board's law. `value` is in the board's own format (Q8.24, or the switching
// code): the conversion from SI is the board's constant table's (board/board_constants.hpp).
struct ParamSet {
  std::uint16_t request_id = 0;                    // never 0
  std::uint32_t apply_seq = WMR_PARAM_APPLY_NEXT;  // the board's sample number, or next
  std::uint8_t param_id = 0;                       // WMR_PARAM_*
  bool more = false;  // more ParamSets of this request follow: applied together
  std::int32_t value = 0;
  bool operator==(const ParamSet&) const = default;
};

// Board -> host: a ParamSet request applied (status WMR_PARAM_OK) or refused.
struct ParamAck {
  std::uint16_t request_id = 0;
  std::uint8_t status = WMR_PARAM_OK;  // WMR_PARAM_*: the wire's ParameterReason numbering
  bool duplicate = false;              // applied before (its ACK was lost): not applied again
  std::uint32_t applied_seq = 0;       // the board's sample number first updated with it
  std::uint8_t answers = 0;            // seq of that SimSensor frame
  bool operator==(const ParamAck&) const = default;
};

using Payload = std::variant<Hello, HelloAck, SensorReport, Setpoint, SimSensor, BoardSetpoint,
                             Heartbeat, Fault, Estop, ParamSet, ParamAck>;

// One frame's content. seq is the sender's frame counter (+1 per frame sent, wraps at 256).
struct Message {
  std::uint8_t seq = 0;
  Payload payload;
  bool operator==(const Message&) const = default;
};

}  // namespace wmr::serial
