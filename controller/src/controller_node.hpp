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
};

/// Runs until a stop is requested. Returns the exit code (0, or 3 if the state readers never
/// appeared); throws std::runtime_error if DDS set-up fails.
int RunControllerNode(const ControllerNodeOptions& options, app::StopSignal& stop);

}  // namespace wmr::control
