#include "wmr/sim/run.hpp"

#include "wmr/scoring/rows.hpp"

namespace wmr::sim {

RunResult Run(const scenario::Scenario& s) {
  plant::PlantSimulator plant(s.plant);
  const scenario::ControllerSlice slice = scenario::ControllerSliceOf(s);
  const control::SlidingModeController controller(slice.params, slice.nominal_robot);
  control::ControllerMemory memory;
  RunResult result;
  const std::uint64_t steps = s.Steps();
  result.rows.reserve(steps + 1);
  for (std::uint64_t k = 0; k <= steps; ++k) {
    const plant::GroundTruth truth = plant.Truth();
    const control::ControllerOutput out = controller.Update(plant.Measure(), memory);
    plant::StepReport applied;
    if (k < steps) {
      applied = plant.Advance(out.command, s.control_period_s);
      result.rejected_commands += applied.command_rejected ? 1 : 0;
    } else {
      // The last row reports what would be applied next, without integrating past the end.
      applied = plant.Preview(out.command, s.control_period_s);
    }
    result.rows.push_back(scoring::MakeRow(truth, out.s1, out.s2, applied));
  }
  result.invalid_measurements = memory.rejected;
  return result;
}

}  // namespace wmr::sim
