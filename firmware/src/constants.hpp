#pragma once
// The firmware's constant table as gpasm source: the law's parameters (wmr_law_params, the same
// Q8.24 values wmr-board-sim runs with) and the scale factors the PIC code uses in place of the C
// core's divisions. Pure: parameters in, text out.

#include <string>

#include "wmr_board.h"

namespace wmr::firmware {

/// round(2^40 / d): x / d in Q8.24 is (x * InverseQ40(d)) >> 16 on the PIC (error below 2^-17
/// of an LSB per unit of |x|).
long long InverseQ40(long long d);

/// gpasm equates (`NAME equ 0x........`, radix-independent) for every constant of `p`: the
/// gains, 1/theta, the switching, nu_r, the kinematic factors, r_s, the potentiometers' scale
/// factors, the polynomial coefficients of wmr_q24_sin / wmr_q24_one_minus_cos and the wire
/// scale factors. Throws std::invalid_argument when a value does not fit the PIC's format.
std::string GpasmConstants(const wmr_law_params& p);

}  // namespace wmr::firmware
