#pragma once

// The launcher's own DDS participant: it keeps every wmr/ground_truth and wmr/controller_state
// sample of one robot in memory as it arrives (taken in the reader listener, so the readers'
// KEEP_LAST histories never overflow while the launcher's main thread sleeps) and the last
// wmr/health of every process.

#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "wmr/dds/node.hpp"
#include "wmr/dds/participant_factory.hpp"
#include "wmr/msg/wmr.h"

namespace wmr::launcher {

struct HealthView {
  msg::ProcessState state{msg::STARTING};
  std::uint64_t cycles{0};
  std::uint64_t deadline_misses{0};
  std::uint64_t late_samples{0};
  std::string message;
};

struct Progress {
  std::uint64_t ground_truth{0};
  std::uint64_t controller_state{0};
  double last_t_s{0};
  std::optional<std::uint64_t> last_seq;  // of the newest ground truth
  std::uint64_t deadline_misses{0};       // summed over the processes' last health
  std::uint64_t late_samples{0};
  bool safe_state{false};  // any process reports SAFE_STATE, or the last ground truth says so
};

class Collector {
 public:
  // Creates the participant from `factory` and the three readers with the `variant` profiles
  // (the processes' variant). Throws std::runtime_error.
  Collector(const dds::ParticipantFactory& factory, dds::QosVariant variant,
            std::uint16_t robot_id);
  ~Collector();
  Collector(const Collector&) = delete;
  Collector& operator=(const Collector&) = delete;

  Progress progress() const;
  std::map<std::string, HealthView> health() const;
  std::uint64_t ground_truth_count() const;
  // Moves the samples out (call after the processes have ended).
  std::vector<msg::GroundTruth> TakeGroundTruth();
  std::vector<msg::ControllerState> TakeControllerState();
  // What the readers' listeners counted (samples lost, rejected, incompatible QoS).
  dds::EndpointCounts ground_truth_counts() const { return gt_reader_.status().counts(); }
  dds::EndpointCounts controller_state_counts() const { return cs_reader_.status().counts(); }

 private:
  void OnGroundTruth();
  void OnControllerState();
  void OnHealth();

  std::uint16_t robot_id_;
  mutable std::mutex mutex_;
  bool ready_{false};  // the reader handles below are set (listeners may fire before)
  std::vector<msg::GroundTruth> gt_;
  std::vector<msg::ControllerState> cs_;
  std::map<std::string, HealthView> health_;
  double last_t_s_{0};
  std::optional<std::uint64_t> last_seq_;
  bool last_safe_{false};
  std::unique_ptr<dds::Node> node_;
  dds::Reader<msg::GroundTruth> gt_reader_;
  dds::Reader<msg::ControllerState> cs_reader_;
  dds::Reader<msg::Health> health_reader_;
};

}  // namespace wmr::launcher
