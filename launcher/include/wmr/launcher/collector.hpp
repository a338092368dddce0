#pragma once

// The launcher's own DDS participant: it joins the wmr/ground_truth and wmr/controller_state
// samples of one robot as they arrive (taken in the reader listener, so the readers' KEEP_LAST
// histories never overflow while the launcher's main thread sleeps) and writes each row to
// samples.csv at once (scoring::StreamingJoin), so its memory does not grow with the session's
// length (holding every sample grew it by 143 MB in a one-hour soak); and it keeps the last
// wmr/health of every process.

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "wmr/dds/node.hpp"
#include "wmr/dds/participant_factory.hpp"
#include "wmr/msg/wmr.h"
#include "wmr/scoring/sample_join.hpp"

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
  // How far (in seqs) a ground-truth sample waits for its controller state, and a gap for its
  // sample, before the row is written without it: 10 s at 100 Hz.
  static constexpr std::uint64_t kJoinWindow = 1000;

  // Creates the participant from `factory` and the three readers with the `variant` profiles
  // (the processes' variant); rows go to `samples_csv` (created with the first row), ground truth
  // is expected for seqs 0..last_seq. Throws std::runtime_error.
  Collector(const dds::ParticipantFactory& factory, dds::QosVariant variant, std::uint16_t robot_id,
            std::filesystem::path samples_csv, std::uint64_t last_seq);
  ~Collector();
  Collector(const Collector&) = delete;
  Collector& operator=(const Collector&) = delete;

  Progress progress() const;
  std::map<std::string, HealthView> health() const;
  std::uint64_t ground_truth_count() const;
  // After the processes have ended: writes the rows still waiting, closes samples.csv and
  // returns the join's counts (`rows` empty: they are in the file). Throws std::runtime_error
  // naming the file if it could not be written.
  scoring::JoinResult FinishJoin();
  // What the readers' listeners counted (samples lost, rejected, incompatible QoS).
  dds::EndpointCounts ground_truth_counts() const { return gt_reader_.status().counts(); }
  dds::EndpointCounts controller_state_counts() const { return cs_reader_.status().counts(); }

 private:
  void OnGroundTruth();
  void OnControllerState();
  void OnHealth();
  void WriteRow(const metrics::SampleRow& row);

  std::uint16_t robot_id_;
  mutable std::mutex mutex_;
  bool ready_{false};  // the reader handles below are set (listeners may fire before)
  std::filesystem::path samples_csv_;
  std::ofstream csv_;
  bool csv_failed_{false};
  std::uint64_t gt_received_{0};
  std::uint64_t cs_received_{0};
  scoring::StreamingJoin join_;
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
