#pragma once
// The command a controller sends to the robot, held over one control period.

#include <cstdint>

#include "wmr/model/robot.hpp"

namespace wmr::model {

enum class CommandMode : std::uint8_t {
  kTorque,      ///< wheel torques τ drive the dynamics directly
  kWheelSpeed,  ///< wheel-speed set-points for the servo boards
};

struct Command {
  CommandMode mode{CommandMode::kTorque};
  Vec2 tau_nm{Vec2::Zero()};                ///< [τ_rw, τ_lw], kTorque
  Vec2 wheel_speed_sp_rad_s{Vec2::Zero()};  ///< [ω_rw, ω_lw] set-points, kWheelSpeed
  double torch_rate_m_s{0.0};               ///< commanded l̇
};

/// The safe state's command: wheels stopped by their speed servos, torch held.
inline Command SafeCommand() {
  Command c;
  c.mode = CommandMode::kWheelSpeed;
  return c;
}

/// True if every field the mode uses is finite.
bool IsFinite(const Command& command);

}  // namespace wmr::model
