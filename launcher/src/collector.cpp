#include "wmr/launcher/collector.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace wmr::launcher {

std::string_view ToString(msg::ProcessState state) noexcept {
  switch (state) {
    case msg::STARTING:
      return "STARTING";
    case msg::RUNNING:
      return "RUNNING";
    case msg::SAFE_STATE:
      return "SAFE_STATE";
    case msg::STOPPING:
      return "STOPPING";
    case msg::FAULT:
      return "FAULT";
  }
  return "?";
}

Collector::Table::Table(const CollectedRobot& r, std::uint64_t window)
    : robot(r),
      join(r.last_seq, window, [this](const metrics::SampleRow& row) { WriteRow(row); }) {}

// Under the collector's mutex (called by join from the listeners, and from FinishJoin).
void Collector::Table::WriteRow(const metrics::SampleRow& row) {
  if (csv_failed) return;
  if (!csv.is_open()) {
    csv.open(robot.samples_csv, std::ios::out | std::ios::trunc);
    metrics::WriteCsv(csv, {});  // the header
  }
  metrics::WriteCsvRow(csv, row);
  if (!csv) csv_failed = true;  // said by FinishJoin; the session goes on
}

Progress Collector::Table::ProgressOf() const {
  Progress p;
  p.ground_truth = gt_received;
  p.controller_state = cs_received;
  p.last_t_s = last_t_s;
  p.last_seq = last_seq;
  p.safe_state = last_safe;
  for (const auto& [name, h] : health) {
    p.deadline_misses += h.deadline_misses;
    p.late_samples += h.late_samples;
    p.safe_state = p.safe_state || h.state == msg::SAFE_STATE;
  }
  return p;
}

Collector::Collector(const dds::ParticipantFactory& factory, dds::QosVariant variant,
                     std::uint16_t robot_id, std::filesystem::path samples_csv,
                     std::uint64_t last_seq)
    : Collector(factory, variant, {{robot_id, std::move(samples_csv), last_seq}}) {}

Collector::Collector(const dds::ParticipantFactory& factory, dds::QosVariant variant,
                     std::vector<CollectedRobot> robots) {
  if (robots.empty()) throw std::invalid_argument("Collector: no robot");
  for (const CollectedRobot& r : robots) tables_.push_back(std::make_unique<Table>(r, kJoinWindow));
  node_ = std::make_unique<dds::Node>(factory);
  // Not under the lock: a listener that fires meanwhile sees ready_ false and leaves its samples
  // in the reader, where the drain below finds them.
  gt_reader_ = node_->CreateReader<msg::GroundTruth>(variant, {}, [this] { OnGroundTruth(); });
  cs_reader_ =
      node_->CreateReader<msg::ControllerState>(variant, {}, [this] { OnControllerState(); });
  health_reader_ = node_->CreateReader<msg::Health>(
      dds::QosVariant::kDefault, [this](const dds::EndpointEvent& e) { OnHealthEvent(e); },
      [this] { OnHealth(); });
  {
    std::lock_guard lock(mutex_);
    ready_ = true;
  }
  OnGroundTruth();
  OnControllerState();
  OnHealth();
}

Collector::~Collector() {
  {
    std::lock_guard lock(mutex_);
    ready_ = false;
  }
  node_.reset();  // the listeners stop before the tables go
}

// A handful of robots: a linear search is cheaper than a map.
Collector::Table* Collector::Find(std::uint16_t robot_id) const {
  for (const auto& t : tables_) {
    if (t->robot.robot_id == robot_id) return t.get();
  }
  return nullptr;
}

// Listener callbacks (a Fast DDS thread): take everything there is, keep our robots'.
void Collector::OnGroundTruth() {
  std::lock_guard lock(mutex_);
  if (!ready_) return;
  msg::GroundTruth g;
  while (gt_reader_.Take(g)) {
    Table* t = Find(g.robot_id());
    if (t == nullptr || t->finished) continue;
    t->last_t_s = g.t_s();
    t->last_seq = g.seq();
    t->last_safe = g.safe_state();
    ++t->gt_received;
    t->join.AddTruth(g);
  }
}

void Collector::OnControllerState() {
  std::lock_guard lock(mutex_);
  if (!ready_) return;
  msg::ControllerState c;
  while (cs_reader_.Take(c)) {
    Table* t = Find(c.robot_id());
    if (t == nullptr || t->finished) continue;
    ++t->cs_received;
    t->join.AddState(c);
  }
}

void Collector::OnHealth() {
  std::lock_guard lock(mutex_);
  if (!ready_) return;
  msg::Health h;
  eprosima::fastdds::dds::SampleInfo info;
  while (health_reader_.Take(h, &info)) {
    Table* t = Find(h.robot_id());
    if (t == nullptr) continue;
    HealthView& v = t->health[std::string(h.process())];
    v.state = h.state();
    v.cycles = h.cycles();
    v.deadline_misses = h.deadline_misses();
    v.late_samples = h.late_samples();
    v.message = std::string(h.message());
    v.overruns = h.overruns();
    v.liveliness_lost = h.liveliness_lost();
    v.jitter_p50_us = h.jitter_p50_us();
    v.jitter_max_us = h.jitter_max_us();
    v.stamp_ns = h.stamp_ns();
    ++v.samples;
    // The publication handle is the writer's GUID (prefix, then entity id), as in the events.
    std::array<std::uint8_t, 16> guid{};
    std::memcpy(guid.data(), info.publication_handle.value, guid.size());
    t->health_writer_of[std::string(h.process())] = guid;
    t->health_received[std::string(h.process())] = std::chrono::steady_clock::now();
  }
}

