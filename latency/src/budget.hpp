#pragma once

// `wmr-latency budget`: the real-time loop's time budget per cycle, from the writers' own
// CLOCK_MONOTONIC stamps (stamp_ns) of one recorded session, joined by seq. Pure: the caller
// reads the recording (budget_main.cpp) and hands the stamps over.
//
// What one cycle k is (plant_server, real time): at the end of a 10 ms slot the plant writes
// SensorSample k; the controller takes it, computes, writes ControllerState k then Command k; at
// its NEXT slot the plant drains the commands, steps the robot over one period with the newest one
// and writes GroundTruth k (its command_seq = the seq of the command it applied). Each stamp_ns is
// read just before the writer's write() call (the ControllerState's after Update()).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace wmr::latency {

struct CycleStamps {
  std::uint64_t seq = 0;
  std::optional<std::int64_t> sensor_ns;   // SensorSample k written (plant)
  std::optional<std::int64_t> state_ns;    // ControllerState k written (controller, after Update)
  std::optional<std::int64_t> command_ns;  // Command k written (controller)
  std::optional<std::int64_t> truth_ns;    // GroundTruth k written (plant, after the step)
  std::optional<std::uint64_t> truth_command_seq;  // the command the plant applied in cycle k
};

// The hops, what they measure, percentiles (µs) and share of the period; counts of cycles.
// `cycles` in any order, one entry per seq.
nlohmann::json ComputeBudget(const std::vector<CycleStamps>& cycles, double period_ms);

// The names of the hops in the JSON, in order (for the table and the plot).
const std::vector<std::string>& BudgetHopNames();

}  // namespace wmr::latency
