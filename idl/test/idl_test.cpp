// The generated types: CDR round trip (bit-exact) and keys, without any participant.

#include <gtest/gtest.h>

#include <fastdds/rtps/common/InstanceHandle.h>
#include <fastdds/rtps/common/SerializedPayload.h>

#include "samples.hpp"
#include "wmr/msg/topics.hpp"
#include "wmr/msg/wmrPubSubTypes.h"

namespace wmr::msg {
namespace {

using eprosima::fastrtps::rtps::InstanceHandle_t;
using eprosima::fastrtps::rtps::SerializedPayload_t;

template <class PubSub, class T>
T RoundTrip(const T& in) {
  PubSub type;
  SerializedPayload_t payload(type.getSerializedSizeProvider(const_cast<T*>(&in))());
  EXPECT_TRUE(type.serialize(const_cast<T*>(&in), &payload));
  EXPECT_LE(payload.length, type.m_typeSize);  // bounded types: fits the maximum size
  T out;
  EXPECT_TRUE(type.deserialize(&payload, &out));
  return out;
}

template <class PubSub, class T>
InstanceHandle_t Key(const T& sample) {
  PubSub type;
  InstanceHandle_t handle;
  EXPECT_TRUE(type.getKey(const_cast<T*>(&sample), &handle, false));
  return handle;
}

TEST(IdlTest, EveryTypeRoundTripsBitExactly) {
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    const auto robot = static_cast<std::uint16_t>(seed);
    testing::ExpectBitEqual(
        RoundTrip<SensorSamplePubSubType>(testing::MakeSensorSample(robot, seed)),
        testing::MakeSensorSample(robot, seed));
    testing::ExpectBitEqual(RoundTrip<CommandPubSubType>(testing::MakeCommand(robot, seed)),
                            testing::MakeCommand(robot, seed));
    testing::ExpectBitEqual(RoundTrip<GroundTruthPubSubType>(testing::MakeGroundTruth(robot, seed)),
                            testing::MakeGroundTruth(robot, seed));
    testing::ExpectBitEqual(
        RoundTrip<ControllerStatePubSubType>(testing::MakeControllerState(robot, seed)),
        testing::MakeControllerState(robot, seed));
    testing::ExpectBitEqual(RoundTrip<HealthPubSubType>(testing::MakeHealth(robot, "plant", seed)),
                            testing::MakeHealth(robot, "plant", seed));
  }
}

TEST(IdlTest, EveryTypeIsKeyed) {
  EXPECT_TRUE(SensorSamplePubSubType().m_isGetKeyDefined);
  EXPECT_TRUE(CommandPubSubType().m_isGetKeyDefined);
  EXPECT_TRUE(GroundTruthPubSubType().m_isGetKeyDefined);
  EXPECT_TRUE(ControllerStatePubSubType().m_isGetKeyDefined);
  EXPECT_TRUE(HealthPubSubType().m_isGetKeyDefined);
}

TEST(IdlTest, KeyIsTheRobotIdAlone) {
  // Same robot, different contents: one instance. Another robot: another instance.
  EXPECT_EQ(Key<SensorSamplePubSubType>(testing::MakeSensorSample(1, 1)),
            Key<SensorSamplePubSubType>(testing::MakeSensorSample(1, 2)));
  EXPECT_NE(Key<SensorSamplePubSubType>(testing::MakeSensorSample(1, 1)),
            Key<SensorSamplePubSubType>(testing::MakeSensorSample(2, 1)));
  EXPECT_EQ(Key<CommandPubSubType>(testing::MakeCommand(7, 1)),
            Key<CommandPubSubType>(testing::MakeCommand(7, 9)));
  EXPECT_NE(Key<CommandPubSubType>(testing::MakeCommand(7, 1)),
            Key<CommandPubSubType>(testing::MakeCommand(8, 1)));
  EXPECT_EQ(Key<GroundTruthPubSubType>(testing::MakeGroundTruth(3, 1)),
            Key<GroundTruthPubSubType>(testing::MakeGroundTruth(3, 2)));
  EXPECT_NE(Key<ControllerStatePubSubType>(testing::MakeControllerState(3, 1)),
            Key<ControllerStatePubSubType>(testing::MakeControllerState(4, 1)));
}

TEST(IdlTest, HealthIsKeyedByRobotAndProcess) {
  const auto plant = Key<HealthPubSubType>(testing::MakeHealth(1, "plant_server", 1));
  EXPECT_EQ(plant, Key<HealthPubSubType>(testing::MakeHealth(1, "plant_server", 2)));
  EXPECT_NE(plant, Key<HealthPubSubType>(testing::MakeHealth(1, "controller", 1)));
  EXPECT_NE(plant, Key<HealthPubSubType>(testing::MakeHealth(2, "plant_server", 1)));
}

TEST(IdlTest, TopicNames) {
  EXPECT_EQ(kSensorTopic, "wmr/sensor");
  EXPECT_EQ(kCommandTopic, "wmr/command");
  EXPECT_EQ(kGroundTruthTopic, "wmr/ground_truth");
  EXPECT_EQ(kControllerStateTopic, "wmr/controller_state");
  EXPECT_EQ(kHealthTopic, "wmr/health");
}

}  // namespace
}  // namespace wmr::msg
