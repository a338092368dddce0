#include "wmr/dds/participant_factory.hpp"

#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <stdexcept>

#include <fastrtps/attributes/ParticipantAttributes.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

namespace wmr::dds {
namespace {

using eprosima::fastdds::dds::DomainParticipant;
using eprosima::fastdds::dds::DomainParticipantFactory;
using eprosima::fastdds::dds::DomainParticipantQos;
using eprosima::fastdds::dds::PARTICIPANT_QOS_DEFAULT;
using eprosima::fastdds::dds::StatusMask;
using eprosima::fastrtps::types::ReturnCode_t;
namespace fs = std::filesystem;

void Say(const LogFn& log, const std::string& line) {
  if (log) {
    log(line);
  } else {
    std::cerr << "[wmr::dds] " << line << '\n';
  }
}

// The participant QoS Create() starts from: the profile's, or the file's default profile's.
DomainParticipantQos ProfileQos(const std::string& profile) {
  auto* factory = DomainParticipantFactory::get_instance();
  DomainParticipantQos qos = factory->get_default_participant_qos();
  if (!profile.empty()) factory->get_participant_qos_from_profile(profile, qos);
  return qos;
}

security::Properties SecurityPropertiesOf(const DomainParticipantQos& qos) {
  security::Properties out;
  for (const auto& p : qos.properties().properties()) {
    if (p.name().rfind("dds.sec.", 0) == 0) out.emplace_back(p.name(), p.value());
  }
  return out;
}

}  // namespace

ParticipantFactory::ParticipantFactory(ParticipantOptions options, LogFn log)
    : options_(std::move(options)), log_(std::move(log)) {
  profiles_ = LoadProfiles(options_.profiles_file, log_);
  auto* factory = DomainParticipantFactory::get_instance();
  DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(options_.participant_profile, qos) ==
      ReturnCode_t::RETCODE_OK) {
    profile_in_use_ = options_.participant_profile;
  } else {
    UseDefaultProfile();
  }
  SetUpSecurity();
}

void ParticipantFactory::UseDefaultProfile() {
  auto* factory = DomainParticipantFactory::get_instance();
  // A user's own file without our profile name: its default participant profile, if it has one.
  // Without one, PARTICIPANT_QOS_DEFAULT would be Fast DDS's built-in default (every interface,
  // multicast discovery), which we refuse.
  if (factory->get_default_participant_qos() == PARTICIPANT_QOS_DEFAULT) {
    throw std::runtime_error("wmr::dds: the DDS profiles file '" + profiles_.file.string() +
                             "' has no participant profile '" + options_.participant_profile +
                             "' and no default participant profile (is_default_profile=\"true\")");
  }
  Say(log_, "DDS participant profile '" + options_.participant_profile + "' is not in '" +
                profiles_.file.string() + "': using that file's default participant profile");
}

