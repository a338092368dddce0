#pragma once
// Swap mode's verdict: the commands a live controller sent for the recorded sensor samples
// against the commands recorded with them, field by field. Pure (no DDS).

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "wmr/msg/wmr.h"

namespace wmr::recorder {

struct FieldDifference {
  std::string field;
  double max_abs = 0.0;         // largest |live - recorded|
  double rms = 0.0;             // over the samples both sides have
  std::uint64_t differing = 0;  // samples where the field is not bit-identical
  std::optional<std::uint64_t> first_divergent_seq;
};

struct CommandComparison {
  std::uint64_t compared = 0;           // seqs with a recorded and a live command
  std::uint64_t missing_live = 0;       // recorded seqs the live controller did not answer
  std::uint64_t missing_recorded = 0;   // live answers with no recorded command of that seq
  std::vector<FieldDifference> fields;  // the compared fields (robot_id, seq, stamp_ns excluded)
  std::optional<std::uint64_t> first_divergent_seq;  // lowest seq with any difference or gap
  bool identical() const noexcept { return !first_divergent_seq.has_value(); }
};

// Compares by seq. Fields: mode, tau_rw_nm, tau_lw_nm, w_rw_sp_rad_s, w_lw_sp_rad_s, ldot_m_s,
// flags; "identical" means bit-identical values (NaN equals NaN with the same bits).
CommandComparison CompareCommands(const std::map<std::uint64_t, msg::Command>& recorded,
                                  const std::map<std::uint64_t, msg::Command>& live);

nlohmann::json ToJson(const CommandComparison& c);

}  // namespace wmr::recorder
