#pragma once

// The launcher's own DDS participant: it joins the wmr/ground_truth and wmr/controller_state
// samples of one robot as they arrive (taken in the reader listener, so the readers' KEEP_LAST
// histories never overflow while the launcher's main thread sleeps) and writes each row to
// samples.csv at once (scoring::StreamingJoin), so its memory does not grow with the session's
// length (holding every sample grew it by 143 MB in a one-hour soak); and it keeps the last
// wmr/health of every process. A fleet's robots share the one participant and its readers: each
// robot has its own join, its own samples.csv and its own health table.

#include <array>
#include <atomic>
#include <chrono>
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
#include "wmr/launcher/supervisor.hpp"
#include "wmr/msg/wmr.h"
#include "wmr/scoring/sample_join.hpp"

namespace wmr::launcher {

struct HealthView {
  msg::ProcessState state{msg::STARTING};
  std::uint64_t cycles{0};
  std::uint64_t deadline_misses{0};
  std::uint64_t late_samples{0};
  std::string message;
  // The rest of Health, for the summary of a component of kind external.
  std::uint64_t overruns{0};
  std::uint64_t liveliness_lost{0};
  double jitter_p50_us{0};
  double jitter_max_us{0};
  std::int64_t stamp_ns{0};
  std::uint64_t samples{0};  // health samples received from it
};
// "STARTING", "RUNNING", "SAFE_STATE", "STOPPING", "FAULT".
std::string_view ToString(msg::ProcessState state) noexcept;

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

class Collector final : public ExternalMonitor {
 public:
  // How far (in seqs) a ground-truth sample waits for its controller state, and a gap for its
  // sample, before the row is written without it: 10 s at 100 Hz.
  static constexpr std::uint64_t kJoinWindow = 1000;
  // An external component whose wmr/health has not arrived for this long is lost: it publishes
  // every 1 s, and this is the topic's liveliness lease. (Fast DDS 2.9.1 reported no liveliness
  // change of a SIGKILLed remote writer through a Discovery Server within 14 s: measured by
  // tests/integration/external_controller_netns.py, so the silence is what is watched.)
  static constexpr std::chrono::seconds kHealthSilence{3};

  // Creates the participant from `factory` and the three readers with the `variant` profiles
  // (the processes' variant); each robot's rows go to its samples_csv. Throws
  // std::runtime_error.
  Collector(const dds::ParticipantFactory& factory, dds::QosVariant variant,
            std::vector<CollectedRobot> robots);
  // One robot.
  Collector(const dds::ParticipantFactory& factory, dds::QosVariant variant, std::uint16_t robot_id,
            std::filesystem::path samples_csv, std::uint64_t last_seq);
  ~Collector() override;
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
  // ExternalMonitor: what wmr/health says of the process `health_name` of the first robot, and
  // whether its health writer was lost (liveliness lost, or unmatched without STOPPING/FAULT).
  // (The plan refuses an external component in a fleet session.)
  ExternalStatus Status(const std::string& health_name) override;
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
    // By process name: the GUID of the health writer whose sample came last (samples' info).
    std::map<std::string, std::array<std::uint8_t, 16>> health_writer_of;
    // By process name: when its last health sample arrived (this host's steady clock).
    std::map<std::string, std::chrono::steady_clock::time_point> health_received;
    double last_t_s{0};
    std::optional<std::uint64_t> last_seq;
    bool last_safe{false};
  };
  void OnGroundTruth();
  void OnControllerState();
  void OnHealth();
  void OnHealthEvent(const dds::EndpointEvent& event);
  Table* Find(std::uint16_t robot_id) const;  // nullptr: not one of ours

  mutable std::mutex mutex_;
  bool ready_{false};  // the reader handles below are set (listeners may fire before)
  std::vector<std::unique_ptr<Table>> tables_;
  // Health writers that went not alive or unmatched, with why: filled by the reader's status
  // callback under events_mutex_ only (it never takes mutex_), read under both.
  mutable std::mutex events_mutex_;
  std::map<std::array<std::uint8_t, 16>, std::string> lost_writers_;
  std::unique_ptr<dds::Node> node_;
  dds::Reader<msg::GroundTruth> gt_reader_;
  dds::Reader<msg::ControllerState> cs_reader_;
  dds::Reader<msg::Health> health_reader_;
};

}  // namespace wmr::launcher
