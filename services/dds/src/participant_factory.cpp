#include "wmr/dds/participant_factory.hpp"

#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <stdexcept>

#include <fastrtps/attributes/ParticipantAttributes.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

namespace wmr::dds {
namespace {

using eprosima::fastdds::dds::DomainParticipant;
using eprosima::fastdds::dds::DomainParticipantFactory;
using eprosima::fastdds::dds::DomainParticipantQos;
using eprosima::fastdds::dds::PARTICIPANT_QOS_DEFAULT;
using eprosima::fastdds::dds::StatusMask;
using eprosima::fastrtps::types::ReturnCode_t;

}  // namespace

ParticipantFactory::ParticipantFactory(ParticipantOptions options, LogFn log)
    : options_(std::move(options)), log_(std::move(log)) {
  profiles_ = LoadProfiles(options_.profiles_file, log_);
  auto* factory = DomainParticipantFactory::get_instance();
  DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(options_.participant_profile, qos) ==
      ReturnCode_t::RETCODE_OK) {
    profile_in_use_ = options_.participant_profile;
    return;
  }
  // A user's own file without our profile name: its default participant profile, if it has one.
  // Without one, PARTICIPANT_QOS_DEFAULT would be Fast DDS's built-in default (every interface,
  // multicast discovery), which we refuse.
  if (factory->get_default_participant_qos() == PARTICIPANT_QOS_DEFAULT) {
    throw std::runtime_error("wmr::dds: the DDS profiles file '" + profiles_.file.string() +
                             "' has no participant profile '" + options_.participant_profile +
                             "' and no default participant profile (is_default_profile=\"true\")");
  }
  const std::string line = "DDS participant profile '" + options_.participant_profile +
                           "' is not in '" + profiles_.file.string() +
                           "': using that file's default participant profile";
  if (log_) {
    log_(line);
  } else {
    std::cerr << "[wmr::dds] " << line << '\n';
  }
}

DomainParticipant* ParticipantFactory::Create() const {
  auto* factory = DomainParticipantFactory::get_instance();
  DomainParticipant* participant = nullptr;
  // No participant listener (StatusMask::none()): the endpoints carry their own listeners.
  if (profile_in_use_.empty()) {
    // The user's default participant profile; its domainId unless overridden.
    eprosima::fastrtps::ParticipantAttributes attr;
    eprosima::fastrtps::xmlparser::XMLProfileManager::getDefaultParticipantAttributes(attr);
    participant = factory->create_participant(options_.domain_id.value_or(attr.domainId),
                                              PARTICIPANT_QOS_DEFAULT, nullptr, StatusMask::none());
  } else if (options_.domain_id) {
    participant = factory->create_participant_with_profile(*options_.domain_id, profile_in_use_,
                                                           nullptr, StatusMask::none());
  } else {
    participant =
        factory->create_participant_with_profile(profile_in_use_, nullptr, StatusMask::none());
  }
  if (participant == nullptr) {
    throw std::runtime_error(
        "wmr::dds: could not create a DDS participant from profile '" +
        (profile_in_use_.empty() ? std::string{"<default>"} : profile_in_use_) + "' of '" +
        profiles_.file.string() + "' (see Fast DDS's log above)");
  }
  return participant;
}

void ExitProcess(int code) {
  std::fflush(nullptr);
  _exit(code);
}

}  // namespace wmr::dds
