#pragma once
// The identity of the DDS writer of a received sample, and of writers that went away, for the
// command gate (services/gate).

#include <algorithm>
#include <mutex>
#include <vector>

#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "wmr/codec/codec.hpp"
#include "wmr/dds/endpoint_status.hpp"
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

// A received wmr/command as the gate judges it: its writer, robot, the sample it answers and
// its values (mode_known false: a mode this build does not know).
inline gate::Offered OfferedOf(const msg::Command& c,
                               const eprosima::fastdds::dds::SampleInfo& info) {
  gate::Offered o;
  o.writer = WriterIdOf(info);
  o.robot_id = c.robot_id();
  o.seq = c.seq();
  o.command = codec::ToCommand(c, &o.mode_known);
  return o;
}

// Writers of a topic whose liveliness changed one way, handed from Fast DDS's listener thread to
// the loop: Watch() is the reader's EndpointCallback (or is called from it), Take() runs on the
// loop's thread. Bounded: at most kMax writers wait between two Take().
//   kGone: writers that went away (their liveliness lost, or unmatched), for the command gate;
//   kRecovered: writers whose liveliness came back, for the plant's per-robot aliveness.
class WriterEvents {
 public:
  static constexpr std::size_t kMax = 64;
  enum class Kind { kGone, kRecovered };

  explicit WriterEvents(Kind kind) : kind_(kind) {}

  void Watch(const EndpointEvent& e) {
    if (!e.has_remote || !Selected(e)) return;
    gate::WriterId id;
    id.bytes = e.remote;
    std::lock_guard<std::mutex> lock(mutex_);
    if (pending_.size() < kMax) pending_.push_back(id);
  }

  // The writers seen since the last call (in `out`, cleared first).
  void Take(std::vector<gate::WriterId>& out) {
    out.clear();
    std::lock_guard<std::mutex> lock(mutex_);
    out.swap(pending_);
  }

 private:
  bool Selected(const EndpointEvent& e) const {
    const bool liveliness = e.kind == EndpointEventKind::kLivelinessChanged;
    if (kind_ == Kind::kRecovered) return liveliness && e.change < 0;
    return (liveliness && e.change > 0) || (e.kind == EndpointEventKind::kMatched && e.change < 0);
  }

  const Kind kind_;
  std::mutex mutex_;
  std::vector<gate::WriterId> pending_;
};

class GoneWriters : public WriterEvents {
 public:
  GoneWriters() : WriterEvents(Kind::kGone) {}
};

class RecoveredWriters : public WriterEvents {
 public:
  RecoveredWriters() : WriterEvents(Kind::kRecovered) {}
};

}  // namespace wmr::dds
