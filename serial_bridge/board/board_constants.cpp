#include "board_constants.hpp"

#include <cmath>

namespace wmr::serial {

wmr_q24 ToQ24(double x) { return static_cast<wmr_q24>(std::lround(x * WMR_Q24_ONE)); }
double FromQ24(wmr_q24 x) { return static_cast<double>(x) / WMR_Q24_ONE; }

wmr_law_params LawParamsFor(const control::ControllerParams& params, const model::RobotParams& r,
                            const model::PotentiometerParams& pot) {
  const control::Gains& g = params.gains;
  const double dt = params.control_period_s;
  wmr_law_params p{};
  p.k1 = ToQ24(g.k1);
  p.k3 = ToQ24(g.k3);
  p.k22 = ToQ24(g.k22);
  p.p1 = ToQ24(g.p1);
  p.p2 = ToQ24(g.p2);
  p.q1 = ToQ24(g.q1);
  p.q2 = ToQ24(g.q2);
  p.inv_theta = ToQ24(1.0 / params.boundary_layer);
  p.use_sign = params.switching == control::Switching::kSign ? 1 : 0;
  p.nu_r = ToQ24(params.nu_r_m_s);
  p.r_half = ToQ24(r.r_m / 2.0);
  p.r_half_b = ToQ24(r.r_m / (2.0 * r.b_m));
  p.dt_over_r = ToQ24(dt / r.r_m);
  p.b_dt_over_r = ToQ24(r.b_m * dt / r.r_m);
  p.roller_radius = ToQ24(pot.roller_radius_m);
  p.linear_half_span = ToQ24(pot.linear_full_scale_m / 2.0);
  p.angle_half_span = ToQ24(pot.angle_full_scale_rad / 2.0);
  p.adc_max = static_cast<std::uint16_t>((1u << pot.adc_bits) - 1u);
  return p;
}

}  // namespace wmr::serial
