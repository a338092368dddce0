#pragma once
// Planar poses, the welding point (15)-(16), the tracking errors (18) and their rates (19).
// Pure functions, SI units, real-time safe.

namespace wmr::model {

/// A planar pose in the world frame W: position [m] and heading [rad].
struct Pose2 {
  double x_m{0.0};
  double y_m{0.0};
  double phi_rad{0.0};
};

/// Wraps an angle to (-π, π].
double WrapAngle(double angle_rad);

/// Eq. (15): the welding point W at the end of a torch of length l, perpendicular to the heading
/// and to the left of the robot centre C: x_w = x − l sin φ, y_w = y + l cos φ, φ_w = φ.
Pose2 WeldingPoint(const Pose2& centre, double l_m);

/// The inverse of (15): the robot centre that puts the welding point at `weld`.
Pose2 CentreFromWeldingPoint(const Pose2& weld, double l_m);

/// Velocity of the welding point in W, from (16) corrected: ẋ_w = (v − lω) cos φ − l̇ sin φ,
/// ẏ_w = (v − lω) sin φ + l̇ cos φ.
struct PlanarVelocity {
  double x_m_s{0.0};
  double y_m_s{0.0};
};
PlanarVelocity WeldingPointVelocity(double phi_rad, double v_m_s, double omega_rad_s, double l_m,
                                    double l_dot_m_s);

/// Speed of the welding point: √((v − lω)² + l̇²) [m/s].
double WeldingPointSpeed(double v_m_s, double omega_rad_s, double l_m, double l_dot_m_s);

/// Tracking errors (18): the reference point R seen from the welding point W in the robot frame,
/// e1 along the heading, e2 to the left [m]; e3 = φ_r − φ wrapped to (-π, π] [rad].
struct TrackingErrors {
  double e1_m{0.0};
  double e2_m{0.0};
  double e3_rad{0.0};
};
TrackingErrors ComputeErrors(const Pose2& reference, const Pose2& weld);

/// Error rates (19), with the paper's misprint "− l" read as "− l̇":
/// ė1 = −v + (e2 + l) ω + ν_r cos e3, ė2 = −e1 ω + ν_r sin e3 − l̇, ė3 = ω_r − ω.
struct ErrorRates {
  double e1_dot_m_s{0.0};
  double e2_dot_m_s{0.0};
  double e3_dot_rad_s{0.0};
};
ErrorRates ComputeErrorRates(const TrackingErrors& e, double v_m_s, double omega_rad_s, double l_m,
                             double l_dot_m_s, double nu_r_m_s, double omega_r_rad_s);

}  // namespace wmr::model
