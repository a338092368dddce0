#include "wmr/plant/plant.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "wmr/model/validate.hpp"

namespace wmr::plant {

PlantModel::PlantModel(const PlantParams& params) : params_(params), robot_(params.robot) {
  model::Validate(params_.torch);
  model::RequirePositive("servo.bandwidth_rad_s", params_.servo.bandwidth_rad_s);
  model::RequirePositive("servo.max_torque_nm", params_.servo.max_torque_nm);
  model::RequireInRange("max_substep_s", params_.max_substep_s, 1e-6, 1e-3);
}

// AppliedTorque and Derivatives are the reference formulation, in Eigen; Step performs the same
// operations on plain doubles (ScalarDerivatives below).
Vec2 AppliedTorque(const PlantState& s, const PlantCommand& c, const PlantModel& m) {
  if (c.mode == CommandMode::kTorque) return c.tau_nm;
  const model::RobotModel& robot = m.robot();
  const Vec2 z{s.w_rw_rad_s, s.w_lw_rad_s};
  const double phi_dot = robot.BodyVelocity(z)(1);
  const Vec2 tau = robot.M() * (m.params().servo.bandwidth_rad_s * (c.wheel_speed_sp_rad_s - z)) +
                   robot.V(phi_dot) * z;
  const double lim = m.params().servo.max_torque_nm;
  return tau.cwiseMax(-lim).cwiseMin(lim);
}

PlantState Derivatives(const PlantState& s, const PlantCommand& c, const Vec2& f,
                       const PlantModel& m) {
  const model::RobotModel& robot = m.robot();
  const Vec2 z{s.w_rw_rad_s, s.w_lw_rad_s};
  const Vec2 eta = robot.BodyVelocity(z);  // (14): [v, ω]
  const Vec2 z_dot = robot.WheelAcceleration(z, AppliedTorque(s, c, m), f);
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

namespace {

// The RK4 of Step on plain doubles. It performs Derivatives() and Eigen's element-wise vector
// operations exactly: the same products and sums in the same order (a 2x2 product's two terms
// commute exactly in IEEE arithmetic; V̄'s zero entries are multiplied, not dropped, so the
// signs of zeros match), with no FMA on the x86-64 baseline and no fast-math. Eigen's State8
// went through memory between stages (store-forwarding stalls on every stage);
// PlantStepTest.MatchesTheEigenReferenceBitForBit checks this against the Eigen formulation.
struct Coefficients {
  double ti00, ti01, ti10, ti11;  // T⁻¹ of (14)
  double m00, m01, m10, m11;      // M̄
  double mi00, mi01, mi10, mi11;  // M̄⁻¹
  double coriolis_gain;
  double bandwidth, max_torque;
  bool torque_mode;
  double tau0, tau1;  // kTorque
  double sp0, sp1;    // kWheelSpeed
  double f0, f1;
  double torch_rate_cmd;
};

Coefficients CoefficientsOf(const PlantCommand& c, const Vec2& f, const PlantModel& m) {
  const model::RobotModel& r = m.robot();
  return {r.T_inv()(0, 0),
          r.T_inv()(0, 1),
          r.T_inv()(1, 0),
          r.T_inv()(1, 1),
          r.M()(0, 0),
          r.M()(0, 1),
          r.M()(1, 0),
          r.M()(1, 1),
          r.M_inv()(0, 0),
          r.M_inv()(0, 1),
          r.M_inv()(1, 0),
          r.M_inv()(1, 1),
          r.CoriolisGain(),
          m.params().servo.bandwidth_rad_s,
          m.params().servo.max_torque_nm,
          c.mode == CommandMode::kTorque,
          c.tau_nm(0),
          c.tau_nm(1),
          c.wheel_speed_sp_rad_s(0),
          c.wheel_speed_sp_rad_s(1),
          f(0),
          f(1),
          c.torch_rate_m_s};
}

[[gnu::always_inline]] inline PlantState ScalarDerivatives(const PlantState& s,
                                                           const Coefficients& k,
                                                           const model::TorchParams& torch) {
  const double z0 = s.w_rw_rad_s;
  const double z1 = s.w_lw_rad_s;
  const double v = k.ti00 * z0 + k.ti01 * z1;  // BodyVelocity
  const double w = k.ti10 * z0 + k.ti11 * z1;
  const double c = k.coriolis_gain * w;  // V(φ̇) = [0 c; -c 0]
  const double vz0 = 0.0 * z0 + c * z1;
  const double vz1 = -c * z0 + 0.0 * z1;
  double tau0 = k.tau0;
  double tau1 = k.tau1;
  if (!k.torque_mode) {  // AppliedTorque: M̄ (bandwidth (sp - z)) + V̄ z, clipped
    const double u0 = k.bandwidth * (k.sp0 - z0);
    const double u1 = k.bandwidth * (k.sp1 - z1);
    const double lim = k.max_torque;
    tau0 = std::min(std::max(k.m00 * u0 + k.m01 * u1 + vz0, -lim), lim);
    tau1 = std::min(std::max(k.m10 * u0 + k.m11 * u1 + vz1, -lim), lim);
  }
  const double a0 = tau0 - vz0;  // WheelAcceleration: M̄⁻¹ (τ − V̄ z) − f
  const double a1 = tau1 - vz1;
  PlantState d;
  d.x_m = v * std::cos(s.phi_rad);
  d.y_m = v * std::sin(s.phi_rad);
  d.phi_rad = w;
  d.w_rw_rad_s = (k.mi00 * a0 + k.mi01 * a1) - k.f0;
  d.w_lw_rad_s = (k.mi10 * a0 + k.mi11 * a1) - k.f1;
  d.l_m = model::TorchRate(s.l_m, k.torch_rate_cmd, torch);
  d.theta_rw_rad = z0;
  d.theta_lw_rad = z1;
  return d;
}

// x + a k, element-wise.
[[gnu::always_inline]] inline PlantState Stage(const PlantState& x, double a, const PlantState& k) {
  return {x.x_m + a * k.x_m,
          x.y_m + a * k.y_m,
          x.phi_rad + a * k.phi_rad,
          x.w_rw_rad_s + a * k.w_rw_rad_s,
          x.w_lw_rad_s + a * k.w_lw_rad_s,
          x.l_m + a * k.l_m,
          x.theta_rw_rad + a * k.theta_rw_rad,
          x.theta_lw_rad + a * k.theta_lw_rad};
}

// x + c ((k1 + 2 k2) + 2 k3) + k4), element-wise: Eigen's x += c * (k1 + 2.0 * k2 + 2.0 * k3 + k4).
[[gnu::always_inline]] inline double Combine(double x, double c, double k1, double k2, double k3,
                                             double k4) {
  return x + c * (((k1 + 2.0 * k2) + 2.0 * k3) + k4);
}

}  // namespace

PlantState Step(const PlantState& state, const PlantCommand& command, const Vec2& f,
                const PlantModel& m, double dt) {
  assert(IsFinite(command));
  const double max_h = m.params().max_substep_s;
  const int n = std::max(1, static_cast<int>(std::ceil(dt / max_h - 1e-9)));
  const double h = dt / n;
  const double half_h = 0.5 * h;
  const double sixth_h = h / 6.0;
  const Coefficients k = CoefficientsOf(command, f, m);
  const model::TorchParams& torch = m.params().torch;
  PlantState x = state;
  for (int i = 0; i < n; ++i) {
    const PlantState k1 = ScalarDerivatives(x, k, torch);
    const PlantState k2 = ScalarDerivatives(Stage(x, half_h, k1), k, torch);
    const PlantState k3 = ScalarDerivatives(Stage(x, half_h, k2), k, torch);
    const PlantState k4 = ScalarDerivatives(Stage(x, h, k3), k, torch);
    x = {Combine(x.x_m, sixth_h, k1.x_m, k2.x_m, k3.x_m, k4.x_m),
         Combine(x.y_m, sixth_h, k1.y_m, k2.y_m, k3.y_m, k4.y_m),
         Combine(x.phi_rad, sixth_h, k1.phi_rad, k2.phi_rad, k3.phi_rad, k4.phi_rad),
         Combine(x.w_rw_rad_s, sixth_h, k1.w_rw_rad_s, k2.w_rw_rad_s, k3.w_rw_rad_s, k4.w_rw_rad_s),
         Combine(x.w_lw_rad_s, sixth_h, k1.w_lw_rad_s, k2.w_lw_rad_s, k3.w_lw_rad_s, k4.w_lw_rad_s),
         Combine(x.l_m, sixth_h, k1.l_m, k2.l_m, k3.l_m, k4.l_m),
         Combine(x.theta_rw_rad, sixth_h, k1.theta_rw_rad, k2.theta_rw_rad, k3.theta_rw_rad,
                 k4.theta_rw_rad),
         Combine(x.theta_lw_rad, sixth_h, k1.theta_lw_rad, k2.theta_lw_rad, k3.theta_lw_rad,
                 k4.theta_lw_rad)};
  }
  x.l_m = std::clamp(x.l_m, torch.l_min_m, torch.l_max_m);
  return x;
}

}  // namespace wmr::plant
