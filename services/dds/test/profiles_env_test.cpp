// Which profiles file is in force: a missing explicit file, and FASTRTPS_DEFAULT_PROFILES_FILE
// naming a user's own file. Its own binary: the environment variable is read once per process.

#include <stdlib.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include "test_support.hpp"
#include "wmr/dds/node.hpp"

namespace wmr::dds {
namespace {

namespace fs = std::filesystem;

TEST(ProfilesTest, MissingExplicitFileThrowsWithItsPath) {
  try {
    LoadProfiles("/nonexistent/wmr_profiles.xml");
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/wmr_profiles.xml"), std::string::npos);
  }
}

TEST(ProfilesTest, ShippedFilesAreFound) {
  EXPECT_TRUE(fs::is_regular_file(FindShippedProfilesFile("loopback.xml")));
  EXPECT_TRUE(fs::is_regular_file(FindShippedProfilesFile("shm.xml")));
  EXPECT_THROW(FindShippedProfilesFile("no_such_file.xml"), std::runtime_error);
}

// A user's file with its own names: no "wmr_participant", a default participant profile.
constexpr const char* kUserProfiles = R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>user_udp_lo</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="user_participant" is_default_profile="true">
      <domainId>7</domainId>
      <rtps>
        <name>user_named_participant</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports><transport_id>user_udp_lo</transport_id></userTransports>
        <builtin>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
)";

TEST(ProfilesTest, EnvironmentFileIsRespected) {
  const fs::path dir = fs::temp_directory_path() / ("wmr_dds_env_test_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / "user_profiles.xml";
  std::ofstream(file) << kUserProfiles;
  ASSERT_EQ(setenv(kProfilesEnvVar, file.c_str(), 1), 0);

  std::string log;
  ParticipantFactory factory({}, [&](std::string_view line) { (log += line) += '\n'; });
  EXPECT_EQ(factory.profiles().source, ProfileSource::kEnvironment);
  EXPECT_EQ(factory.profiles().file, fs::canonical(file));
  EXPECT_NE(log.find(file.string()), std::string::npos) << log;  // says which file is in force
  // No "wmr_participant" in the user's file: its default participant profile is used.
  EXPECT_TRUE(factory.participant_profile().empty());
  {
    Node node(factory);
    EXPECT_EQ(node.participant().get_qos().name().to_string(), "user_named_participant");
    EXPECT_EQ(node.participant().get_domain_id(), 7U);
    // Our endpoint profiles are not in the user's file: a clear error, not a default QoS.
    EXPECT_THROW(node.CreateWriter<msg::SensorSample>(), std::runtime_error);
  }
  // A second, different file cannot join Fast DDS's one profile store.
  EXPECT_THROW(LoadProfiles(FindShippedProfilesFile("loopback.xml")), std::runtime_error);
  unsetenv(kProfilesEnvVar);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace wmr::dds
