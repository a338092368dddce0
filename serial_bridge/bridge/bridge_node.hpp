// wmr-serial-bridge: DDS on one side, the robot's main board on a serial link on the other.
//   robot role:      board SENSOR_REPORT -> wmr/sensor;  wmr/command -> SETPOINT
//   controller role: wmr/sensor -> SIM_SENSOR;  board BOARD_SETPOINT -> wmr/command
// See serial_bridge/README.md for the watchdogs, the safe state and the statistics.
#pragma once

#include <cstdint>
#include <string>

#include "wmr/app/exit_code.hpp"
#include "wmr/app/stop_signal.hpp"
#include "wmr/dds/participant_factory.hpp"
#include "wmr/dds/topic_traits.hpp"
#include "wmr/scenario/scenario.hpp"
#include "wmr/serial/board_session.hpp"
#include "wmr/serial/link_quality.h"
#include "wmr/serial/messages.h"
#include "wmr/serial/serial_link.hpp"

namespace wmr::serial {

struct BridgeOptions {
  std::string port;
  // false (the default): a port that does not exist, or that this process may not open for
  // reading and writing, fails the start with a clear message (exit 2). true: wait for it (a
  // board plugged in later, an emulator that creates its pty later), retrying with backoff.
  bool wait_for_port = false;
  unsigned baud_rate = 115200;
  Role role = Role::kRobot;
  std::uint16_t robot_id = 1;
  dds::ParticipantOptions dds;
  dds::QosVariant qos = dds::QosVariant::kDefault;
  scenario::Scenario scenario;      // robot role: the potentiometers (40) and the seam (omega_r)
  double link_timeout_s = 0.05;     // no valid frame from the board for this long: safe state
  int command_timeout_cycles = 5;   // robot role: reports without an answering wmr/command
  double startup_timeout_s = 10.0;  // wait this long for the DDS peers
  double duration_s = 0.0;          // stop after this long in session (0: until a signal)
  // PROTOCOL.md 3: more than max_rejected_ratio of the frames received over the window rejected:
  // the link is bad (ESTOP reason 10 to the board, safe state). max_rejected_ratio 1: never.
  LinkQualityParams link_quality;
  // Robot role: which wmr/command samples reach the board (services/gate); its robot_id is
  // this bridge's.
  gate::GateConfig gate = DefaultBridgeGate();
  std::string stats_file;
};

inline constexpr int kBridgeExitOk = app::ToInt(app::ExitCode::kOk);
inline constexpr int kBridgeExitError = app::ToInt(app::ExitCode::kError);
inline constexpr int kBridgeExitBadConfig = app::ToInt(app::ExitCode::kBadInput);
inline constexpr int kBridgeExitPeerMissing = app::ToInt(app::ExitCode::kMissingPeer);

// Runs the bridge on an Asio serial port (options.port at options.baud_rate).
int RunBridge(const BridgeOptions& options, app::StopSignal& stop);
// Runs the bridge on `link` (an AsioSerialLink, or a FakeSerialLink in a test). The scenario's
// control_period_s must be one the board link can run at (CheckLinkPeriod, board_session.hpp):
// the constructor throws std::invalid_argument otherwise.
int RunBridge(const BridgeOptions& options, SerialLink& link, app::StopSignal& stop);

}  // namespace wmr::serial
