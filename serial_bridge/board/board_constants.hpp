#pragma once
// The main board's constant table: what a firmware build bakes in, from the controller's
// parameters, the robot model it assumes and the potentiometers, in the board's Q8.24 format
// (wmr_board.h). Host-side C++ (the firmware core itself stays C99 with no floats). Used by
// wmr-board-sim and by the board core's tests, so both run the law with the same constants.

#include <cstdint>
#include <string>
#include <vector>

#include "wmr/control/sliding_mode.hpp"
#include "wmr/model/robot.hpp"
#include "wmr/model/sensor.hpp"
#include "wmr/serial/messages.h"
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

// ---- Live parameters (PARAM_SET, PROTOCOL.md 2) -----------------------------------------------

/// One row of the table shared by the bridge, the emulator and the docs: a live parameter's
/// scenario name (controller/config's LiveParameterNames) and the board's param_id.
struct BoardParamName {
  const char* name;
  std::uint8_t param_id;
};
/// controller.gains.{k1,k3,k22,p1,p2,q1,q2}, controller.boundary_layer (θ; the board keeps 1/θ),
/// controller.switching (0 sat, 1 sgn). controller.gains.k2 and k4 are not in it: the
/// controllable-torch law the board computes does not use them.
const std::vector<BoardParamName>& BoardParamTable();

/// The board's values for `names` (live names of an accepted change), taken from `after` (the
/// parameters with the change applied: ApplyAssignments). Q8.24 values are rounded to nearest,
/// ties away from zero (ToQ24). `problem` WMR_PARAM_OK, or WMR_PARAM_NOT_SUPPORTED (a name not
/// in the table) or WMR_PARAM_OUT_OF_RANGE (a value the format cannot hold: |x| >= 128, a
/// non-zero gain that rounds to 0, θ outside [1/127, 127]) with `name` and `message` saying why;
/// then `values` is empty. The ParamSets have param_id and value only (request_id, apply_seq and
/// `more` are the session's).
struct BoardParamConversion {
  std::uint8_t problem = WMR_PARAM_OK;
  std::string name;
  std::string message;
  std::vector<ParamSet> values;
  bool ok() const { return problem == WMR_PARAM_OK; }
};
BoardParamConversion ToBoardParams(const std::vector<std::string>& names,
                                   const control::ControllerParams& after);

/// `base` with the live constants the board holds in `law` (gains, θ = 1/inv_theta, switching):
/// what the board computes, for a float law kept in step with it (wmr-board-sim's check).
control::ControllerParams WithBoardLaw(const control::ControllerParams& base,
                                       const wmr_law_params& law);

}  // namespace wmr::serial
