#include "wmr/launcher/collector.hpp"

#include <cstdio>
#include <cstring>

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

Collector::Collector(const dds::ParticipantFactory& factory, dds::QosVariant variant,
                     std::uint16_t robot_id, std::filesystem::path samples_csv,
                     std::uint64_t last_seq)
    : robot_id_(robot_id),
      samples_csv_(std::move(samples_csv)),
      join_(last_seq, kJoinWindow, [this](const metrics::SampleRow& row) { WriteRow(row); }) {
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
  node_.reset();  // the listeners stop before the vectors go
}

// Listener callbacks (a Fast DDS thread): take everything there is, keep this robot's.
void Collector::OnGroundTruth() {
  std::lock_guard lock(mutex_);
  if (!ready_) return;
  msg::GroundTruth g;
  while (gt_reader_.Take(g)) {
    if (g.robot_id() != robot_id_) continue;
    last_t_s_ = g.t_s();
    last_seq_ = g.seq();
    last_safe_ = g.safe_state();
    ++gt_received_;
    join_.AddTruth(g);
  }
}

void Collector::OnControllerState() {
  std::lock_guard lock(mutex_);
  if (!ready_) return;
  msg::ControllerState c;
  while (cs_reader_.Take(c)) {
    if (c.robot_id() != robot_id_) continue;
    ++cs_received_;
    join_.AddState(c);
  }
}

void Collector::OnHealth() {
  std::lock_guard lock(mutex_);
  if (!ready_) return;
  msg::Health h;
  eprosima::fastdds::dds::SampleInfo info;
  while (health_reader_.Take(h, &info)) {
    if (h.robot_id() != robot_id_) continue;
    HealthView& v = health_[std::string(h.process())];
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
    health_writer_of_[std::string(h.process())] = guid;
    health_received_[std::string(h.process())] = std::chrono::steady_clock::now();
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
  const auto it = health_.find(health_name);
  if (it == health_.end()) return {};
  const HealthView& v = it->second;
  if (v.state == msg::STOPPING) return {ExternalStatus::State::kStopped, v.message};
  if (v.state == msg::FAULT) {
    return {ExternalStatus::State::kFailed,
            "it reported FAULT on wmr/health" + (v.message.empty() ? "" : ": " + v.message)};
  }
  const std::string last = "; its last health: " + std::string(ToString(v.state)) + ", " +
                           std::to_string(v.cycles) + " cycles";
  const auto received = health_received_.find(health_name);
  if (received != health_received_.end()) {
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
  const auto writer = health_writer_of_.find(health_name);
  std::lock_guard events(events_mutex_);
  if (writer != health_writer_of_.end()) {
    if (const auto lost = lost_writers_.find(writer->second); lost != lost_writers_.end()) {
      return {ExternalStatus::State::kLost, lost->second + last};
    }
  }
  return {ExternalStatus::State::kAlive, v.message};
}

Progress Collector::progress() const {
  std::lock_guard lock(mutex_);
  Progress p;
  p.ground_truth = gt_received_;
  p.controller_state = cs_received_;
  p.last_t_s = last_t_s_;
  p.last_seq = last_seq_;
  p.safe_state = last_safe_;
  for (const auto& [name, h] : health_) {
    p.deadline_misses += h.deadline_misses;
    p.late_samples += h.late_samples;
    p.safe_state = p.safe_state || h.state == msg::SAFE_STATE;
  }
  return p;
}

std::map<std::string, HealthView> Collector::health() const {
  std::lock_guard lock(mutex_);
  return health_;
}

std::uint64_t Collector::ground_truth_count() const {
  std::lock_guard lock(mutex_);
  return gt_received_;
}

// Under mutex_ (called by join_ from the listeners, and from FinishJoin).
void Collector::WriteRow(const metrics::SampleRow& row) {
  if (csv_failed_) return;
  if (!csv_.is_open()) {
    csv_.open(samples_csv_, std::ios::out | std::ios::trunc);
    metrics::WriteCsv(csv_, {});  // the header
  }
  metrics::WriteCsvRow(csv_, row);
  if (!csv_) csv_failed_ = true;  // said by FinishJoin; the session goes on
}

scoring::JoinResult Collector::FinishJoin() {
  std::lock_guard lock(mutex_);
  scoring::JoinResult r = join_.Finish();
  if (csv_.is_open()) {
    csv_.close();
    if (!csv_) csv_failed_ = true;
  }
  if (csv_failed_) throw std::runtime_error("cannot write " + samples_csv_.string());
  return r;
}

}  // namespace wmr::launcher
