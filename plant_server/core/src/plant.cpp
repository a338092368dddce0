#include "wmr/plant/plant.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "wmr/model/validate.hpp"

namespace wmr::plant {
namespace {

using State8 = Eigen::Matrix<double, 8, 1>;

State8 Pack(const PlantState& s) {
  State8 v;
  v << s.x_m, s.y_m, s.phi_rad, s.w_rw_rad_s, s.w_lw_rad_s, s.l_m, s.theta_rw_rad, s.theta_lw_rad;
  return v;
}

PlantState Unpack(const State8& v) { return {v(0), v(1), v(2), v(3), v(4), v(5), v(6), v(7)}; }

// The public functions below are these, inlined where Step calls them (four derivatives per RK4
// sub-step, 40 per 10 ms cycle): the same operations in the same order, so the same bits.
[[gnu::always_inline]] inline Vec2 AppliedTorqueImpl(const PlantState& s, const PlantCommand& c,
                                                     const PlantModel& m) {
  if (c.mode == CommandMode::kTorque) return c.tau_nm;
  const model::RobotModel& robot = m.robot();
  const Vec2 z{s.w_rw_rad_s, s.w_lw_rad_s};
  const double phi_dot = robot.BodyVelocity(z)(1);
  const Vec2 tau = robot.M() * (m.params().servo.bandwidth_rad_s * (c.wheel_speed_sp_rad_s - z)) +
                   robot.V(phi_dot) * z;
  const double lim = m.params().servo.max_torque_nm;
  return tau.cwiseMax(-lim).cwiseMin(lim);
}

[[gnu::always_inline]] inline PlantState DerivativesImpl(const PlantState& s, const PlantCommand& c,
                                                         const Vec2& f, const PlantModel& m) {
  const model::RobotModel& robot = m.robot();
  const Vec2 z{s.w_rw_rad_s, s.w_lw_rad_s};
  const Vec2 eta = robot.BodyVelocity(z);  // (14): [v, ω]
  const Vec2 z_dot = robot.WheelAcceleration(z, AppliedTorqueImpl(s, c, m), f);
  PlantState d;
  d.x_m = eta(0) * std::cos(s.phi_rad);  // (13)
  d.y_m = eta(0) * std::sin(s.phi_rad);
  d.phi_rad = eta(1);
  d.w_rw_rad_s = z_dot(0);
  d.w_lw_rad_s = z_dot(1);
  d.l_m = model::TorchRate(s.l_m, c.torch_rate_m_s, m.params().torch);
  d.theta_rw_rad = z(0);
  d.theta_lw_rad = z(1);
  return d;
}

}  // namespace

PlantModel::PlantModel(const PlantParams& params) : params_(params), robot_(params.robot) {
  model::Validate(params_.torch);
  model::RequirePositive("servo.bandwidth_rad_s", params_.servo.bandwidth_rad_s);
  model::RequirePositive("servo.max_torque_nm", params_.servo.max_torque_nm);
  model::RequireInRange("max_substep_s", params_.max_substep_s, 1e-6, 1e-3);
}

Vec2 AppliedTorque(const PlantState& s, const PlantCommand& c, const PlantModel& m) {
  return AppliedTorqueImpl(s, c, m);
}

PlantState Derivatives(const PlantState& s, const PlantCommand& c, const Vec2& f,
                       const PlantModel& m) {
  return DerivativesImpl(s, c, f, m);
}

PlantState Step(const PlantState& state, const PlantCommand& command, const Vec2& f,
                const PlantModel& m, double dt) {
  assert(IsFinite(command));
  const double max_h = m.params().max_substep_s;
  const int n = std::max(1, static_cast<int>(std::ceil(dt / max_h - 1e-9)));
  const double h = dt / n;
  const auto deriv = [&](const State8& x) __attribute__((always_inline)) {
    return Pack(DerivativesImpl(Unpack(x), command, f, m));
  };
  State8 x = Pack(state);
  for (int i = 0; i < n; ++i) {
    const State8 k1 = deriv(x);
    const State8 k2 = deriv(x + 0.5 * h * k1);
    const State8 k3 = deriv(x + 0.5 * h * k2);
    const State8 k4 = deriv(x + h * k3);
    x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  PlantState out = Unpack(x);
  out.l_m = std::clamp(out.l_m, m.params().torch.l_min_m, m.params().torch.l_max_m);
  return out;
}

}  // namespace wmr::plant
