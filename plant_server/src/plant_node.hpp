#pragma once
// The wmr-plant process: the simulated plant on DDS. Publishes wmr/sensor and
// wmr/ground_truth every cycle, applies the command that answers each sensor sample, and
// drives the robot to its safe state when the controller goes missing.

#include <cstdint>
#include <string>
#include <vector>

#include "wmr/app/exit_code.hpp"
#include "wmr/app/stop_signal.hpp"
#include "wmr/dds/participant_factory.hpp"
#include "wmr/gate/command_gate.hpp"
#include "wmr/scenario/scenario.hpp"

namespace wmr::plant {

enum class Pacing { kLockstep, kRealTime };

/// One robot of a plant serving several (fleet_mode instances, --robots FILE): its scenario (its
/// overrides applied), its DDS key, its stats file and its command gate.
struct PlantRobotOptions {
  scenario::Scenario scenario;
  std::uint16_t robot_id{1};
  std::string stats_file;  ///< its counters at exit, the keys of a one-robot stats file
  gate::GateConfig gate;
};

struct PlantNodeOptions {
  scenario::Scenario scenario;
  Pacing pacing{Pacing::kLockstep};
  std::uint16_t robot_id{1};
  dds::ParticipantOptions dds;
  int command_timeout_cycles{5};  ///< real time: consecutive late cycles before the safe state
  /// Real time: slots in a row the plant itself slept through (a host stall, SIGSTOP) that are
  /// integrated with the held command; the rest of such a stall is integrated in the safe state
  /// (wheels stopped, torch held), as the robot's wheel boards would stop without fresh commands.
  int stall_hold_cycles{25};
  double startup_timeout_s{10.0};  ///< how long to wait for the controller to appear
  double reply_timeout_s{5.0};     ///< lockstep: how long to wait for one command
  int min_truth_readers{0};        ///< wait for this many wmr/ground_truth readers first
  int min_sensor_readers{1};       ///< and this many wmr/sensor readers (controller, recorder)
  std::string stats_file;          ///< JSON counters written at exit (empty: none)
  /// Which wmr/command samples are applied (services/gate/README.md). robot_id is set from the
  /// option above; writer_switch_cycles follows command_timeout_cycles unless set explicitly.
  gate::GateConfig gate;
  /// Instances: the robots this one participant serves, each an instance (its robot_id) of
  /// wmr/sensor, wmr/ground_truth, wmr/command and wmr/health, with its own simulator, gate,
  /// counters, safe state and stats file. Empty: the one robot above (scenario, robot_id,
  /// stats_file, gate). With robots, stats_file above gets the process's own counters.
  std::vector<PlantRobotOptions> robots;
};

/// The plant's exit codes: the table every process shares (wmr/app/exit_code.hpp).
inline constexpr int kExitOk = app::ToInt(app::ExitCode::kOk);
inline constexpr int kExitError = app::ToInt(app::ExitCode::kError);
inline constexpr int kExitBadConfig = app::ToInt(app::ExitCode::kBadInput);
inline constexpr int kExitPeerMissing = app::ToInt(app::ExitCode::kMissingPeer);
inline constexpr int kExitPeerLost = app::ToInt(app::ExitCode::kPeerLost);

/// Runs the plant until the scenario's duration is done or a stop is requested. Returns the
/// exit code; throws std::runtime_error if DDS set-up fails.
int RunPlantNode(const PlantNodeOptions& options, app::StopSignal& stop);

}  // namespace wmr::plant
