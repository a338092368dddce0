#pragma once

// Maps each message type to its TopicDataType, topic name and the stem of its XML profile names
// (wmr_<stem>[_lockstep]_{writer,reader} in config/dds/*.xml).

#include <string>
#include <string_view>

#include "wmr/msg/topics.hpp"
#include "wmr/msg/wmrPubSubTypes.h"

namespace wmr::dds {

// kDefault: the free-running (wall-clock paced) profiles. kLockstep: the profiles for lockstep
// runs, where the plant waits for the controller's answer, so a lost sample would stall the loop:
// RELIABLE and no wall-clock deadline. Health has one variant only.
enum class QosVariant { kDefault, kLockstep };
enum class EndpointRole { kWriter, kReader };

template <class T>
struct TopicTraits;

template <>
struct TopicTraits<msg::SensorSample> {
  using PubSubType = msg::SensorSamplePubSubType;
  static constexpr std::string_view kTopic = msg::kSensorTopic;
  static constexpr std::string_view kProfileStem = "wmr_sensor";
  static constexpr bool kHasLockstepVariant = true;
};
template <>
struct TopicTraits<msg::Command> {
  using PubSubType = msg::CommandPubSubType;
  static constexpr std::string_view kTopic = msg::kCommandTopic;
  static constexpr std::string_view kProfileStem = "wmr_command";
  static constexpr bool kHasLockstepVariant = true;
};
template <>
struct TopicTraits<msg::GroundTruth> {
  using PubSubType = msg::GroundTruthPubSubType;
  static constexpr std::string_view kTopic = msg::kGroundTruthTopic;
  static constexpr std::string_view kProfileStem = "wmr_ground_truth";
  static constexpr bool kHasLockstepVariant = true;
};
template <>
struct TopicTraits<msg::ControllerState> {
  using PubSubType = msg::ControllerStatePubSubType;
  static constexpr std::string_view kTopic = msg::kControllerStateTopic;
  static constexpr std::string_view kProfileStem = "wmr_controller_state";
  static constexpr bool kHasLockstepVariant = true;
};
template <>
struct TopicTraits<msg::Health> {
  using PubSubType = msg::HealthPubSubType;
  static constexpr std::string_view kTopic = msg::kHealthTopic;
  static constexpr std::string_view kProfileStem = "wmr_health";
  static constexpr bool kHasLockstepVariant = false;
};
template <>
struct TopicTraits<msg::RecorderRequest> {
  using PubSubType = msg::RecorderRequestPubSubType;
  static constexpr std::string_view kTopic = msg::kRecorderRequestTopic;
  static constexpr std::string_view kProfileStem = "wmr_recorder_request";
  static constexpr bool kHasLockstepVariant = false;
};
template <>
struct TopicTraits<msg::RecorderStatus> {
  using PubSubType = msg::RecorderStatusPubSubType;
  static constexpr std::string_view kTopic = msg::kRecorderStatusTopic;
  static constexpr std::string_view kProfileStem = "wmr_recorder_status";
  static constexpr bool kHasLockstepVariant = false;
};

template <>
struct TopicTraits<msg::ParameterRequest> {
  using PubSubType = msg::ParameterRequestPubSubType;
  static constexpr std::string_view kTopic = msg::kParameterRequestTopic;
  static constexpr std::string_view kProfileStem = "wmr_parameter_request";
  static constexpr bool kHasLockstepVariant = false;
};
template <>
struct TopicTraits<msg::ParameterAnswer> {
  using PubSubType = msg::ParameterAnswerPubSubType;
  static constexpr std::string_view kTopic = msg::kParameterAnswerTopic;
  static constexpr std::string_view kProfileStem = "wmr_parameter_answer";
  static constexpr bool kHasLockstepVariant = false;
};

// "wmr_sensor_lockstep_writer" and the like.
template <class T>
std::string ProfileName(EndpointRole role, QosVariant variant = QosVariant::kDefault) {
  std::string name{TopicTraits<T>::kProfileStem};
  if (variant == QosVariant::kLockstep && TopicTraits<T>::kHasLockstepVariant) {
    name += "_lockstep";
  }
  name += role == EndpointRole::kWriter ? "_writer" : "_reader";
  return name;
}

}  // namespace wmr::dds
