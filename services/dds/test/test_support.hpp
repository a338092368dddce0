#pragma once

// Helpers of the DDS integration tests.

#include <fastrtps/attributes/LibrarySettingsAttributes.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>

namespace wmr::dds::testing {

// Two participants of one process would otherwise exchange data through Fast DDS's intraprocess
// shortcut, bypassing the transport; the tests want the real path that separate processes take
// (CDR on the wire, UDP on 127.0.0.1 or SHM). Call before creating any participant.
inline void UseTransportEvenInProcess() {
  eprosima::fastrtps::LibrarySettingsAttributes settings;
  settings.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(settings);
}

}  // namespace wmr::dds::testing
