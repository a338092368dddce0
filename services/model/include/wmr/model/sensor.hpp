#pragma once
// What the robot measures, and the two-roller potentiometer sensor of Section 3.4, Eq. (40).

#include <cstdint>

#include "wmr/model/geometry.hpp"

namespace wmr::model {

/// Where the controller's tracking errors come from.
enum class ErrorSource {
  kGeometric,      ///< the exact errors (18), as in the paper's simulation
  kPotentiometer,  ///< the two potentiometers of (40) through the PIC's A/D converter
};

/// The two-roller sensor. The linear potentiometer reads l_s − l over a symmetric range, the
/// rotary one reads the angle ∠(O1C, O1O2) − π/2 = e3 over a symmetric range; both through an
/// A/D converter of `adc_bits` bits (the PIC16F877 has 10).
struct PotentiometerParams {
  double roller_radius_m{0.01};         ///< r_s
  double linear_full_scale_m{0.04};     ///< span of the linear pot, centred on 0 [m]
  double angle_full_scale_rad{1.0472};  ///< span of the rotary pot, centred on 0 [rad] (60°)
  int adc_bits{10};
};

/// Throws std::invalid_argument naming the bad field.
void Validate(const PotentiometerParams& p);

/// Raw A/D counts of both potentiometers.
struct PotentiometerReading {
  std::uint16_t linear_raw{0};
  std::uint16_t angle_raw{0};
};

/// What the sensor head reads for given true errors: l_s − l = e2 + r_s (1 − cos e3) and the
/// angle e3, each quantised (rounded, clamped to the A/D range).
PotentiometerReading ReadPotentiometers(const TrackingErrors& truth, const PotentiometerParams& p);

/// Eq. (40): e1 = −r_s sin e3, e2 = (l_s − l) − r_s (1 − cos e3), e3 from the rotary pot.
/// Note that (40) ties e1 to e3: the sensor cannot see an along-track error.
TrackingErrors ErrorsFromPotentiometers(const PotentiometerReading& raw,
                                        const PotentiometerParams& p);

/// One sensor sample: only what the real robot can measure, plus ω_r, which the main board
/// knows from the seam plan (the path table and ν_r).
struct Measurement {
  std::uint64_t seq{0};
  double t_s{0.0};
  TrackingErrors errors;
  PotentiometerReading raw;  ///< zero when the errors are geometric
  double w_rw_rad_s{0.0};    ///< right wheel encoder
  double w_lw_rad_s{0.0};    ///< left wheel encoder
  double l_m{0.0};           ///< torch slider position
  double omega_r_rad_s{0.0};
};

}  // namespace wmr::model
