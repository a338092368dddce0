#include "wmr/model/geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace wmr::model {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(Geometry, PaperInitialWeldingPoint) {
  // Table 1: W = (0.270, 0.390), φ = 15°, l = 0.20 m.
  const Pose2 weld{0.270, 0.390, 15.0 * kDeg};
  const Pose2 centre = CentreFromWeldingPoint(weld, 0.20);
  const Pose2 back = WeldingPoint(centre, 0.20);
  EXPECT_NEAR(back.x_m, 0.270, 1e-15);
  EXPECT_NEAR(back.y_m, 0.390, 1e-15);
  const TrackingErrors e = ComputeErrors({0.280, 0.400, 0.0}, weld);
  EXPECT_NEAR(e.e1_m, std::cos(15 * kDeg) * 0.01 + std::sin(15 * kDeg) * 0.01, 1e-15);
  EXPECT_NEAR(e.e2_m, -std::sin(15 * kDeg) * 0.01 + std::cos(15 * kDeg) * 0.01, 1e-15);
  EXPECT_NEAR(e.e3_rad, -15.0 * kDeg, 1e-15);
}

TEST(Geometry, WrapAngle) {
  EXPECT_NEAR(WrapAngle(3.0 * std::numbers::pi), std::numbers::pi, 1e-12);
  EXPECT_NEAR(WrapAngle(-std::numbers::pi), std::numbers::pi, 1e-12);
  EXPECT_NEAR(WrapAngle(0.1 - 4.0 * std::numbers::pi), 0.1, 1e-12);
}

// State of the error kinematics: robot pose, torch, reference point; all move with constant
// inputs, so each can be advanced in closed form for a finite-difference check of (19).
struct ErrorWorld {
  Pose2 centre;
  double l, v, w, l_dot;
  Pose2 ref;
  double nu_r, w_r;

  ErrorWorld At(double h) const {
    ErrorWorld o = *this;
    // Unicycle with constant v, ω (exact arc), torch with constant rate, reference on an arc.
    auto arc = [h](Pose2 p, double speed, double yaw_rate) {
      const double phi1 = p.phi_rad + yaw_rate * h;
      if (std::abs(yaw_rate) < 1e-12) {
        p.x_m += speed * h * std::cos(p.phi_rad);
        p.y_m += speed * h * std::sin(p.phi_rad);
      } else {
        p.x_m += speed / yaw_rate * (std::sin(phi1) - std::sin(p.phi_rad));
        p.y_m -= speed / yaw_rate * (std::cos(phi1) - std::cos(p.phi_rad));
      }
      p.phi_rad = phi1;
      return p;
    };
    o.centre = arc(centre, v, w);
    o.ref = arc(ref, nu_r, w_r);
    o.l = l + l_dot * h;
    return o;
  }
  TrackingErrors Errors() const { return ComputeErrors(ref, WeldingPoint(centre, l)); }
};

TEST(Geometry, ErrorRatesMatchFiniteDifferences) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const ErrorWorld world{{0.3 * u(rng), 0.3 * u(rng), u(rng)},
                           0.2 + 0.05 * u(rng),
                           0.05 * u(rng),
                           0.5 * u(rng),
                           0.02 * u(rng),
                           {0.3 + 0.02 * u(rng), 0.4 + 0.02 * u(rng), u(rng)},
                           0.0075,
                           0.03 * u(rng)};
    const double h = 1e-6;
    const TrackingErrors ep = world.At(h).Errors();
    const TrackingErrors em = world.At(-h).Errors();
    const ErrorRates rates = ComputeErrorRates(world.Errors(), world.v, world.w, world.l,
                                               world.l_dot, world.nu_r, world.w_r);
    EXPECT_NEAR(rates.e1_dot_m_s, (ep.e1_m - em.e1_m) / (2 * h), 1e-8);
    EXPECT_NEAR(rates.e2_dot_m_s, (ep.e2_m - em.e2_m) / (2 * h), 1e-8);
    EXPECT_NEAR(rates.e3_dot_rad_s, WrapAngle(ep.e3_rad - em.e3_rad) / (2 * h), 1e-8);
  }
}

TEST(Geometry, WeldingPointVelocityMatchesFiniteDifference) {
  const ErrorWorld world{{0.1, 0.2, 0.7}, 0.2, 0.01, 0.3, 0.004, {}, 0.0, 0.0};
  const double h = 1e-6;
  const Pose2 wp = WeldingPoint(world.At(h).centre, world.At(h).l);
  const Pose2 wm = WeldingPoint(world.At(-h).centre, world.At(-h).l);
  const PlanarVelocity vel = WeldingPointVelocity(0.7, 0.01, 0.3, 0.2, 0.004);
  EXPECT_NEAR(vel.x_m_s, (wp.x_m - wm.x_m) / (2 * h), 1e-9);
  EXPECT_NEAR(vel.y_m_s, (wp.y_m - wm.y_m) / (2 * h), 1e-9);
  EXPECT_NEAR(WeldingPointSpeed(0.01, 0.3, 0.2, 0.004), std::hypot(vel.x_m_s, vel.y_m_s), 1e-15);
}

}  // namespace
}  // namespace wmr::model
