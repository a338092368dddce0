#include "wmr/model/geometry.hpp"

#include <cmath>
#include <numbers>

namespace wmr::model {

double WrapAngle(double a) {
  constexpr double kPi = std::numbers::pi;
  a = std::remainder(a, 2.0 * kPi);  // in [-π, π]
  return a <= -kPi ? a + 2.0 * kPi : a;
}

Pose2 WeldingPoint(const Pose2& c, double l) {
  return {c.x_m - l * std::sin(c.phi_rad), c.y_m + l * std::cos(c.phi_rad), c.phi_rad};
}

Pose2 CentreFromWeldingPoint(const Pose2& w, double l) {
  return {w.x_m + l * std::sin(w.phi_rad), w.y_m - l * std::cos(w.phi_rad), w.phi_rad};
}

PlanarVelocity WeldingPointVelocity(double phi, double v, double omega, double l, double l_dot) {
  const double along = v - l * omega;
  const double c = std::cos(phi);
  const double s = std::sin(phi);
  return {along * c - l_dot * s, along * s + l_dot * c};
}

double WeldingPointSpeed(double v, double omega, double l, double l_dot) {
  return std::hypot(v - l * omega, l_dot);
}

TrackingErrors ComputeErrors(const Pose2& r, const Pose2& w) {
  const double dx = r.x_m - w.x_m;
  const double dy = r.y_m - w.y_m;
  const double c = std::cos(w.phi_rad);
  const double s = std::sin(w.phi_rad);
  return {c * dx + s * dy, -s * dx + c * dy, WrapAngle(r.phi_rad - w.phi_rad)};
}

ErrorRates ComputeErrorRates(const TrackingErrors& e, double v, double omega, double l,
                             double l_dot, double nu_r, double omega_r) {
  return {-v + (e.e2_m + l) * omega + nu_r * std::cos(e.e3_rad),
          -e.e1_m * omega + nu_r * std::sin(e.e3_rad) - l_dot, omega_r - omega};
}

}  // namespace wmr::model
