#pragma once
// One way every process reports on wmr/health: the writer, the process name and robot id, and
// when the next periodic report is due. The sample itself comes from codec::ToHealthMsg. State
// changes (STARTING, RUNNING, SAFE_STATE, STOPPING, FAULT) are published at once; RUNNING is
// repeated every period. Not thread-safe: one thread of the process reports.

#include <chrono>
#include <cstdint>
#include <string>
#include <string_view>

#include "wmr/codec/health.hpp"
#include "wmr/dds/node.hpp"

namespace wmr::dds {

// When the next periodic report is due: a period after the last report, so a process that was
// blocked or stalled for many periods sends one report when it comes back, not a burst.
class HealthSchedule {
 public:
  using Clock = std::chrono::steady_clock;
  explicit HealthSchedule(Clock::duration period = std::chrono::seconds(1)) : period_(period) {}
  bool Due(Clock::time_point now) const { return !reported_ || now - last_ >= period_; }
  Clock::time_point Next() const { return last_ + period_; }  // meaningful after a report
  void Reported(Clock::time_point now) {
    last_ = now;
    reported_ = true;
  }

 private:
  Clock::duration period_;
  Clock::time_point last_{};
  bool reported_ = false;
};

class HealthReporter {
 public:
  using Clock = HealthSchedule::Clock;
  HealthReporter() = default;
  // Creates the wmr/health writer on `node` (its Health profile of `variant`).
  HealthReporter(Node& node, std::string process, std::uint16_t robot_id,
                 Clock::duration period = std::chrono::seconds(1),
                 QosVariant variant = QosVariant::kDefault, EndpointCallback on_event = {});
  // Publishes on an existing wmr/health writer: a process serving several robots (fleet_mode
  // instances) has one writer and one instance (robot_id, process) per robot on it.
  HealthReporter(Writer<msg::Health> writer, std::string process, std::uint16_t robot_id,
                 Clock::duration period = std::chrono::seconds(1));

  // Publishes now (and restarts the period). False if Fast DDS refused the sample.
  bool Publish(msg::ProcessState state, const codec::HealthFigures& figures,
               std::string_view message = {});
  // True if the periodic report is due at `now`.
  bool Due(Clock::time_point now = Clock::now()) const { return schedule_.Due(now); }
  Clock::time_point Next() const { return schedule_.Next(); }

  Writer<msg::Health>& writer() { return writer_; }

 private:
  Writer<msg::Health> writer_;
  std::string process_;
  std::uint16_t robot_id_ = 0;
  HealthSchedule schedule_;
};

}  // namespace wmr::dds
