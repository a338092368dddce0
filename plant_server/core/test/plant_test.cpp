#include "wmr/plant/plant.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "wmr/plant/plant_simulator.hpp"

namespace wmr::plant {
namespace {

PlantModel PaperModel() { return PlantModel{PlantParams{}}; }

PlantState Moving() { return {0.1, 0.2, 0.3, 0.4, 0.1, 0.2, 0.0, 0.0}; }

PlantCommand Torque(double r, double l, double ldot = 0.0) {
  PlantCommand c;
  c.tau_nm = {r, l};
  c.torch_rate_m_s = ldot;
  return c;
}

// RK4 is fourth order: halving the sub-step divides the error by about 16. A stiff speed servo
// (hλ = 0.5 at 1 ms) makes the truncation error visible above round-off.
TEST(PlantStep, IntegratorConvergesAsTheStepShrinks) {
  const PlantState s0 = Moving();
  PlantCommand c;
  c.mode = CommandMode::kWheelSpeed;
  c.wheel_speed_sp_rad_s = {1.0, -0.5};
  c.torch_rate_m_s = 0.003;
  const Vec2 f{0.2, -0.3};
  auto run = [&](double h) {
    PlantParams p{};
    p.max_substep_s = h;
    p.servo.bandwidth_rad_s = 500.0;
    p.servo.max_torque_nm = 100.0;
    return Step(s0, c, f, PlantModel{p}, 0.02);
  };
  const PlantState ref = run(1e-5);
  auto err = [&](const PlantState& s) {
    return std::abs(s.w_rw_rad_s - ref.w_rw_rad_s) + std::abs(s.w_lw_rad_s - ref.w_lw_rad_s);
  };
  const double e1 = err(run(1e-3));
  const double e2 = err(run(5e-4));
  EXPECT_GT(e1, 1e-9);
  EXPECT_GT(e1 / e2, 12.0);
  EXPECT_LT(e1 / e2, 20.0);
}

// The no-slip constraints (3) along a simulated trajectory, checked on finite differences of the
// stored trajectory (an error in the kinematics would break them at O(1)).
TEST(PlantStep, NoSlipConstraintsHoldAlongATrajectory) {
  const PlantModel m = PaperModel();
  const double b = m.params().robot.b_m;
  const double r = m.params().robot.r_m;
  PlantState s = Moving();
  const double h = 1e-3;
  // A slowly varying torque: a jump would put a kink in the acceleration that the central
  // difference below cannot see through.
  auto torque = [](int k) { return Torque(0.05 * std::cos(0.01 * k), -0.03); };
  PlantState prev = s;
  s = Step(s, torque(0), Vec2::Zero(), m, h);
  for (int k = 1; k < 500; ++k) {
    const PlantState next = Step(s, torque(k), Vec2::Zero(), m, h);
    const double xd = (next.x_m - prev.x_m) / (2 * h);
    const double yd = (next.y_m - prev.y_m) / (2 * h);
    const double phid = (next.phi_rad - prev.phi_rad) / (2 * h);
    ASSERT_NEAR(yd * std::cos(s.phi_rad) - xd * std::sin(s.phi_rad), 0.0, 1e-6);
    ASSERT_NEAR(xd * std::cos(s.phi_rad) + yd * std::sin(s.phi_rad) + b * phid, r * s.w_rw_rad_s,
                1e-6);
    ASSERT_NEAR(xd * std::cos(s.phi_rad) + yd * std::sin(s.phi_rad) - b * phid, r * s.w_lw_rad_s,
                1e-6);
    prev = s;
    s = next;
  }
  // Integrated form: the heading change is r (θ_rw − θ_lw) / (2b).
  EXPECT_NEAR(s.phi_rad - Moving().phi_rad, r * (s.theta_rw_rad - s.theta_lw_rad) / (2 * b), 1e-9);
}

TEST(PlantStep, TorchRespectsRateAndTravelLimits) {
  const PlantModel m = PaperModel();
  PlantState s = Moving();
  s = Step(s, Torque(0, 0, 10.0), Vec2::Zero(), m, 0.01);
  EXPECT_NEAR(s.l_m, 0.2 + 0.01 * m.params().torch.max_rate_m_s, 1e-12);
  for (int i = 0; i < 1000; ++i) s = Step(s, Torque(0, 0, 10.0), Vec2::Zero(), m, 0.01);
  EXPECT_DOUBLE_EQ(s.l_m, m.params().torch.l_max_m);
}

// Step integrates on plain doubles; this is the same RK4 written in Eigen over the public
// Derivatives() (Step's own formulation until it was rewritten for speed). Every bit must agree,
// or the recordings and every figure derived from them would change.
PlantState ReferenceStep(const PlantState& state, const PlantCommand& command, const Vec2& f,
                         const PlantModel& m, double dt) {
  using State8 = Eigen::Matrix<double, 8, 1>;
  const auto pack = [](const PlantState& s) {
    State8 v;
    v << s.x_m, s.y_m, s.phi_rad, s.w_rw_rad_s, s.w_lw_rad_s, s.l_m, s.theta_rw_rad, s.theta_lw_rad;
    return v;
  };
  const auto deriv = [&](const State8& v) {
    const PlantState s{v(0), v(1), v(2), v(3), v(4), v(5), v(6), v(7)};
    return pack(Derivatives(s, command, f, m));
  };
  const int n = std::max(1, static_cast<int>(std::ceil(dt / m.params().max_substep_s - 1e-9)));
  const double h = dt / n;
  State8 x = pack(state);
  for (int i = 0; i < n; ++i) {
    const State8 k1 = deriv(x);
    const State8 k2 = deriv(x + 0.5 * h * k1);
    const State8 k3 = deriv(x + 0.5 * h * k2);
    const State8 k4 = deriv(x + h * k3);
    x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  PlantState out{x(0), x(1), x(2), x(3), x(4), x(5), x(6), x(7)};
  out.l_m = std::clamp(out.l_m, m.params().torch.l_min_m, m.params().torch.l_max_m);
  return out;
}

bool SameBits(const PlantState& a, const PlantState& b) {
  return std::memcmp(&a, &b, sizeof(PlantState)) == 0;
}

// Random states and commands in both modes, torque saturation and the slider at its travel
// limits included, over several step lengths (one to many sub-steps).
TEST(PlantStep, MatchesTheEigenReferenceBitForBit) {
  std::mt19937_64 rng(20261218);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  PlantParams p{};
  p.servo.max_torque_nm = 0.5;  // reached by the servo law below: the clip is exercised
  const PlantModel m{p};
  int saturated = 0;
  int at_limit = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    PlantState s{u(rng), u(rng), 3.0 * u(rng), 20.0 * u(rng), 20.0 * u(rng), 0.2 + 0.1 * u(rng),
                 u(rng), u(rng)};
    if (trial % 7 == 0) s.l_m = trial % 2 ? p.torch.l_max_m : p.torch.l_min_m;
    PlantCommand c;
    c.mode = trial % 2 ? CommandMode::kTorque : CommandMode::kWheelSpeed;
    c.tau_nm = {2.0 * u(rng), 2.0 * u(rng)};
    c.wheel_speed_sp_rad_s = {20.0 * u(rng), 20.0 * u(rng)};
    c.torch_rate_m_s = 0.1 * u(rng);
    const Vec2 f{0.5 * u(rng), 0.5 * u(rng)};
    const double dt = std::array{0.01, 0.0005, 0.0037, 0.02}[trial % 4];
    if (c.mode == CommandMode::kWheelSpeed &&
        AppliedTorque(s, c, m).cwiseAbs().maxCoeff() == p.servo.max_torque_nm)
      ++saturated;
    if (s.l_m == p.torch.l_min_m || s.l_m == p.torch.l_max_m) ++at_limit;
    const PlantState got = Step(s, c, f, m, dt);
    const PlantState want = ReferenceStep(s, c, f, m, dt);
    ASSERT_TRUE(SameBits(got, want)) << "trial " << trial << ": x " << got.x_m << " vs " << want.x_m
                                     << ", w_rw " << got.w_rw_rad_s << " vs " << want.w_rw_rad_s;
  }
  EXPECT_GT(saturated, 100);  // the clip was taken, not only the linear servo law
  EXPECT_GT(at_limit, 100);
}

TEST(PlantStep, SpeedServoTracksSetPoint) {
  const PlantModel m = PaperModel();
  PlantState s = Moving();
  PlantCommand c;
  c.mode = CommandMode::kWheelSpeed;
  c.wheel_speed_sp_rad_s = {0.5, 0.2};
  for (int i = 0; i < 100; ++i) s = Step(s, c, Vec2::Zero(), m, 0.01);  // 25 time constants
  EXPECT_NEAR(s.w_rw_rad_s, 0.5, 1e-6);
  EXPECT_NEAR(s.w_lw_rad_s, 0.2, 1e-6);
}

TEST(PlantSimulator, StartsAtTable1) {
  const PlantSimulator sim{PlantSetup{}};
  const GroundTruth g = sim.Truth();
  EXPECT_NEAR(g.weld.x_m, 0.270, 1e-15);
  EXPECT_NEAR(g.weld.y_m, 0.390, 1e-15);
  EXPECT_NEAR(g.reference.pose.x_m, 0.280, 1e-15);
  EXPECT_EQ(g.v_m_s, 0.0);
}

TEST(PlantSimulator, NonFiniteCommandIsReplacedBySafeCommand) {
  PlantSimulator sim{PlantSetup{}};
  PlantCommand bad = Torque(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.01);
  const StepReport rep = sim.Advance(bad, 0.01);
  EXPECT_TRUE(rep.command_rejected);
  EXPECT_EQ(rep.torch_rate_m_s, 0.0);  // torch held
  EXPECT_TRUE(std::isfinite(sim.state().x_m));
  EXPECT_DOUBLE_EQ(sim.state().l_m, 0.20);
}

TEST(PlantSimulator, SameSeedSameTrajectory) {
  PlantSimulator a{PlantSetup{}};
  PlantSimulator b{PlantSetup{}};
  for (int i = 0; i < 200; ++i) {
    a.Advance(Torque(0.01, 0.012), 0.01);
    b.Advance(Torque(0.01, 0.012), 0.01);
  }
  EXPECT_EQ(a.state().x_m, b.state().x_m);
  EXPECT_EQ(a.state().phi_rad, b.state().phi_rad);
  EXPECT_EQ(a.time_s(), 2.0);
}

TEST(PlantModel, RejectsBadParameters) {
  PlantParams p{};
  p.max_substep_s = 0.01;  // above the 1 ms bound
  EXPECT_THROW(PlantModel{p}, std::invalid_argument);
  p = {};
  p.servo.bandwidth_rad_s = -1.0;
  EXPECT_THROW(PlantModel{p}, std::invalid_argument);
}

}  // namespace
}  // namespace wmr::plant
