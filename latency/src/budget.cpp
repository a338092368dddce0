#include "budget.hpp"

#include <algorithm>
#include <cmath>

#include "stats.hpp"

namespace wmr::latency {
namespace {

using nlohmann::json;

struct HopDef {
  const char* name;
  const char* from;
  const char* to;
  const char* measures;
};

const HopDef kHops[] = {
    {"sensor_to_command", "SensorSample.stamp_ns", "Command.stamp_ns",
     "controller compute + one DDS hop: from just before the plant's write() of SensorSample k to "
     "just before the controller's write() of Command k. Holds the sensor sample's DDS delivery "
     "(serialization, UDP loopback, Fast DDS receive thread, the controller's wake-up), the "
     "controller's take + Update(), and its write() of ControllerState k (written first). Not in "
     "it: the Command's own delivery to the plant."},
    {"sensor_to_state", "SensorSample.stamp_ns", "ControllerState.stamp_ns",
     "the first part of sensor_to_command: sensor DDS delivery + take + the controller's "
     "Update() (the ControllerState stamp is read right after Update())."},
    {"state_to_command", "ControllerState.stamp_ns", "Command.stamp_ns",
     "the rest of sensor_to_command: the controller's write() of ControllerState k and the "
     "conversion of Command k."},
    {"command_to_applied", "Command.stamp_ns", "GroundTruth.stamp_ns",
     "command written -> plant applied: from just before the controller's write() of Command k "
     "to just before the plant's write() of GroundTruth k, counted only for cycles where the "
     "plant applied Command k itself (GroundTruth.command_seq == k). Holds the Command's DDS "
     "delivery, the plant waiting for its next 10 ms slot (most of it: the plant applies commands "
     "at slot boundaries, not on arrival), its wake-up lateness, draining the reader and one plant "
     "step. The recording has no stamp of the Command's arrival at the plant, so delivery and "
     "waiting cannot be split here."},
    {"sensor_to_applied", "SensorSample.stamp_ns", "GroundTruth.stamp_ns",
     "the whole cycle: SensorSample k written -> GroundTruth k written (one period + the change in "
     "the plant's wake-up lateness + one step); cycles where Command k was applied."},
    {"slack_to_period", "Command.stamp_ns", "SensorSample.stamp_ns + period",
     "period - sensor_to_command: how much of the period was left when Command k was written. The "
     "plant's next slot is about one period after SensorSample k was written, so a negative value "
     "is a command that missed its slot (minus its own DDS delivery time)."},
};

json ShareOfPeriod(const RttSummary& s, double period_us) {
  auto pct = [period_us](double v) { return std::round(v / period_us * 1e5) / 1e3; };
  return {{"p50", pct(s.p50_us)},
          {"p90", pct(s.p90_us)},
          {"p99", pct(s.p99_us)},
          {"max", pct(s.max_us)}};
}

json HopJson(const HopDef& def, const std::vector<std::int64_t>& ns, double period_us) {
  json j;
  j["from"] = def.from;
  j["to"] = def.to;
  j["measures"] = def.measures;
  const RttSummary s = Summarize(ns);
  j["us"] = ToJson(s);
  j["share_of_period_pct"] = ns.empty() ? json(nullptr) : ShareOfPeriod(s, period_us);
  return j;
}

}  // namespace

const std::vector<std::string>& BudgetHopNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const HopDef& h : kHops) v.emplace_back(h.name);
    return v;
  }();
  return names;
}

json ComputeBudget(const std::vector<CycleStamps>& cycles, double period_ms) {
  const double period_us = period_ms * 1e3;
  const auto period_ns = static_cast<std::int64_t>(std::llround(period_ms * 1e6));
  std::vector<std::vector<std::int64_t>> hop(std::size(kHops));
  std::uint64_t with_sensor = 0, with_command = 0, with_truth = 0, with_state = 0;
  std::uint64_t applied_own = 0, applied_other = 0, command_not_recorded = 0;
  std::uint64_t over_period = 0;
  std::vector<std::int64_t> sensor_stamps;
  for (const CycleStamps& c : cycles) {
    with_sensor += c.sensor_ns.has_value();
    with_state += c.state_ns.has_value();
    with_command += c.command_ns.has_value();
    with_truth += c.truth_ns.has_value();
    if (c.sensor_ns) sensor_stamps.push_back(*c.sensor_ns);
    if (c.sensor_ns && c.command_ns) {
      const std::int64_t d = *c.command_ns - *c.sensor_ns;
      hop[0].push_back(d);
      hop[5].push_back(period_ns - d);
      over_period += d > period_ns;
    }
    if (c.sensor_ns && c.state_ns) hop[1].push_back(*c.state_ns - *c.sensor_ns);
    if (c.state_ns && c.command_ns) hop[2].push_back(*c.command_ns - *c.state_ns);
    if (c.truth_ns && c.truth_command_seq) {
      if (*c.truth_command_seq == c.seq) {
        ++applied_own;
        if (c.command_ns) {
          hop[3].push_back(*c.truth_ns - *c.command_ns);
        } else {
          ++command_not_recorded;
        }
        if (c.sensor_ns) hop[4].push_back(*c.truth_ns - *c.sensor_ns);
      } else {
        ++applied_other;
      }
    }
  }
  json j;
  j["period_ms"] = period_ms;
  std::sort(sensor_stamps.begin(), sensor_stamps.end());
  std::vector<std::int64_t> intervals;
  for (std::size_t i = 1; i < sensor_stamps.size(); ++i) {
    intervals.push_back(sensor_stamps[i] - sensor_stamps[i - 1]);
  }
  j["sensor_interval_us"] = ToJson(Summarize(intervals));
  j["cycles"] = {
      {"seqs", cycles.size()},
      {"with_sensor", with_sensor},
      {"with_controller_state", with_state},
      {"with_command", with_command},
      {"with_ground_truth", with_truth},
      {"applied_own_command", applied_own},
      {"applied_older_or_safe_command", applied_other},
      {"applied_but_command_not_recorded", command_not_recorded},
      {"sensor_to_command_over_period", over_period},
  };
  json hops = json::object();
  for (std::size_t i = 0; i < std::size(kHops); ++i) {
    hops[kHops[i].name] = HopJson(kHops[i], hop[i], period_us);
  }
  // The slack is a remainder (period - hop), not a latency: its share of the period is kept,
  // but its "max" is the best case, not the worst.
  hops["slack_to_period"]["note"] =
      "min is the worst case (least slack); computed as period - sensor_to_command per cycle";
  j["hops"] = hops;
  return j;
}

}  // namespace wmr::latency
