#include "wmr/control/sliding_mode.hpp"

#include <algorithm>
#include <cmath>

#include "wmr/model/validate.hpp"

namespace wmr::control {
namespace {

double Sgn(double x) { return static_cast<double>((x > 0.0) - (x < 0.0)); }

bool AllFinite(const model::Measurement& m) {
  return std::isfinite(m.errors.e1_m) && std::isfinite(m.errors.e2_m) &&
         std::isfinite(m.errors.e3_rad) && std::isfinite(m.w_rw_rad_s) &&
         std::isfinite(m.w_lw_rad_s) && std::isfinite(m.l_m) && std::isfinite(m.omega_r_rad_s);
}

}  // namespace

ControllerParams PaperParams(Law law, Switching switching) {
  ControllerParams p;
  p.law = law;
  p.switching = switching;
  if (law == Law::kControllableTorch) {
    p.gains = {.k1 = 1.85, .k3 = 5.0, .k22 = 2.0, .p1 = 1.0, .p2 = 2.0, .q1 = 10.0, .q2 = 1.0};
  } else {
    p.gains = {.k1 = 0.5, .k2 = 0.5, .k3 = 0.7, .p1 = 0.6, .p2 = 2.0, .q1 = 10.0, .q2 = 0.35};
    if (law == Law::kFixedTorchE2) {
      p.gains.k2 = 0.0;
      p.gains.k4 = 16.0;
    }
  }
  return p;
}

double SwitchingFunction(double s, Switching switching, double theta) {
  if (switching == Switching::kSign) return Sgn(s);
  return std::clamp(s / theta, -1.0, 1.0);
}

SlidingModeController::SlidingModeController(const ControllerParams& params,
                                             const model::RobotModel& robot)
    : params_(params), robot_(robot) {
  const Gains& g = params_.gains;
  model::RequireNonNegative("gains.k1", g.k1);
  model::RequireNonNegative("gains.k2", g.k2);
  model::RequireNonNegative("gains.k3", g.k3);
  model::RequireNonNegative("gains.k4", g.k4);
  model::RequireNonNegative("gains.k22", g.k22);
  model::RequireNonNegative("gains.p1", g.p1);
  model::RequireNonNegative("gains.p2", g.p2);
  model::RequireNonNegative("gains.q1", g.q1);
  model::RequireNonNegative("gains.q2", g.q2);
  if (params_.switching == Switching::kSaturation) {
    model::RequirePositive("boundary_layer", params_.boundary_layer);
  }
  model::RequirePositive("nu_r_m_s", params_.nu_r_m_s);
  model::RequirePositive("control_period_s", params_.control_period_s);
}

ControllerOutput SlidingModeController::Update(const model::Measurement& m,
                                               ControllerMemory& memory) const {
  ++memory.cycles;
  ControllerOutput out;
  if (!AllFinite(m)) {
    ++memory.rejected;
    out.status = Status::kInvalidMeasurement;
    out.command = model::SafeCommand();
    return out;
  }
  const Gains& g = params_.gains;
  const Law law = params_.law;
  const double nu = params_.nu_r_m_s;
  const auto sw = [this](double s) {
    return SwitchingFunction(s, params_.switching, params_.boundary_layer);
  };

  const model::Vec2 z{m.w_rw_rad_s, m.w_lw_rad_s};
  const model::Vec2 eta = robot_.BodyVelocity(z);
  const double v = eta(0);
  const double w = eta(1);
  const double e1 = m.errors.e1_m;
  const double e2 = m.errors.e2_m;
  const double e3 = m.errors.e3_rad;
  const double l = m.l_m;

  // (37): l̇ = ν_r sin e3 + k22 e2 − e1 ω, which gives ė2 = −k22 e2.
  const double l_dot =
      law == Law::kControllableTorch ? nu * std::sin(e3) + g.k22 * e2 - e1 * w : 0.0;
  const model::ErrorRates rates =
      model::ComputeErrorRates(m.errors, v, w, l, l_dot, nu, m.omega_r_rad_s);
  const double e1d = rates.e1_dot_m_s;
  const double e2d = rates.e2_dot_m_s;
  const double e3d = rates.e3_dot_rad_s;

  // Sliding surfaces (21), (33), and s2 + k4 e2 for the e2-correcting fixed-torch law.
  double s1 = e1d + g.k1 * e1;
  if (law == Law::kFixedTorch) s1 += g.k2 * Sgn(e1) * std::abs(e2);
  double s2 = e3d + g.k3 * e3;
  if (law == Law::kFixedTorchE2) s2 += g.k4 * e2;

  // u2 first: u1 needs ω̇, estimated as ω̇_r + u2 with ω̇_r = 0 (MODEL.md).
  const bool printed = params_.printed_variant;
  double u2 = g.q2 * s2 + g.p2 * sw(s2);
  u2 += (printed && law == Law::kControllableTorch) ? g.k3 * e3 : g.k3 * e3d;
  if (law == Law::kFixedTorchE2) u2 += g.k4 * e2d;
  const double w_dot = u2;

  // ė2 + l̇ = ν_r sin e3 − e1 ω in both torch cases.
  double u1 = g.q1 * s1 + g.p1 * sw(s1) + (nu * std::sin(e3) - e1 * w) * w + (e2 + l) * w_dot -
              nu * e3d * std::sin(e3) + g.k1 * e1d;
  if (law == Law::kFixedTorch) {
    u1 += printed ? g.k2 * Sgn(e1) * std::abs(e2d) : g.k2 * Sgn(e1) * Sgn(e2) * e2d;
  }

  // Computed torque (23): τ = M̄ T (η̇_r + u) + V̄ z, η̇_r = [0, ω̇_r] = 0.
  const model::Vec2 z_dot_desired = robot_.T() * model::Vec2{u1, u2};
  out.command.mode = params_.output;
  out.command.tau_nm = robot_.M() * z_dot_desired + robot_.V(w) * z;
  out.command.wheel_speed_sp_rad_s = z + z_dot_desired * params_.control_period_s;
  out.command.torch_rate_m_s = l_dot;
  out.s1 = s1;
  out.s2 = s2;
  out.u1 = u1;
  out.u2 = u2;
  out.rates = rates;
  return out;
}

}  // namespace wmr::control
