#pragma once
// Do two recordings hold the same messages? Per topic: the message counts, and the payload bytes
// per recorded sequence (the sample's seq). Pure: reads two loaded files, no DDS. Used by
// `wmr-export A.mcap --compare B.mcap`, e.g. to check a replay re-recorded against its source.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "wmr/mcap/reader.h"
#include "wmr/recorder/topic_filter.hpp"

namespace wmr::recorder {

struct TopicComparison {
  std::string topic;
  bool in_a = false;  // a channel of this topic exists in the file
  bool in_b = false;
  std::uint64_t messages_a = 0;
  std::uint64_t messages_b = 0;
  std::uint64_t identical = 0;  // messages with the same sequence and the same bytes in both
  std::uint64_t differing = 0;  // same sequence, different bytes (pairs)
  std::uint64_t only_a = 0;     // messages whose sequence the other file has fewer times
  std::uint64_t only_b = 0;
  std::optional<std::uint32_t> first_divergent_sequence;  // lowest sequence not identical

  bool same() const noexcept {
    return in_a && in_b && differing == 0 && only_a == 0 && only_b == 0;
  }
};

struct RecordingComparison {
  std::vector<TopicComparison> topics;  // every compared topic of either file, by name
  std::vector<std::string> excluded;    // topics of either file the filter left out, by name
  bool same() const noexcept;
};

// Compares every topic the filter accepts. Messages are keyed by (topic, sequence); a sequence
// that occurs several times (several robots, or a writer restart) is compared as a multiset of
// payloads, so neither the order in the file nor log/publish times matter. Only the bytes of the
// payload are compared (the CDR of the sample, encapsulation header included).
RecordingComparison CompareRecordings(const mcap::Recording& a, const mcap::Recording& b,
                                      const TopicFilter& filter);

// Topic names are the file's bytes, except that a byte that is not UTF-8 becomes U+FFFD, so that
// dump() never throws.
nlohmann::json ToJson(const RecordingComparison& c);

}  // namespace wmr::recorder
