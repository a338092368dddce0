#pragma once
// The identity of the DDS writer of a received sample, for the command gate (services/gate).

#include <algorithm>

#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "wmr/gate/command_gate.hpp"

namespace wmr::dds {

// The writer's GUID (prefix, entity id) from the sample's identity.
inline gate::WriterId WriterIdOf(const eprosima::fastdds::dds::SampleInfo& info) {
  const eprosima::fastrtps::rtps::GUID_t& guid = info.sample_identity.writer_guid();
  gate::WriterId id;
  std::copy(std::begin(guid.guidPrefix.value), std::end(guid.guidPrefix.value), id.bytes.begin());
  std::copy(std::begin(guid.entityId.value), std::end(guid.entityId.value), id.bytes.begin() + 12);
  return id;
}

}  // namespace wmr::dds
