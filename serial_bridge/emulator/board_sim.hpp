// wmr-board-sim: the robot's main board (and, in the robot role, the robot behind it) on a
// pseudo-terminal, speaking the board link protocol. The board's message handling and its
// control law are the plain-C firmware core (board/wmr_board.h); this shell adds the pty, the
// board clock (the scenario's control period, on services/loop's cycle skeleton), the simulated
// robot (plant core) and the statistics.
#pragma once

#include <cstdint>
#include <string>

#include "wmr/app/exit_code.hpp"
#include "wmr/app/stop_signal.hpp"
#include "wmr/dds/participant_factory.hpp"
#include "wmr/scenario/scenario.hpp"

namespace wmr::serial {

enum class BoardRole { kRobot, kController };

struct BoardSimOptions {
  BoardRole role = BoardRole::kRobot;
  std::string pty_link;
  scenario::Scenario scenario;
  int timeout_cycles = 5;   // no valid SETPOINT / SIM_SENSOR for this long: safe state
  double settle_s = 5.0;    // errors are scored from this time on
  double duration_s = 0.0;  // stop this long after the handshake (0: run until a signal)
  std::string stats_file;
  // Robot role, for scoring only: publish the emulated robot's true state on wmr/ground_truth
  // (what wmr-plant publishes; a real robot has none). The controller never sees it.
  bool publish_truth = false;
  std::uint16_t robot_id = 1;
  dds::ParticipantOptions dds;
  int min_truth_readers = 0;        // wait for this many wmr/ground_truth readers before the pty
  double startup_timeout_s = 10.0;  // how long to wait for them
  // Controller role, for experiments: hold each BOARD_SETPOINT this long after its SIM_SENSOR
  // arrived before writing it (0: at once), e.g. the real board's wire and work time (5.15 ms at
  // 250 000 baud, firmware/BENCHMARK.md), which a pty does not have.
  std::int64_t answer_delay_ns = 0;
  // Controller role: answer PARAM_SET (live parameters, announced in HELLO_ACK). false: a board
  // without them (like the PIC firmware), which ignores PARAM_SET.
  bool live_params = true;
};

// The truth readers never appeared.
inline constexpr int kBoardSimExitPeerMissing = app::ToInt(app::ExitCode::kMissingPeer);

int RunBoardSim(const BoardSimOptions& options, app::StopSignal& stop);

}  // namespace wmr::serial
