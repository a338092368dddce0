#pragma once
// The robot's rigid-body model: Table 1 parameters, the reduced dynamics (9)-(10) and the
// wheel/body velocity map (14). Pure: depends on Eigen alone, never allocates.

#include <Eigen/Core>

namespace wmr::model {

using Vec2 = Eigen::Vector2d;
using Mat2 = Eigen::Matrix2d;

/// Table 1 of the paper, SI units. The default member values are Table 1, for tests and
/// examples; configuration files must name every key (see services/config).
struct RobotParams {
  double b_m{0.105};          ///< distance from a driving wheel to the symmetry axis
  double r_m{0.025};          ///< driving wheel radius
  double d_m{0.01};           ///< geometric centre to mass centre
  double m_c_kg{16.9};        ///< body without the driving wheels
  double m_w_kg{0.3};         ///< each driving wheel with its motor
  double I_c_kg_m2{0.2081};   ///< body about the vertical axis through the mass centre
  double I_w_kg_m2{3.75e-4};  ///< each wheel with motor about the wheel axis
  double I_m_kg_m2{4.96e-4};  ///< each wheel with motor about a wheel diameter
};

/// The model derived from RobotParams. Immutable after construction, so one instance can be
/// shared by the plant, the controller and tests.
class RobotModel {
 public:
  /// Throws std::invalid_argument naming the parameter when one is non-finite or not positive
  /// (d_m may be zero).
  explicit RobotModel(const RobotParams& params);

  const RobotParams& params() const { return params_; }
  double mass() const { return mass_; }        ///< m = m_c + 2 m_w [kg]
  double inertia() const { return inertia_; }  ///< I = m_c d^2 + 2 m_w b^2 + I_c + 2 I_m [kg m^2]

  /// M̄ of (9): symmetric positive definite, constant [kg m^2].
  const Mat2& M() const { return M_; }
  const Mat2& M_inv() const { return M_inv_; }
  /// r² m_c d / (2 b): V̄(φ̇) = [0 g φ̇; −g φ̇ 0] with this g.
  double CoriolisGain() const { return coriolis_gain_; }
  /// V̄ of (9) at body yaw rate phi_dot [rad/s] (the printed V̄ lost the dot on φ).
  [[gnu::always_inline]] Mat2 V(double phi_dot_rad_s) const {
    const double k = coriolis_gain_ * phi_dot_rad_s;
    Mat2 v;
    v << 0.0, k, -k, 0.0;
    return v;
  }

  /// z = T [v, ω]^T, Eq. (14).
  const Mat2& T() const { return T_; }
  const Mat2& T_inv() const { return T_inv_; }
  /// [v, ω] from wheel speeds z = [ω_rw, ω_lw].
  [[gnu::always_inline]] Vec2 BodyVelocity(const Vec2& z_rad_s) const { return T_inv_ * z_rad_s; }
  /// Wheel speeds z from body velocity eta = [v, ω].
  Vec2 WheelSpeeds(const Vec2& eta) const { return T_ * eta; }

  /// Eq. (10) solved for ż with the matched disturbance τ_d = M̄ f of (11):
  /// ż = M̄⁻¹ (τ − V̄ z) − f. tau in N m, f in rad/s^2. Real-time safe. The plant's RK4 performs
  /// the same operations on plain doubles (plant::Step).
  [[gnu::always_inline]] Vec2 WheelAcceleration(const Vec2& z_rad_s, const Vec2& tau_nm,
                                                const Vec2& f) const {
    const double phi_dot = BodyVelocity(z_rad_s)(1);
    return M_inv_ * (tau_nm - V(phi_dot) * z_rad_s) - f;
  }

 private:
  RobotParams params_;
  double mass_;
  double inertia_;
  double coriolis_gain_;  // r^2 m_c d / (2 b)
  Mat2 M_;
  Mat2 M_inv_;
  Mat2 T_;
  Mat2 T_inv_;
};

}  // namespace wmr::model