// A Fast DDS thread: only events_mutex_ (the listener of OnHealth may hold mutex_ meanwhile).
void Collector::OnHealthEvent(const dds::EndpointEvent& e) {
  if (!e.has_remote) return;
  std::string why;
  if (e.kind == dds::EndpointEventKind::kLivelinessChanged && e.change > 0) {
    why = "its wmr/health writer's liveliness was lost (no assertion within the 3 s lease)";
  } else if (e.kind == dds::EndpointEventKind::kMatched && e.change < 0) {
    why = "its wmr/health writer went away (unmatched) without a STOPPING or FAULT report";
  } else {
    return;
  }
  std::lock_guard lock(events_mutex_);
  lost_writers_.emplace(e.remote, why);
}

ExternalStatus Collector::Status(const std::string& health_name) {
  std::lock_guard lock(mutex_);
  const Table& t = *tables_.front();
  const auto it = t.health.find(health_name);
  if (it == t.health.end()) return {};
  const HealthView& v = it->second;
  if (v.state == msg::STOPPING) return {ExternalStatus::State::kStopped, v.message};
  if (v.state == msg::FAULT) {
    return {ExternalStatus::State::kFailed,
            "it reported FAULT on wmr/health" + (v.message.empty() ? "" : ": " + v.message)};
  }
  const std::string last = "; its last health: " + std::string(ToString(v.state)) + ", " +
                           std::to_string(v.cycles) + " cycles";
  const auto received = t.health_received.find(health_name);
  if (received != t.health_received.end()) {
    const auto silent = std::chrono::steady_clock::now() - received->second;
    if (silent > kHealthSilence) {
      char s[32];
      std::snprintf(s, sizeof s, "%.1f", std::chrono::duration<double>(silent).count());
      return {ExternalStatus::State::kLost,
              std::string("no wmr/health from it for ") + s +
                  " s (it publishes every 1 s; the topic's liveliness lease is 3 s): its process, "
                  "its host or the network between went away" +
                  last};
    }
  }
  const auto writer = t.health_writer_of.find(health_name);
  std::lock_guard events(events_mutex_);
  if (writer != t.health_writer_of.end()) {
    if (const auto lost = lost_writers_.find(writer->second); lost != lost_writers_.end()) {
      return {ExternalStatus::State::kLost, lost->second + last};
    }
  }
  return {ExternalStatus::State::kAlive, v.message};
}

Progress Collector::progress() const {
  std::lock_guard lock(mutex_);
  if (tables_.size() == 1) return tables_.front()->ProgressOf();
  Progress all;
  bool first = true;
  for (const auto& t : tables_) {
    const Progress p = t->ProgressOf();
    all.ground_truth += p.ground_truth;
    all.controller_state += p.controller_state;
    all.deadline_misses += p.deadline_misses;
    all.late_samples += p.late_samples;
    all.safe_state = all.safe_state || p.safe_state;
    // The robot furthest behind (one that has not started yet: none).
    if (first || !p.last_seq || (all.last_seq && *p.last_seq < *all.last_seq)) {
      all.last_seq = p.last_seq;
      all.last_t_s = p.last_t_s;
    }
    first = false;
  }
  return all;
}

Progress Collector::progress(std::uint16_t robot_id) const {
  std::lock_guard lock(mutex_);
  const Table* t = Find(robot_id);
  return t != nullptr ? t->ProgressOf() : Progress{};
}

std::map<std::string, HealthView> Collector::health() const {
  return health(tables_.front()->robot.robot_id);
}

std::map<std::string, HealthView> Collector::health(std::uint16_t robot_id) const {
  std::lock_guard lock(mutex_);
  const Table* t = Find(robot_id);
  return t != nullptr ? t->health : std::map<std::string, HealthView>{};
}

std::uint64_t Collector::ground_truth_count() const {
  std::lock_guard lock(mutex_);
  std::uint64_t n = 0;
  for (const auto& t : tables_) n += t->gt_received;
  return n;
}

bool Collector::complete() const {
  std::lock_guard lock(mutex_);
  return std::all_of(tables_.begin(), tables_.end(),
                     [](const auto& t) { return t->gt_received >= t->robot.last_seq + 1; });
}

scoring::JoinResult Collector::FinishJoin() { return FinishJoin(tables_.front()->robot.robot_id); }

scoring::JoinResult Collector::FinishJoin(std::uint16_t robot_id) {
  std::lock_guard lock(mutex_);
  Table* t = Find(robot_id);
  if (t == nullptr) throw std::invalid_argument("Collector: no robot " + std::to_string(robot_id));
  t->finished = true;  // later samples of this robot are not joined
  scoring::JoinResult r = t->join.Finish();
  if (t->csv.is_open()) {
    t->csv.close();
    if (!t->csv) t->csv_failed = true;
  }
  if (t->csv_failed) throw std::runtime_error("cannot write " + t->robot.samples_csv.string());
  return r;
}

}  // namespace wmr::launcher
