#pragma once

// Topic names and the names of their QoS profiles in config/dds/*.xml. idl/README.md has the
// table of topics (type, QoS, writer, readers); keep the three in step.

#include <string_view>

namespace wmr::msg {

inline constexpr std::string_view kSensorTopic = "wmr/sensor";
inline constexpr std::string_view kCommandTopic = "wmr/command";
inline constexpr std::string_view kGroundTruthTopic = "wmr/ground_truth";
inline constexpr std::string_view kControllerStateTopic = "wmr/controller_state";
inline constexpr std::string_view kHealthTopic = "wmr/health";
inline constexpr std::string_view kRecorderRequestTopic = "wmr/recorder/request";
inline constexpr std::string_view kRecorderStatusTopic = "wmr/recorder/status";
inline constexpr std::string_view kParameterRequestTopic = "wmr/parameter_request";
inline constexpr std::string_view kParameterAnswerTopic = "wmr/parameter_answer";

// The participant profile every wmr-hil process uses.
inline constexpr std::string_view kParticipantProfile = "wmr_participant";

}  // namespace wmr::msg
