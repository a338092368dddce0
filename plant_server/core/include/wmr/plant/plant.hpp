#pragma once
// The plant: the robot's dynamics (10), kinematics (13)-(14) and torch slider, integrated over
// one control period with the command held (zero-order hold). Pure: Step() is a function of
// state, command, disturbance, model and dt.

#include <Eigen/Core>
#include <cstdint>

#include "wmr/model/command.hpp"
#include "wmr/model/robot.hpp"
#include "wmr/model/torch.hpp"

namespace wmr::plant {

using model::Vec2;

/// The plant's continuous state.
struct PlantState {
  double x_m{0.0};  ///< robot centre C in the world frame
  double y_m{0.0};
  double phi_rad{0.0};
  double w_rw_rad_s{0.0};  ///< wheel speeds z
  double w_lw_rad_s{0.0};
  double l_m{0.0};           ///< torch slider length
  double theta_rw_rad{0.0};  ///< wheel angles, for the no-slip check
  double theta_lw_rad{0.0};
};

using model::CommandMode;
using PlantCommand = model::Command;
using model::IsFinite;
using model::SafeCommand;

/// The wheel servo boards as speed servos: τ = M̄ K (z_sp − z) + V̄ z, i.e. a first-order
/// response of bandwidth K [rad/s], saturated at ±max_torque per wheel.
struct SpeedServoParams {
  double bandwidth_rad_s{40.0};
  double max_torque_nm{2.0};
};

struct PlantParams {
  model::RobotParams robot;
  model::TorchParams torch;
  SpeedServoParams servo;
  double max_substep_s{1e-3};  ///< RK4 sub-step bound within one control period
};

/// Validated, immutable plant parameters with the derived robot model.
class PlantModel {
 public:
  /// Throws std::invalid_argument naming the bad parameter.
  explicit PlantModel(const PlantParams& params);
  const PlantParams& params() const { return params_; }
  const model::RobotModel& robot() const { return robot_; }

 private:
  PlantParams params_;
  model::RobotModel robot_;
};

/// The wheel torque that the command produces at state z (the servo law for kWheelSpeed).
Vec2 AppliedTorque(const PlantState& state, const PlantCommand& command, const PlantModel& model);

/// Time derivative of the state with the command and disturbance f [rad/s²] held.
PlantState Derivatives(const PlantState& state, const PlantCommand& command, const Vec2& f,
                       const PlantModel& model);

/// Integrates over dt with classical RK4 in equal sub-steps no longer than max_substep_s.
/// The torch is then clamped to its travel. The command must be finite (IsFinite); the caller
/// (a plant process) replaces a bad command by SafeCommand() before stepping. Real-time safe.
PlantState Step(const PlantState& state, const PlantCommand& command, const Vec2& f,
                const PlantModel& model, double dt_s);

}  // namespace wmr::plant
