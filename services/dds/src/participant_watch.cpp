#include "wmr/dds/participant_watch.hpp"

#include <sstream>

#include "wmr/app/log.hpp"

namespace wmr::dds {
namespace {

using eprosima::fastrtps::rtps::GUID_t;
using eprosima::fastrtps::rtps::ParticipantAuthenticationInfo;
using eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;

std::string Text(const GUID_t& guid) {
  std::ostringstream s;
  s << guid.guidPrefix;
  return s.str();
}

}  // namespace

void ParticipantWatch::on_participant_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                                ParticipantDiscoveryInfo&& info) {
  if (info.status != ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) return;
  const std::string name = info.info.m_participantName.to_string();
  {
    std::lock_guard lock(mutex_);
    if (!discovered_.emplace(info.info.m_guid, name).second) return;
  }
  WMR_LOG_DEBUG("DDS participant discovered: %s ('%s')%s", Text(info.info.m_guid).c_str(),
                name.c_str(), secured_ ? "; authenticating" : "");
}

void ParticipantWatch::onParticipantAuthentication(eprosima::fastdds::dds::DomainParticipant*,
                                                   ParticipantAuthenticationInfo&& info) {
  const std::string guid = Text(info.guid);
  if (info.status == ParticipantAuthenticationInfo::AUTHORIZED_PARTICIPANT) {
    {
      std::lock_guard lock(mutex_);
      authorized_.insert(info.guid);
    }
    WMR_LOG_DEBUG("DDS participant authenticated: %s", guid.c_str());
    return;
  }
  {
    std::lock_guard lock(mutex_);
    ++refused_;
  }
  WMR_LOG_WARN(
      "DDS Security: participant %s refused: its authentication failed (no certificate, or "
      "one this session's identity CA did not issue)",
      guid.c_str());
}

ParticipantCounts ParticipantWatch::counts() const {
  std::lock_guard lock(mutex_);
  ParticipantCounts c;
  c.secured = secured_;
  c.discovered = discovered_.size();
  c.authorized = authorized_.size();
  c.refused = refused_;
  if (secured_) {
    for (const auto& [guid, name] : discovered_) {
      if (authorized_.count(guid) == 0) c.unauthenticated_guids.push_back(Text(guid));
    }
    c.unauthenticated = c.unauthenticated_guids.size();
  }
  return c;
}

}  // namespace wmr::dds
