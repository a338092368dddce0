#include "wmr/scoring/rows.hpp"

#include <variant>

namespace wmr::scoring {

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

metrics::SampleRow MakeRow(const plant::GroundTruth& g, double s1, double s2,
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
  r.s1 = s1;
  r.s2 = s2;
  r.tau_r = applied.tau_nm(0);
  r.tau_l = applied.tau_nm(1);
  r.ldot = applied.torch_rate_m_s;
  r.v_weld = applied.v_weld_m_s;
  return r;
}

}  // namespace wmr::scoring
