#pragma once
// The main board's constant table: what a firmware build bakes in, from the controller's
// parameters, the robot model it assumes and the potentiometers, in the board's Q8.24 format
// (wmr_board.h). Host-side C++ (the firmware core itself stays C99 with no floats). Used by
// wmr-board-sim and by the board core's tests, so both run the law with the same constants.

#include <cstdint>

#include "wmr/control/sliding_mode.hpp"
#include "wmr/model/robot.hpp"
#include "wmr/model/sensor.hpp"
#include "wmr_board.h"

namespace wmr::serial {

/// x in Q8.24, rounded to nearest (ties away from zero).
wmr_q24 ToQ24(double x);
double FromQ24(wmr_q24 x);

/// The law's constants: gains, 1/θ, switching, ν_r, r/2, r/(2b), period/r, b·period/r, the
/// roller radius and the potentiometers' half spans, 2^adc_bits - 1. The period is
/// `params.control_period_s`.
wmr_law_params LawParamsFor(const control::ControllerParams& params,
                            const model::RobotParams& nominal_robot,
                            const model::PotentiometerParams& pot);

}  // namespace wmr::serial
