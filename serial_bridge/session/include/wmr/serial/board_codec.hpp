// The two role mappings between the board link's messages (messages.h, SI units) and the
// functional core's types (wmr::model), apart from transport: pure functions, no DDS, no clock.
//   robot role:      SENSOR_REPORT -> model::Measurement;  model::Command -> SETPOINT
//   controller role: model::Measurement -> SIM_SENSOR;      BOARD_SETPOINT -> model::Command
// The bridge puts the model types on DDS with wmr::codec (services/codec).
#pragma once

#include <cstdint>

#include "wmr/model/command.hpp"
#include "wmr/model/path.hpp"
#include "wmr/model/sensor.hpp"
#include "wmr/serial/messages.h"

namespace wmr::serial {

// ---- robot role -------------------------------------------------------------------------------

// What the host knows of the robot behind the board: the potentiometers of Eq. (40) and the seam
// (ω_r is not on the wire: it comes from the seam at the sample's time).
struct RobotSensorParams {
  model::PotentiometerParams potentiometer;
  model::Path path = model::Path::PaperDefault();
  double nu_r_m_s = 0.0;
};

// A SENSOR_REPORT as the controller's measurement: errors from the raw counts by Eq. (40),
// encoder speeds, torch length, raw counts, ω_r from the seam at `t_s`.
model::Measurement MeasurementFromReport(const SensorReport& report, std::uint64_t seq, double t_s,
                                         const RobotSensorParams& params);

// wmr/sensor's flags for a report: status | faults << 8.
constexpr std::uint32_t SampleFlags(const SensorReport& report) {
  return static_cast<std::uint32_t>(report.status) |
         (static_cast<std::uint32_t>(report.faults) << 8);
}

// The safe state's SETPOINT: ENABLE = 0 (wheels stopped, torch held), answering `answers`.
Setpoint SafeSetpoint(std::uint8_t answers);

enum class SetpointMapping : std::uint8_t {
  kOk,             // enabled set-points
  kNotWheelSpeed,  // a torque (or unknown-mode) command: the boards take wheel speeds only
};
// The SETPOINT for a command answering report `answers`. A command not in WHEEL_SPEED mode maps
// to the safe set-point. A NaN or out-of-range value is kept: the protocol's encoder refuses it
// (PROTOCOL.md 4), and the caller then sends the safe set-point instead.
SetpointMapping SetpointFromCommand(const model::Command& command, std::uint8_t answers,
                                    Setpoint& out);

// ---- controller role --------------------------------------------------------------------------

// A simulated measurement as SIM_SENSOR: raw counts (clamped to the 10-bit A/D), encoder speeds,
// torch length, ω_r.
SimSensor SimSensorFromMeasurement(const model::Measurement& m);

// The board's answer as a command: wheel speed set-points and l̇ (mode WHEEL_SPEED).
model::Command CommandFromBoardSetpoint(const BoardSetpoint& b);

// What the board's answer says about its law (wmr/controller_state): s1, s2 of Eq. (33) in wire
// resolution; u1, u2 and the error rates are not on the wire.
struct BoardControllerState {
  std::uint64_t seq = 0;  // the sample it answers
  double t_s = 0.0;       // that sample's time
  double s1_m_s = 0.0;
  double s2_rad_s = 0.0;
};

}  // namespace wmr::serial
