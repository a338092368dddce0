#include "wmr/sim/scenario.hpp"

#include <cmath>
#include <filesystem>

#include "wmr/control/controller_config.hpp"
#include "wmr/plant/plant_config.hpp"

namespace wmr::sim {

std::uint64_t Scenario::Steps() const {
  return static_cast<std::uint64_t>(std::llround(duration_s / control_period_s));
}

Scenario ReadScenario(const YAML::Node& node, const std::string& file,
                      const std::string& base_dir) {
  config::MapReader root(node, file);
  Scenario s;
  s.name = root.String("name");
  s.description = root.String("description", "");
  s.duration_s = root.Positive("duration_s");
  s.control_period_s = root.Positive("control_period_s", s.control_period_s);
  if (s.duration_s / s.control_period_s > 1e8) {
    root.Fail("duration_s", "more than 1e8 control periods");
  }
  s.plant = plant::ReadPlantSetup(root, base_dir);
  config::MapReader controller = root.Map("controller");
  s.controller = control::ReadControllerParams(controller, s.plant.nu_r_m_s, s.control_period_s);
  root.Finish();
  return s;
}

Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides) {
  YAML::Node root = config::LoadYamlWithBase(path, {"robot"});
  for (const std::string& o : overrides) config::ApplyOverride(root, o);
  // File keys are already relative to the file that named them (or absolute).
  return ReadScenario(root, path, ".");
}

metrics::SummaryOptions SummaryOptionsFor(const plant::PlantSetup& plant) {
  metrics::SummaryOptions o;
  o.nu_r_m_s = plant.nu_r_m_s;
  for (const double s : plant.path.JointArcLengths()) o.joint_times_s.push_back(s / plant.nu_r_m_s);
  for (const model::PathSegment& seg : plant.path.segments()) {
    o.segment_kinds.push_back(std::holds_alternative<model::LineSegment>(seg) ? "line" : "arc");
  }
  // Past the table the path goes on straight: after a final arc that is one more joint.
  if (std::holds_alternative<model::ArcSegment>(plant.path.segments().back())) {
    o.joint_times_s.push_back(plant.path.length_m() / plant.nu_r_m_s);
    o.segment_kinds.push_back("line");
  }
  return o;
}

metrics::SampleRow MakeRow(const plant::GroundTruth& g, const control::ControllerOutput& out,
                           const plant::StepReport& applied) {
  metrics::SampleRow r;
  r.t = g.t_s;
  r.x = g.state.x_m;
  r.y = g.state.y_m;
  r.phi = g.state.phi_rad;
  r.xw = g.weld.x_m;
  r.yw = g.weld.y_m;
  r.l = g.state.l_m;
  r.v = g.v_m_s;
  r.w = g.omega_rad_s;
  r.w_rw = g.state.w_rw_rad_s;
  r.w_lw = g.state.w_lw_rad_s;
  r.e1 = g.errors.e1_m;
  r.e2 = g.errors.e2_m;
  r.e3 = g.errors.e3_rad;
  r.s1 = out.s1;
  r.s2 = out.s2;
  r.tau_r = applied.tau_nm(0);
  r.tau_l = applied.tau_nm(1);
  r.ldot = applied.torch_rate_m_s;
  r.v_weld = applied.v_weld_m_s;
  return r;
}

RunResult Run(const Scenario& s) {
  plant::PlantSimulator plant(s.plant);
  const control::SlidingModeController controller(s.controller, plant.model().robot());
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
    result.rows.push_back(MakeRow(truth, out, applied));
  }
  result.invalid_measurements = memory.rejected;
  return result;
}

}  // namespace wmr::sim
