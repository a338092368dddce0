#pragma once

// How many participants of one domain one host can hold with the profile a factory uses.

#include <cstdint>
#include <optional>

#include "wmr/dds/participant_factory.hpp"

namespace wmr::dds {

// With SIMPLE discovery by unicast to initial peers and no multicast (the shipped loopback
// profile): the most participants of one domain one host can hold, the UDPv4 transport's
// maxInitialPeersRange. Fast DDS expands a port-less initial peer to the ports of participant
// ids 0..range-1, so two participants whose ids are past it never discover each other (and
// nothing says so). Empty when the profile discovers otherwise (a Discovery Server client or
// server, multicast or shared-memory discovery): no such limit. Set-up code.
std::optional<std::uint32_t> ParticipantLimit(const ParticipantFactory& factory);

}  // namespace wmr::dds
