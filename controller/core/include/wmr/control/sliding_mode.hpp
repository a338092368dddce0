#pragma once
// The paper's sliding-mode controllers as pure functions of the measurement:
//   fixed torch (21), (29); controllable torch (33), (34), (37); and a fixed-torch law that also
//   drives e2 to zero (controller/README.md derives it). Computed torque (23) in the consistent
//   form τ = M̄ T (η̇_r + u) + V̄ z of MODEL.md. No clock, no I/O.

#include <cstdint>

#include "wmr/model/command.hpp"
#include "wmr/model/geometry.hpp"
#include "wmr/model/robot.hpp"
#include "wmr/model/sensor.hpp"

namespace wmr::control {

enum class Law : std::uint8_t {
  kFixedTorch,         ///< (21), (29): l̇ = 0
  kControllableTorch,  ///< (33), (34), (37)
  kFixedTorchE2,       ///< fixed torch with s2 = ė3 + k3 e3 + k4 e2 (drives e2 to 0)
};

enum class Switching : std::uint8_t {
  kSign,        ///< sw(s) = sgn(s), sgn(0) = 0: the paper's switching controller
  kSaturation,  ///< sw(s) = sat(s/θ), (38)-(39): the smoothed controller
};

/// Gains. Units follow from s [m/s or rad/s]: k1, k3, k22, q1, q2 in 1/s; k2 in 1/s;
/// k4 in rad/(m s); p1 in m/s², p2 in rad/s².
struct Gains {
  double k1{0.0};
  double k2{0.0};  ///< fixed torch only
  double k3{0.0};
  double k4{0.0};   ///< kFixedTorchE2 only
  double k22{0.0};  ///< controllable torch only
  double p1{0.0};
  double p2{0.0};
  double q1{0.0};
  double q2{0.0};
};

struct ControllerParams {
  Law law{Law::kControllableTorch};
  Switching switching{Switching::kSaturation};
  double boundary_layer{0.1};  ///< θ of (38)
  Gains gains;
  /// Use the paper's printed equation where MODEL.md corrects it: for the fixed torch the term
  /// k2 sgn(e1) |ė2| of (29) instead of k2 sgn(e1) sgn(e2) ė2; for the controllable torch k3 e3
  /// of (34)/(38) instead of k3 ė3 in u2. No effect on kFixedTorchE2.
  bool printed_variant{false};
  double nu_r_m_s{0.0075};  ///< welding speed ν_r
  model::CommandMode output{model::CommandMode::kTorque};
  /// Horizon of the wheel-speed set-point z_sp = z + ż_desired · period (kWheelSpeed).
  double control_period_s{0.01};
};

/// The paper's gains (Section 4.2) for each law; kFixedTorchE2 uses the fixed-torch gains plus
/// k4 (see controller/README.md).
ControllerParams PaperParams(Law law, Switching switching);

enum class Status : std::uint8_t {
  kOk,
  kInvalidMeasurement,  ///< a non-finite input: the safe command is returned
};

/// What one update computes: the command and the internals worth publishing.
struct ControllerOutput {
  Status status{Status::kOk};
  model::Command command;
  double s1{0.0};
  double s2{0.0};
  double u1{0.0};
  double u2{0.0};
  model::ErrorRates rates;
};

/// State kept between updates (none of the laws needs more than counters).
struct ControllerMemory {
  std::uint64_t cycles{0};
  std::uint64_t rejected{0};
};

/// sw(s) for the given switching function; sgn(0) = 0.
double SwitchingFunction(double s, Switching switching, double boundary_layer);

class SlidingModeController {
 public:
  /// Throws std::invalid_argument naming a non-finite or negative gain, a non-positive θ
  /// (with kSaturation), ν_r or period.
  SlidingModeController(const ControllerParams& params, const model::RobotModel& robot);

  /// One control update. Real-time safe, never throws. The measurement must carry the errors,
  /// the wheel encoder speeds, the torch length and ω_r; a non-finite field yields
  /// Status::kInvalidMeasurement and the safe command.
  ControllerOutput Update(const model::Measurement& measurement, ControllerMemory& memory) const;

  const ControllerParams& params() const { return params_; }

 private:
  ControllerParams params_;
  model::RobotModel robot_;
};

}  // namespace wmr::control
