#pragma once

// The launcher's own DDS participant: it joins the wmr/ground_truth and wmr/controller_state
// samples of one robot as they arrive (taken in the reader listener, so the readers' KEEP_LAST
// histories never overflow while the launcher's main thread sleeps) and writes each row to
// samples.csv at once (scoring::StreamingJoin), so its memory does not grow with the session's
// length (holding every sample grew it by 143 MB in a one-hour soak); and it keeps the last
// wmr/health of every process. A fleet's robots share the one participant and its readers: each
// robot has its own join, its own samples.csv and its own health table.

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

// One robot whose samples the collector joins.
struct CollectedRobot {
  std::uint16_t robot_id{1};
  std::filesystem::path samples_csv;  // created with its first row
  std::uint64_t last_seq{0};          // ground truth expected for seqs 0..last_seq
};

class Collector {
 public:
  // How far (in seqs) a ground-truth sample waits for its controller state, and a gap for its
  // sample, before the row is written without it: 10 s at 100 Hz.
  static constexpr std::uint64_t kJoinWindow = 1000;

  // Creates the participant from `factory` and the three readers with the `variant` profiles
  // (the processes' variant); each robot's rows go to its samples_csv. Throws
  // std::runtime_error.
  Collector(const dds::ParticipantFactory& factory, dds::QosVariant variant,
            std::vector<CollectedRobot> robots);
  // One robot.
  Collector(const dds::ParticipantFactory& factory, dds::QosVariant variant, std::uint16_t robot_id,
            std::filesystem::path samples_csv, std::uint64_t last_seq);
  ~Collector();
  Collector(const Collector&) = delete;
  Collector& operator=(const Collector&) = delete;

  // Over every robot (counts summed; last_t_s and last_seq of the robot furthest behind).
  Progress progress() const;
  Progress progress(std::uint16_t robot_id) const;
  // The last wmr/health of each process of the first robot (of `robot_id`), by process name.
  std::map<std::string, HealthView> health() const;
  std::map<std::string, HealthView> health(std::uint16_t robot_id) const;
  std::uint64_t ground_truth_count() const;  // over every robot
  // Whether every robot has all its ground truth (0..last_seq).
  bool complete() const;
  // After the processes have ended: writes the rows still waiting, closes samples.csv and
  // returns the join's counts (`rows` empty: they are in the file). Throws std::runtime_error
  // naming the file if it could not be written.
  scoring::JoinResult FinishJoin();
  scoring::JoinResult FinishJoin(std::uint16_t robot_id);
  // What the readers' listeners counted (samples lost, rejected, incompatible QoS), all robots.
  dds::EndpointCounts ground_truth_counts() const { return gt_reader_.status().counts(); }
  dds::EndpointCounts controller_state_counts() const { return cs_reader_.status().counts(); }

 private:
  // One robot's table (not movable: its join's row callback points at it).
  struct Table {
    Table(const CollectedRobot& r, std::uint64_t window);
    void WriteRow(const metrics::SampleRow& row);
    Progress ProgressOf() const;
    CollectedRobot robot;
    std::ofstream csv;
    bool csv_failed{false};
    bool finished{false};
    std::uint64_t gt_received{0};
    std::uint64_t cs_received{0};
    scoring::StreamingJoin join;
    std::map<std::string, HealthView> health;
    double last_t_s{0};
    std::optional<std::uint64_t> last_seq;
    bool last_safe{false};
  };
  void OnGroundTruth();
  void OnControllerState();
  void OnHealth();
  Table* Find(std::uint16_t robot_id) const;  // nullptr: not one of ours

  mutable std::mutex mutex_;
  bool ready_{false};  // the reader handles below are set (listeners may fire before)
  std::vector<std::unique_ptr<Table>> tables_;
  std::unique_ptr<dds::Node> node_;
  dds::Reader<msg::GroundTruth> gt_reader_;
  dds::Reader<msg::ControllerState> cs_reader_;
  dds::Reader<msg::Health> health_reader_;
};

}  // namespace wmr::launcher
