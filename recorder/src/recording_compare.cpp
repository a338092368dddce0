#include "wmr/recorder/recording_compare.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <span>

namespace wmr::recorder {
namespace {

using Payload = std::span<const std::byte>;

bool PayloadLess(Payload x, Payload y) {
  return std::lexicographical_compare(x.begin(), x.end(), y.begin(), y.end());
}

bool PayloadEqual(Payload x, Payload y) { return std::ranges::equal(x, y); }

// Payloads of one topic by sequence.
using BySequence = std::map<std::uint32_t, std::vector<Payload>>;

std::map<std::string, BySequence> Index(const mcap::Recording& r, const TopicFilter& filter,
                                        std::set<std::string>& topics,
                                        std::set<std::string>& excluded) {
  std::map<std::uint16_t, const std::string*> topic_of;
  std::map<std::string, BySequence> out;
  for (const auto& c : r.channels) {
    if (!filter.Accepts(c.topic)) {
      excluded.insert(c.topic);
      continue;
    }
    topics.insert(c.topic);
    topic_of[c.id] = &c.topic;
    out[c.topic];  // a channel without messages is still a topic of the file
  }
  for (const auto& m : r.messages) {
    const auto it = topic_of.find(m.channel_id);
    if (it == topic_of.end()) continue;
    out[*it->second][m.sequence].emplace_back(m.data);
  }
  for (auto& [topic, by_seq] : out) {
    for (auto& [seq, payloads] : by_seq) std::ranges::sort(payloads, PayloadLess);
  }
  return out;
}

void CompareSequence(std::uint32_t seq, const std::vector<Payload>& a,
                     const std::vector<Payload>& b, TopicComparison& t) {
  // Multiset intersection of two sorted lists: the identical pairs.
  std::uint64_t common = 0;
  auto ia = a.begin();
  auto ib = b.begin();
  while (ia != a.end() && ib != b.end()) {
    if (PayloadEqual(*ia, *ib)) {
      ++common, ++ia, ++ib;
    } else if (PayloadLess(*ia, *ib)) {
      ++ia;
    } else {
      ++ib;
    }
  }
  const std::uint64_t paired = std::min(a.size(), b.size());
  t.identical += common;
  t.differing += paired - common;
  t.only_a += a.size() - paired;
  t.only_b += b.size() - paired;
  if ((common != a.size() || common != b.size()) && !t.first_divergent_sequence) {
    t.first_divergent_sequence = seq;  // sequences are visited in increasing order
  }
}

}  // namespace

bool RecordingComparison::same() const noexcept {
  return std::ranges::all_of(topics, [](const TopicComparison& t) { return t.same(); });
}

RecordingComparison CompareRecordings(const mcap::Recording& a, const mcap::Recording& b,
                                      const TopicFilter& filter) {
  std::set<std::string> topics_a, topics_b, excluded;
  const auto index_a = Index(a, filter, topics_a, excluded);
  const auto index_b = Index(b, filter, topics_b, excluded);
  std::set<std::string> all = topics_a;
  all.insert(topics_b.begin(), topics_b.end());

  RecordingComparison out;
  out.excluded.assign(excluded.begin(), excluded.end());
  static const BySequence kNone;
  for (const std::string& topic : all) {
    TopicComparison t;
    t.topic = topic;
    t.in_a = topics_a.contains(topic);
    t.in_b = topics_b.contains(topic);
    const auto ia = index_a.find(topic);
    const auto ib = index_b.find(topic);
    const BySequence& sa = ia != index_a.end() ? ia->second : kNone;
    const BySequence& sb = ib != index_b.end() ? ib->second : kNone;
    std::set<std::uint32_t> seqs;
    for (const auto& [seq, p] : sa) {
      seqs.insert(seq);
      t.messages_a += p.size();
    }
    for (const auto& [seq, p] : sb) {
      seqs.insert(seq);
      t.messages_b += p.size();
    }
    static const std::vector<Payload> kEmpty;
    for (const std::uint32_t seq : seqs) {
      const auto pa = sa.find(seq);
      const auto pb = sb.find(seq);
      CompareSequence(seq, pa != sa.end() ? pa->second : kEmpty,
                      pb != sb.end() ? pb->second : kEmpty, t);
    }
    out.topics.push_back(std::move(t));
  }
  return out;
}

namespace {

// A topic name as JSON text can hold it: the file's bytes, with each one that is not UTF-8
// replaced by U+FFFD (dump() throws on such a string, and a recording can hold anything).
std::string JsonText(const std::string& s) {
  const std::string quoted =
      nlohmann::json(s).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  return nlohmann::json::parse(quoted).get<std::string>();
}

}  // namespace

nlohmann::json ToJson(const RecordingComparison& c) {
  nlohmann::json j;
  j["same"] = c.same();
  j["excluded"] = nlohmann::json::array();
  for (const auto& topic : c.excluded) j["excluded"].push_back(JsonText(topic));
  j["topics"] = nlohmann::json::object();
  for (const auto& t : c.topics) {
    nlohmann::json& o = j["topics"][JsonText(t.topic)];
    o["same"] = t.same();
    o["in_a"] = t.in_a;
    o["in_b"] = t.in_b;
    o["messages_a"] = t.messages_a;
    o["messages_b"] = t.messages_b;
    o["identical"] = t.identical;
    o["differing"] = t.differing;
    o["only_a"] = t.only_a;
    o["only_b"] = t.only_b;
    o["first_divergent_sequence"] =
        t.first_divergent_sequence ? nlohmann::json(*t.first_divergent_sequence) : nullptr;
  }
  return j;
}

}  // namespace wmr::recorder
