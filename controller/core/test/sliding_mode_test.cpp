#include "wmr/control/sliding_mode.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "wmr/model/path.hpp"
#include "wmr/plant/plant.hpp"

namespace wmr::control {
namespace {

using model::Vec2;

// A frozen instant of the closed loop: plant state, time on the default path (inside a segment,
// where ω̇_r = 0), and the disturbance held over the sample.
struct Instant {
  plant::PlantState state;
  double t;
  Vec2 f;
};

plant::PlantModel WideModel() {
  plant::PlantParams p{};
  p.torch = {0.0, 1.0, 10.0};  // no slider limit may interfere with the identity under test
  return plant::PlantModel{p};
}

model::Measurement Measure(const Instant& x, const plant::PlantModel& m, const model::Path& path,
                           double nu) {
  const model::ReferenceState ref = model::Reference(path, nu, x.t);
  const model::Pose2 weld =
      model::WeldingPoint({x.state.x_m, x.state.y_m, x.state.phi_rad}, x.state.l_m);
  model::Measurement meas;
  meas.t_s = x.t;
  meas.errors = model::ComputeErrors(ref.pose, weld);
  meas.w_rw_rad_s = x.state.w_rw_rad_s;
  meas.w_lw_rad_s = x.state.w_lw_rad_s;
  meas.l_m = x.state.l_m;
  meas.omega_r_rad_s = ref.omega_r_rad_s;
  (void)m;
  return meas;
}

// The sliding surfaces of `law` evaluated on the true state, with the slider moving at l_dot.
Vec2 Surfaces(const ControllerParams& p, const plant::PlantState& s, double t, double l_dot,
              const plant::PlantModel& m, const model::Path& path) {
  const model::ReferenceState ref = model::Reference(path, p.nu_r_m_s, t);
  const model::TrackingErrors e =
      model::ComputeErrors(ref.pose, model::WeldingPoint({s.x_m, s.y_m, s.phi_rad}, s.l_m));
  const Vec2 eta = m.robot().BodyVelocity({s.w_rw_rad_s, s.w_lw_rad_s});
  const model::ErrorRates r =
      model::ComputeErrorRates(e, eta(0), eta(1), s.l_m, l_dot, p.nu_r_m_s, ref.omega_r_rad_s);
  const Gains& g = p.gains;
  double s1 = r.e1_dot_m_s + g.k1 * e.e1_m;
  if (p.law == Law::kFixedTorch) s1 += g.k2 * std::copysign(std::abs(e.e2_m), e.e1_m);
  double s2 = r.e3_dot_rad_s + g.k3 * e.e3_rad;
  if (p.law == Law::kFixedTorchE2) s2 += g.k4 * e.e2_m;
  return {s1, s2};
}

struct SlidingCheck {
  Vec2 measured_s_dot;
  Vec2 expected_s_dot;
};

// ṡ along the plant's own trajectory (central difference, command and f held) against the
// intended closed loop ṡ = −Q s − P sw(s) + d, with d = [d1 − (e2 + l) d2, d2], d = T⁻¹ f.
SlidingCheck CheckSliding(const ControllerParams& p, const Instant& x) {
  const plant::PlantModel m = WideModel();
  const model::Path path = model::Path::PaperDefault();
  const SlidingModeController controller(p, m.robot());
  ControllerMemory memory;
  const model::Measurement meas = Measure(x, m, path, p.nu_r_m_s);
  const ControllerOutput out = controller.Update(meas, memory);
  EXPECT_EQ(out.status, Status::kOk);
  const double l_dot = out.command.torch_rate_m_s;
  const double h = 1e-5;
  const plant::PlantState ahead = plant::Step(x.state, out.command, x.f, m, h);
  const plant::PlantState behind = plant::Step(x.state, out.command, x.f, m, -h);
  const Vec2 s_dot =
      (Surfaces(p, ahead, x.t + h, l_dot, m, path) - Surfaces(p, behind, x.t - h, l_dot, m, path)) /
      (2 * h);
  const Vec2 s = Surfaces(p, x.state, x.t, l_dot, m, path);
  EXPECT_NEAR(s(0), out.s1, 1e-12);
  EXPECT_NEAR(s(1), out.s2, 1e-12);
  const Vec2 d = m.robot().T_inv() * x.f;
  const double sw1 = SwitchingFunction(s(0), p.switching, p.boundary_layer);
  const double sw2 = SwitchingFunction(s(1), p.switching, p.boundary_layer);
  const Vec2 expected{
      -p.gains.q1 * s(0) - p.gains.p1 * sw1 + d(0) - (meas.errors.e2_m + meas.l_m) * d(1),
      -p.gains.q2 * s(1) - p.gains.p2 * sw2 + d(1)};
  return {s_dot, expected};
}

std::vector<Instant> RandomInstants(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Instant> out;
  const double times[] = {12.0, 55.0, 75.0, 120.0};  // line, arc, arc, line
  for (int i = 0; i < n; ++i) {
    const double t = times[i % 4] + u(rng);
    const model::ReferenceState ref = model::Reference(model::Path::PaperDefault(), 0.0075, t);
    const double l = 0.2 + 0.03 * u(rng);
    const model::Pose2 weld{ref.pose.x_m + 0.01 * u(rng), ref.pose.y_m + 0.01 * u(rng),
                            ref.pose.phi_rad + 0.3 * u(rng)};
    const model::Pose2 c = model::CentreFromWeldingPoint(weld, l);
    out.push_back({{c.x_m, c.y_m, c.phi_rad, 0.5 * u(rng), 0.5 * u(rng), l, 0.0, 0.0},
                   t,
                   {0.5 * u(rng), 0.5 * u(rng)}});
  }
  return out;
}

class ClosedLoopSurfaceDynamics : public ::testing::TestWithParam<std::tuple<Law, Switching>> {};

TEST_P(ClosedLoopSurfaceDynamics, MatchesTheIntendedReachingLaw) {
  const auto [law, switching] = GetParam();
  const ControllerParams p = PaperParams(law, switching);
  for (const Instant& x : RandomInstants(40, 11)) {
    const SlidingCheck c = CheckSliding(p, x);
    EXPECT_NEAR(c.measured_s_dot(0), c.expected_s_dot(0), 1e-6);
    EXPECT_NEAR(c.measured_s_dot(1), c.expected_s_dot(1), 1e-6);
  }
}

INSTANTIATE_TEST_SUITE_P(
    AllLaws, ClosedLoopSurfaceDynamics,
    ::testing::Combine(::testing::Values(Law::kFixedTorch, Law::kControllableTorch,
                                         Law::kFixedTorchE2),
                       ::testing::Values(Switching::kSign, Switching::kSaturation)));

// The same check catches the paper's printed terms: they do not give the intended ṡ.
TEST(ClosedLoopSurfaceDynamics, PrintedVariantsBreakTheReachingLaw) {
  for (const Law law : {Law::kFixedTorch, Law::kControllableTorch}) {
    ControllerParams p = PaperParams(law, Switching::kSaturation);
    p.printed_variant = true;
    double worst = 0.0;
    for (const Instant& x : RandomInstants(40, 5)) {
      const SlidingCheck c = CheckSliding(p, x);
      worst = std::max(worst, (c.measured_s_dot - c.expected_s_dot).cwiseAbs().maxCoeff());
    }
    EXPECT_GT(worst, 1e-3) << "law " << static_cast<int>(law);
  }
}

TEST(SlidingModeController, ControllableTorchMakesE2DecayAtK22) {
  const ControllerParams p = PaperParams(Law::kControllableTorch, Switching::kSaturation);
  const SlidingModeController c(p, model::RobotModel{model::RobotParams{}});
  ControllerMemory mem;
  model::Measurement m;
  m.errors = {0.004, 0.007, -0.2};
  m.w_rw_rad_s = 0.4;
  m.w_lw_rad_s = 0.1;
  m.l_m = 0.2;
  const ControllerOutput out = c.Update(m, mem);
  EXPECT_NEAR(out.rates.e2_dot_m_s, -p.gains.k22 * 0.007, 1e-15);
}

TEST(SlidingModeController, NonFiniteMeasurementGivesTheSafeCommand) {
  const SlidingModeController c(PaperParams(Law::kControllableTorch, Switching::kSaturation),
                                model::RobotModel{model::RobotParams{}});
  ControllerMemory mem;
  model::Measurement m;
  m.l_m = 0.2;
  m.errors.e2_m = std::numeric_limits<double>::quiet_NaN();
  const ControllerOutput out = c.Update(m, mem);
  EXPECT_EQ(out.status, Status::kInvalidMeasurement);
  EXPECT_EQ(out.command.mode, model::CommandMode::kWheelSpeed);
  EXPECT_EQ(out.command.wheel_speed_sp_rad_s, Vec2::Zero());
  EXPECT_EQ(out.command.torch_rate_m_s, 0.0);
  EXPECT_EQ(mem.rejected, 1u);
}

TEST(SlidingModeController, SwitchingFunctions) {
  EXPECT_EQ(SwitchingFunction(0.0, Switching::kSign, 0.1), 0.0);
  EXPECT_EQ(SwitchingFunction(-1e-9, Switching::kSign, 0.1), -1.0);
  EXPECT_DOUBLE_EQ(SwitchingFunction(0.05, Switching::kSaturation, 0.1), 0.5);
  EXPECT_EQ(SwitchingFunction(0.5, Switching::kSaturation, 0.1), 1.0);
}

TEST(SlidingModeController, RejectsBadParameters) {
  const model::RobotModel robot{model::RobotParams{}};
  ControllerParams p = PaperParams(Law::kFixedTorch, Switching::kSaturation);
  p.gains.q1 = -1.0;
  EXPECT_THROW(SlidingModeController(p, robot), std::invalid_argument);
  p = PaperParams(Law::kFixedTorch, Switching::kSaturation);
  p.boundary_layer = 0.0;
  EXPECT_THROW(SlidingModeController(p, robot), std::invalid_argument);
  p.switching = Switching::kSign;  // θ unused with sgn
  EXPECT_NO_THROW(SlidingModeController(p, robot));
}

}  // namespace
}  // namespace wmr::control
