#pragma once
// The receive-error counters both ends of the link keep (the host's DecoderCounters and the
// board's wmr_link_counters have the same fields by PROTOCOL.md §4), as the stats files write
// them: one spelling of the field names for wmr-serial-bridge and wmr-board-sim.

#include <nlohmann/json.hpp>

namespace wmr::serial {

template <class Counters>
nlohmann::json ReceiveErrorsJson(const Counters& c) {
  return {{"crc_errors", c.crc_errors},         {"length_errors", c.length_errors},
          {"version_errors", c.version_errors}, {"unknown_id_errors", c.unknown_id_errors},
          {"cobs_errors", c.cobs_errors},       {"overlong_errors", c.overlong_errors},
          {"range_errors", c.range_errors}};
}

}  // namespace wmr::serial
