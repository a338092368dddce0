#pragma once

// Helpers of the DDS integration tests.

#include <unistd.h>

#include <cstdint>

#include <fastrtps/attributes/LibrarySettingsAttributes.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include "wmr/dds/participant_factory.hpp"

namespace wmr::dds::testing {

// Two participants of one process would otherwise exchange data through Fast DDS's intraprocess
// shortcut, bypassing the transport; the tests want the real path that separate processes take
// (CDR on the wire, UDP on 127.0.0.1 or SHM). Call before creating any participant.
inline void UseTransportEvenInProcess() {
  eprosima::fastrtps::LibrarySettingsAttributes settings;
  settings.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(settings);
}

// A domain of this test process's own (1..200 from its pid), so that tests running in parallel
// (ctest -j, or another engineer's run on the same host) do not discover each other's
// participants and read each other's samples. Two processes collide with probability ~1/200.
inline std::uint32_t TestDomainId() { return 1U + static_cast<std::uint32_t>(getpid()) % 200U; }

inline ParticipantOptions IsolatedOptions(ParticipantOptions options = {}) {
  options.domain_id = TestDomainId();
  return options;
}

}  // namespace wmr::dds::testing
