#include "wmr/dds/participant_limit.hpp"

#include <algorithm>

#include <fastdds/rtps/transport/TransportInterface.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

namespace wmr::dds {

std::optional<std::uint32_t> ParticipantLimit(const ParticipantFactory& factory) {
  // The QoS Create() starts from: the profile's, or the file's default profile's.
  auto* dpf = eprosima::fastdds::dds::DomainParticipantFactory::get_instance();
  eprosima::fastdds::dds::DomainParticipantQos qos = dpf->get_default_participant_qos();
  if (!factory.participant_profile().empty()) {
    dpf->get_participant_qos_from_profile(factory.participant_profile(), qos);
  }
  const auto& builtin = qos.wire_protocol().builtin;
  if (builtin.discovery_config.discoveryProtocol !=
      eprosima::fastrtps::rtps::DiscoveryProtocol_t::SIMPLE) {
    return std::nullopt;
  }
  // Multicast discovery (given, or Fast DDS's default when no metatraffic locator is) reaches
  // every participant whatever its id.
  if (!builtin.metatrafficMulticastLocatorList.empty() ||
      builtin.metatrafficUnicastLocatorList.empty()) {
    return std::nullopt;
  }
  bool expanded = false;  // an initial peer without a port: expanded to participant ids
  for (const auto& peer : builtin.initialPeersList) expanded = expanded || peer.port == 0;
  if (!expanded) return std::nullopt;
  std::optional<std::uint32_t> limit;
  const auto lower = [&limit](std::uint32_t range) {
    limit = std::min(limit.value_or(range), range);
  };
  for (const auto& t : qos.transport().user_transports) {
    if (t) lower(t->max_initial_peers_range());
  }
  if (qos.transport().use_builtin_transports) {
    lower(eprosima::fastdds::rtps::s_maximumInitialPeersRange);
  }
  return limit;
}

}  // namespace wmr::dds