void ParticipantFactory::SetUpSecurity() {
  const security::Properties in_profile = SecurityPropertiesOf(ProfileQos(profile_in_use_));
  const std::string profile_text =
      "profile '" + (profile_in_use_.empty() ? std::string{"<default>"} : profile_in_use_) +
      "' of '" + profiles_.file.string() + "'";
  security::Properties checked;
  std::string source;
  if (!options_.security_dir.empty()) {
    if (security::EnablesSecurity(in_profile)) {
      throw std::runtime_error(
          "wmr::dds: DDS Security is asked for twice: the " + profile_text +
          " already sets dds.sec.* properties, and a PKI folder is given (" +
          options_.security_dir.string() +
          "); use one: that file alone, or a plain profiles file with the PKI");
    }
    std::error_code ec;
    if (!fs::is_directory(options_.security_dir, ec)) {
      throw std::runtime_error("wmr::dds: DDS Security: the PKI folder '" +
                               options_.security_dir.string() +
                               "' does not exist (make one with scripts/make-pki.sh DIR)");
    }
    if (!options_.security_identity.empty() &&
        !fs::is_directory(options_.security_dir / options_.security_identity, ec)) {
      throw std::runtime_error(
          "wmr::dds: DDS Security: the PKI '" + options_.security_dir.string() +
          "' has no identity '" + options_.security_identity + "' (no folder " +
          (options_.security_dir / options_.security_identity).string() +
          "): issue it with scripts/make-pki.sh " + options_.security_dir.string() +
          " --components " + options_.security_identity +
          ", or join as another identity with "
          "--security-identity");
    }
    try {
      security_added_ =
          security::ParticipantProperties(options_.security_dir, options_.security_identity);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(std::string{"wmr::dds: "} + e.what());
    }
    checked = security_added_;
    source = "identity '" + options_.security_identity + "' of the PKI '" +
             options_.security_dir.string() + "'";
  } else if (security::EnablesSecurity(in_profile)) {
    checked = in_profile;
    source = "the dds.sec.* properties of the " + profile_text;
  } else {
    return;
  }
  const security::CheckResult check = security::CheckProperties(checked);
  if (!check.ok()) {
    throw std::runtime_error("wmr::dds: " + security::DescribeProblems(check) + " [" + source +
                             "]");
  }
  secured_ = true;
  security_subject_ = check.subject;
  Say(log_, "DDS Security on (authentication, access control, encryption): " + source +
                ", certificate " + check.subject + " valid until " + check.not_after);
}

DomainParticipant* ParticipantFactory::Create(
    eprosima::fastdds::dds::DomainParticipantListener* listener) const {
  auto* factory = DomainParticipantFactory::get_instance();
  DomainParticipant* participant = nullptr;
  const StatusMask mask = StatusMask::none();
  if (!security_added_.empty()) {
    // The profile's QoS plus the security properties: still nothing from Fast DDS's built-in
    // defaults (transports, locators and discovery are the profile's).
    DomainParticipantQos qos = ProfileQos(profile_in_use_);
    for (const auto& [name, value] : security_added_) {
      qos.properties().properties().emplace_back(name, value);
    }
    eprosima::fastrtps::ParticipantAttributes attr;
    if (profile_in_use_.empty()) {
      eprosima::fastrtps::xmlparser::XMLProfileManager::getDefaultParticipantAttributes(attr);
    } else {
      eprosima::fastrtps::xmlparser::XMLProfileManager::fillParticipantAttributes(profile_in_use_,
                                                                                  attr);
    }
    participant = factory->create_participant(options_.domain_id.value_or(attr.domainId), qos,
                                              listener, mask);
  } else if (profile_in_use_.empty()) {
    // The user's default participant profile; its domainId unless overridden.
    eprosima::fastrtps::ParticipantAttributes attr;
    eprosima::fastrtps::xmlparser::XMLProfileManager::getDefaultParticipantAttributes(attr);
    participant = factory->create_participant(options_.domain_id.value_or(attr.domainId),
                                              PARTICIPANT_QOS_DEFAULT, listener, mask);
  } else if (options_.domain_id) {
    participant = factory->create_participant_with_profile(*options_.domain_id, profile_in_use_,
                                                           listener, mask);
  } else {
    participant = factory->create_participant_with_profile(profile_in_use_, listener, mask);
  }
  if (participant == nullptr) {
    const std::string what =
        "profile '" + (profile_in_use_.empty() ? std::string{"<default>"} : profile_in_use_) +
        "' of '" + profiles_.file.string() + "'";
    if (secured_) {
      throw std::runtime_error(
          "wmr::dds: could not create a secured DDS participant (" + security_subject_ + ", " +
          what +
          "): Fast DDS's SECURITY error above says which check failed; check that the "
          "certificate, the permissions and the governance come from one PKI "
          "(scripts/make-pki.sh), "
          "that the permissions' validity (UTC) includes now, and that the governance's and the "
          "permissions' domain range holds this domain");
    }
    throw std::runtime_error("wmr::dds: could not create a DDS participant from " + what +
                             " (see Fast DDS's log above)");
  }
  return participant;
}

void ExitProcess(int code) {
  std::fflush(nullptr);
  _exit(code);
}

}  // namespace wmr::dds
