#pragma once
// The plant side of one control cycle: the robot, the seam and its reference point, the
// disturbance and the sensors, with one vocabulary for every pacing mode:
//   Measure() -> controller -> Advance(command, dt)
// The in-process runner and the DDS plant process both drive this class, so a lockstep DDS
// session and an in-process run compute the same numbers.

#include <cstdint>

#include "wmr/model/disturbance.hpp"
#include "wmr/model/geometry.hpp"
#include "wmr/model/path.hpp"
#include "wmr/model/sensor.hpp"
#include "wmr/plant/plant.hpp"

namespace wmr::plant {

/// Initial values (Table 1): the welding point, heading and torch length; the robot centre
/// follows from (15).
struct InitialConditions {
  model::Pose2 welding_point{0.270, 0.390, 0.2617993877991494};  // φ = 15°
  double l_m{0.20};
  double v_m_s{0.0};
  double omega_rad_s{0.0};
};

struct SensorParams {
  model::ErrorSource source{model::ErrorSource::kGeometric};
  model::PotentiometerParams potentiometer;
};

/// Everything the simulated plant needs.
struct PlantSetup {
  PlantParams plant;
  InitialConditions initial;
  model::Path path{model::Path::PaperDefault()};
  double nu_r_m_s{0.0075};  ///< welding speed
  model::DisturbanceParams disturbance;
  SensorParams sensor;
};

/// The plant's truth at the current sample time.
struct GroundTruth {
  std::uint64_t seq{0};
  double t_s{0.0};
  PlantState state;
  model::Pose2 weld;
  model::ReferenceState reference;
  model::TrackingErrors errors;  ///< exact errors (18)
  double v_m_s{0.0};
  double omega_rad_s{0.0};
};

/// What one Advance() applied over its interval.
struct StepReport {
  Vec2 tau_nm{Vec2::Zero()};     ///< torque at the start of the interval (servo law included)
  double torch_rate_m_s{0.0};    ///< achieved l̇ at the start of the interval
  double v_weld_m_s{0.0};        ///< welding-point speed at the start of the interval
  Vec2 f{Vec2::Zero()};          ///< disturbance held over the interval
  bool command_rejected{false};  ///< the command was not finite: SafeCommand() was applied
};

class PlantSimulator {
 public:
  /// Throws std::invalid_argument on a bad setup (names the parameter).
  explicit PlantSimulator(const PlantSetup& setup);

  /// The sensor sample at the current time (errors geometric or from the potentiometers).
  model::Measurement Measure() const;
  /// The same from `truth`, which must be Truth() of the current sample (a caller that needs
  /// both computes the truth once).
  model::Measurement Measure(const GroundTruth& truth) const;
  GroundTruth Truth() const;

  /// Draws the next disturbance sample, holds `command` and f over dt, and advances time and the
  /// sample counter. A non-finite command is replaced by SafeCommand() and reported. Real-time
  /// safe, never throws.
  StepReport Advance(const PlantCommand& command, double dt_s);

  /// What Advance() would report, without changing anything (for the last sample of a run,
  /// whose command is never integrated).
  StepReport Preview(const PlantCommand& command, double dt_s) const;

  const PlantState& state() const { return state_; }
  double time_s() const { return t_s_; }
  std::uint64_t seq() const { return seq_; }
  const PlantSetup& setup() const { return setup_; }
  const PlantModel& model() const { return model_; }

 private:
  PlantSetup setup_;
  PlantModel model_;
  model::DisturbanceGenerator disturbance_;
  PlantState state_;
  double t_s_{0.0};
  std::uint64_t seq_{0};
};

}  // namespace wmr::plant
