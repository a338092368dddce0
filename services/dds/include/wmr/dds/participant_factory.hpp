#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "wmr/app/exit_code.hpp"
#include "wmr/dds/profiles.hpp"
#include "wmr/msg/topics.hpp"

#include "wmr/security/pki.hpp"

namespace eprosima::fastdds::dds {
class DomainParticipant;
class DomainParticipantListener;
}  // namespace eprosima::fastdds::dds

namespace wmr::dds {

struct ParticipantOptions {
  // Explicit profiles file; empty: FASTRTPS_DEFAULT_PROFILES_FILE, else the shipped loopback.xml.
  std::filesystem::path profiles_file{};
  // The participant profile to use. If the file in force has no profile of this name (a user's
  // own file), its default participant profile (is_default_profile="true") is used instead.
  std::string participant_profile{msg::kParticipantProfile};
  // Overrides the profile's domainId when set.
  std::optional<std::uint32_t> domain_id{};
  // DDS Security (docs/SECURITY.md): a PKI folder made by scripts/make-pki.sh. Set, the
  // participant authenticates as `security_identity` (a component folder of it) with access
  // control and encryption: the properties are added to the participant profile's QoS. Empty:
  // off, unless the profiles file itself sets dds.sec.* properties (make-pki.sh's
  // <identity>/profiles.xml), which are then checked the same way.
  std::filesystem::path security_dir{};
  std::string security_identity{};
};

// Creates DomainParticipants only from XML profiles, never from a DomainParticipantQos built in
// code (which would start from Fast DDS's built-in defaults: UDP on every interface, multicast
// discovery off the machine). Set-up code: everything here may throw.
class ParticipantFactory {
 public:
  // Loads the profiles (LoadProfiles) and checks that a participant profile is available; with
  // security (options or profile), checks the PKI's files (security::CheckProperties) and says
  // which identity is in force. Throws std::runtime_error naming what to fix.
  explicit ParticipantFactory(ParticipantOptions options = {}, LogFn log = {});

  const LoadedProfiles& profiles() const noexcept { return profiles_; }
  // The participant profile that Create() uses; empty when it uses the file's default profile.
  const std::string& participant_profile() const noexcept { return profile_in_use_; }

  // True when the participants are secured (by the options or by the profile's properties).
  bool secured() const noexcept { return secured_; }
  // The identity certificate's subject when secured ("CN=plant,O=wmr-hil"), else empty.
  const std::string& security_subject() const noexcept { return security_subject_; }

  // A new enabled participant (the caller deletes it with
  // DomainParticipantFactory::delete_participant; Node does). `listener` (may be null, must
  // outlive the participant) gets the participant's discovery and authentication callbacks only
  // (StatusMask::none(): the endpoints carry their own listeners). Throws std::runtime_error.
  eprosima::fastdds::dds::DomainParticipant* Create(
      eprosima::fastdds::dds::DomainParticipantListener* listener = nullptr) const;

 private:
  void UseDefaultProfile();
  void SetUpSecurity();

  ParticipantOptions options_;
  LogFn log_;
  LoadedProfiles profiles_;
  std::string profile_in_use_;
  security::Properties security_added_;  // added to the profile's QoS by Create()
  bool secured_ = false;
  std::string security_subject_;
};

// Ends a DDS process once every Node it made is destroyed: flushes stdio and calls _exit(code),
// skipping static destructors. The one that matters is Fast DDS 2.9.1's
// ~DomainParticipantFactory, which sleeps 100 ms unconditionally (DomainParticipantFactory.cpp);
// in a lockstep session each process pays it on the critical path of the session's end.
// Precondition: no participant is left (Node's destructor deletes its own).
[[noreturn]] void ExitProcess(int code);
[[noreturn]] inline void ExitProcess(app::ExitCode code) { ExitProcess(app::ToInt(code)); }

}  // namespace wmr::dds
