// Fuzz target on the scenario reader (fuzz/README.md): LoadScenarioFromString, the in-memory twin
// of LoadScenario, with `--set key=value` overrides, then what every process builds from the
// scenario at start-up and one control cycle as wmr-sim runs it. Bad input must be a
// config::ConfigError; anything else escaping, a crash, a hang or a sanitizer report is a bug.
//
// Input: the scenario's YAML, read as if it were scenarios/fuzz-input.yaml of the source tree
// (so `base: base/paper.yaml` and `robot: ../config/robot/table1.yaml` resolve as for the
// shipped files). Leading comment lines `#set key.path=value` are the overrides, in order: they
// are comments to YAML, so every seed is also a plain scenario file.
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "fuzz_target.hpp"
#include "wmr/control/sliding_mode.hpp"
#include "wmr/plant/plant_simulator.hpp"
#include "wmr/scenario/scenario.hpp"
#include "wmr/scoring/rows.hpp"

namespace {

constexpr char kPath[] = WMR_SOURCE_DIR "/scenarios/fuzz-input.yaml";
constexpr std::string_view kSetPrefix = "#set ";

std::vector<std::string> LeadingOverrides(std::string_view text) {
  std::vector<std::string> out;
  while (text.starts_with(kSetPrefix)) {
    const std::size_t end = text.find('\n');
    out.emplace_back(
        text.substr(kSetPrefix.size(), end == text.npos ? text.npos : end - kSetPrefix.size()));
    if (end == text.npos) break;
    text.remove_prefix(end + 1);
  }
  return out;
}

}  // namespace

WMR_FUZZ_TARGET(wmr::config::ConfigError) {
  const std::string_view text = wmr::fuzz::AsText(bytes);
  const wmr::scenario::Scenario s =
      wmr::scenario::LoadScenarioFromString(text, kPath, LeadingOverrides(text));

  // Accepted: what the processes build from it must not throw.
  const wmr::scenario::ControllerSlice slice = wmr::scenario::ControllerSliceOf(s);
  const wmr::control::SlidingModeController controller(slice.params, slice.nominal_robot);
  wmr::plant::PlantSimulator plant(s.plant);
  const wmr::metrics::SummaryOptions options = wmr::scoring::SummaryOptionsFor(s.plant);
  (void)options;
  (void)s.Steps();

  // One cycle, as wmr-sim's SimCycle runs it.
  wmr::control::ControllerMemory memory;
  const wmr::plant::GroundTruth truth = plant.Truth();
  const wmr::control::ControllerOutput out = controller.Update(plant.Measure(), memory);
  const wmr::plant::StepReport applied = plant.Advance(out.command, s.control_period_s);
  (void)wmr::scoring::MakeRow(truth, out.s1, out.s2, applied);
}
