#pragma once
// The wmr-plant process: the simulated plant on DDS. Publishes wmr/sensor and
// wmr/ground_truth every cycle, applies the command that answers each sensor sample, and
// drives the robot to its safe state when the controller goes missing.

#include <cstdint>
#include <string>

#include "wmr/app/stop_signal.hpp"
#include "wmr/dds/participant_factory.hpp"
#include "wmr/scenario/scenario.hpp"

namespace wmr::plant {

enum class Pacing { kLockstep, kRealTime };

struct PlantNodeOptions {
  scenario::Scenario scenario;
  Pacing pacing{Pacing::kLockstep};
  std::uint16_t robot_id{1};
  dds::ParticipantOptions dds;
  int command_timeout_cycles{5};   ///< real time: consecutive late cycles before the safe state
  double startup_timeout_s{10.0};  ///< how long to wait for the controller to appear
  double reply_timeout_s{5.0};     ///< lockstep: how long to wait for one command
  int min_truth_readers{0};        ///< wait for this many wmr/ground_truth readers first
  int min_sensor_readers{1};       ///< and this many wmr/sensor readers (controller, recorder)
  std::string stats_file;          ///< JSON counters written at exit (empty: none)
};

/// Exit codes shared by the process shells.
enum ExitCode : int {
  kExitOk = 0,
  kExitError = 1,
  kExitBadConfig = 2,
  kExitPeerMissing = 3,
  kExitPeerLost = 4,
};

/// Runs the plant until the scenario's duration is done or a stop is requested. Returns the
/// exit code; throws std::runtime_error if DDS set-up fails.
int RunPlantNode(const PlantNodeOptions& options, app::StopSignal& stop);

}  // namespace wmr::plant
