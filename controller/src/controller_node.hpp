#pragma once
// The wmr-controller process: answers every wmr/sensor sample with wmr/command (and
// wmr/controller_state) with the controller of the scenario, on its own thread (the DDS listener
// only wakes it).

#include <cstdint>
#include <string>
#include <vector>

#include "wmr/app/stop_signal.hpp"
#include "wmr/control/parameter_change.hpp"
#include "wmr/dds/participant_factory.hpp"
#include "wmr/dds/topic_traits.hpp"
#include "wmr/scenario/scenario.hpp"

namespace wmr::control {

/// One robot of a controller serving several (fleet_mode instances, --robots FILE): its
/// scenario (overrides applied), its DDS key, its stats file and its scheduled changes.
struct ControllerRobotOptions {
  scenario::Scenario scenario;
  std::uint16_t robot_id{1};
  std::string stats_file;
  std::vector<control::ParameterChange> scheduled_changes;
  /// Instances: the robots this one participant serves, each with its own controller,
  /// parameters, memory, health instance and stats file; samples are dispatched by robot_id,
  /// parameter requests by robot_id and process name. Empty: the one robot above. With robots,
  /// stats_file above gets the process's own counters.
  std::vector<ControllerRobotOptions> robots;
};

struct ControllerNodeOptions {
  scenario::Scenario scenario;
  dds::QosVariant qos{dds::QosVariant::kLockstep};
  std::uint16_t robot_id{1};
  dds::ParticipantOptions dds;
  int min_state_readers{0};  ///< wait for this many wmr/controller_state readers first
  double startup_timeout_s{10.0};
  std::string stats_file;
  /// --change: applied before the update of their seq (validated already; a bad one throws).
  std::vector<control::ParameterChange> scheduled_changes;
  /// Instances: the robots this one participant serves, each with its own controller,
  /// parameters, memory, health instance and stats file; samples are dispatched by robot_id,
  /// parameter requests by robot_id and process name. Empty: the one robot above. With robots,
  /// stats_file above gets the process's own counters.
  std::vector<ControllerRobotOptions> robots;
};

/// Runs until a stop is requested. Returns the exit code (0, or 3 if the state readers never
/// appeared); throws std::runtime_error if DDS set-up fails.
int RunControllerNode(const ControllerNodeOptions& options, app::StopSignal& stop);

}  // namespace wmr::control
