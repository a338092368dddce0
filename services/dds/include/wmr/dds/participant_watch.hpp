#pragma once

// What a process saw of the other participants of its domain: discovered, authenticated,
// refused. Node installs one as its participant's listener (discovery and authentication
// callbacks only). With DDS Security on, a participant that was discovered but never authorized
// could not join. Fast DDS 2.9.1 reports some of them as UNAUTHORIZED (counted in `refused`, and
// logged): one without a certificate is refused at once. Others fail on their own side of the
// handshake and simply never complete it here: a certificate of another CA (it cannot verify
// ours), permissions signed by another permissions CA. Seen in it_security_intruders;
// docs/SECURITY.md.

#include <cstdint>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include <fastdds/rtps/common/Guid.h>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>

namespace wmr::dds {

struct ParticipantCounts {
  bool secured = false;
  std::uint64_t discovered = 0;  // distinct remote participants discovered
  std::uint64_t authorized = 0;  // distinct ones that authenticated (secured only)
  std::uint64_t refused = 0;     // authentication failures Fast DDS reported (handshakes)
  // Secured only: discovered and never authorized (refused or dropped), with their GUIDs.
  std::uint64_t unauthenticated = 0;
  std::vector<std::string> unauthenticated_guids;
};

// The counts as a JSON object (Json: nlohmann::json, which this layer does not link).
template <class Json>
Json ToJson(const ParticipantCounts& c) {
  return Json{{"secured", c.secured},
              {"discovered", c.discovered},
              {"authorized", c.authorized},
              {"refused", c.refused},
              {"unauthenticated", c.unauthenticated},
              {"unauthenticated_guids", c.unauthenticated_guids}};
}

class ParticipantWatch : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  explicit ParticipantWatch(bool secured) : secured_(secured) {}

  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;
  void onParticipantAuthentication(
      eprosima::fastdds::dds::DomainParticipant* participant,
      eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override;

  ParticipantCounts counts() const;

 private:
  const bool secured_;
  mutable std::mutex mutex_;
  std::map<eprosima::fastrtps::rtps::GUID_t, std::string> discovered_;  // guid -> name
  std::set<eprosima::fastrtps::rtps::GUID_t> authorized_;
  std::uint64_t refused_ = 0;
};

}  // namespace wmr::dds
