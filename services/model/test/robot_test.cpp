#include "wmr/model/robot.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace wmr::model {
namespace {

TEST(RobotModel, MassMatrixIsSymmetricPositiveDefinite) {
  const RobotModel model{RobotParams{}};
  EXPECT_DOUBLE_EQ(model.M()(0, 1), model.M()(1, 0));
  const Eigen::SelfAdjointEigenSolver<Mat2> eig(model.M());
  EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
}

TEST(RobotModel, DerivedQuantitiesMatchTable1) {
  const RobotModel model{RobotParams{}};
  EXPECT_NEAR(model.mass(), 17.5, 1e-12);
  // I = 16.9·0.01² + 2·0.3·0.105² + 0.2081 + 2·4.96e-4
  EXPECT_NEAR(model.inertia(), 0.00169 + 0.006615 + 0.2081 + 0.000992, 1e-12);
}

TEST(RobotModel, WheelMapIsEq14AndInverts) {
  const RobotModel model{RobotParams{}};
  const Vec2 eta{0.0075, 0.1};
  const Vec2 z = model.WheelSpeeds(eta);
  EXPECT_NEAR(z(0), (0.0075 + 0.105 * 0.1) / 0.025, 1e-12);
  EXPECT_NEAR(z(1), (0.0075 - 0.105 * 0.1) / 0.025, 1e-12);
  EXPECT_TRUE(model.BodyVelocity(z).isApprox(eta, 1e-14));
}

// The reduced model agrees with the Lagrangian form of MODEL.md:
// m v̇ − m_c d ω² = (τ_r + τ_l)/r and I ω̇ + m_c d v ω = b (τ_r − τ_l)/r, plus wheel inertias.
TEST(RobotModel, DynamicsAgreeWithReducedLagrangianModel) {
  const RobotParams p{};
  const RobotModel model{p};
  const Vec2 eta{0.05, 0.3};
  const Vec2 z = model.WheelSpeeds(eta);
  const Vec2 tau{0.2, -0.1};
  const Vec2 z_dot = model.WheelAcceleration(z, tau, Vec2::Zero());
  const Vec2 eta_dot = model.BodyVelocity(z_dot);
  const double m = model.mass();
  const double I = model.inertia();
  const double r = p.r_m;
  const double b = p.b_m;
  // Wheel inertias add I_w/r² to the translational and I_w b²/r² to the rotational inertia per
  // wheel, i.e. (m + 2 I_w/r²) v̇ and (I + 2 I_w b²/r²) ω̇.
  const double m_eff = m + 2.0 * p.I_w_kg_m2 / (r * r);
  const double I_eff = I + 2.0 * p.I_w_kg_m2 * b * b / (r * r);
  const double v_dot = ((tau(0) + tau(1)) / r + p.m_c_kg * p.d_m * eta(1) * eta(1)) / m_eff;
  const double w_dot = (b * (tau(0) - tau(1)) / r - p.m_c_kg * p.d_m * eta(0) * eta(1)) / I_eff;
  EXPECT_NEAR(eta_dot(0), v_dot, 1e-12);
  EXPECT_NEAR(eta_dot(1), w_dot, 1e-12);
}

TEST(RobotModel, MatchedDisturbanceSubtractsFromAcceleration) {
  const RobotModel model{RobotParams{}};
  const Vec2 z{1.0, 2.0};
  const Vec2 tau{0.1, 0.2};
  const Vec2 f{0.3, -0.4};
  EXPECT_TRUE((model.WheelAcceleration(z, tau, Vec2::Zero()) - model.WheelAcceleration(z, tau, f))
                  .isApprox(f, 1e-12));
}

TEST(RobotModel, RejectsBadParametersByName) {
  RobotParams p{};
  p.b_m = -0.1;
  try {
    RobotModel model{p};
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("b_m = -0.1"), std::string::npos) << e.what();
  }
  p = RobotParams{};
  p.I_c_kg_m2 = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(RobotModel{p}, std::invalid_argument);
}

}  // namespace
}  // namespace wmr::model
