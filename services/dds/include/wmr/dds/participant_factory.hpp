#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "wmr/app/exit_code.hpp"
#include "wmr/dds/profiles.hpp"
#include "wmr/msg/topics.hpp"

namespace eprosima::fastdds::dds {
class DomainParticipant;
}

namespace wmr::dds {

struct ParticipantOptions {
  // Explicit profiles file; empty: FASTRTPS_DEFAULT_PROFILES_FILE, else the shipped loopback.xml.
  std::filesystem::path profiles_file{};
  // The participant profile to use. If the file in force has no profile of this name (a user's
  // own file), its default participant profile (is_default_profile="true") is used instead.
  std::string participant_profile{msg::kParticipantProfile};
  // Overrides the profile's domainId when set.
  std::optional<std::uint32_t> domain_id{};
};

// Creates DomainParticipants only from XML profiles, never from a DomainParticipantQos built in
// code (which would start from Fast DDS's built-in defaults: UDP on every interface, multicast
// discovery off the machine). Set-up code: everything here may throw.
class ParticipantFactory {
 public:
  // Loads the profiles (LoadProfiles) and checks that a participant profile is available.
  // Throws std::runtime_error.
  explicit ParticipantFactory(ParticipantOptions options = {}, LogFn log = {});

  const LoadedProfiles& profiles() const noexcept { return profiles_; }
  // The participant profile that Create() uses; empty when it uses the file's default profile.
  const std::string& participant_profile() const noexcept { return profile_in_use_; }

  // A new enabled participant (the caller deletes it with
  // DomainParticipantFactory::delete_participant; Node does). Throws std::runtime_error.
  eprosima::fastdds::dds::DomainParticipant* Create() const;

 private:
  ParticipantOptions options_;
  LogFn log_;
  LoadedProfiles profiles_;
  std::string profile_in_use_;
};

// Ends a DDS process once every Node it made is destroyed: flushes stdio and calls _exit(code),
// skipping static destructors. The one that matters is Fast DDS 2.9.1's
// ~DomainParticipantFactory, which sleeps 100 ms unconditionally (DomainParticipantFactory.cpp);
// in a lockstep session each process pays it on the critical path of the session's end.
// Precondition: no participant is left (Node's destructor deletes its own).
[[noreturn]] void ExitProcess(int code);
[[noreturn]] inline void ExitProcess(app::ExitCode code) { ExitProcess(app::ToInt(code)); }

}  // namespace wmr::dds
