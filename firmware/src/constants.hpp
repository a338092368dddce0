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

/// The firmware's trig table as gpasm source (at org `org`): sin e3 and 1 - cos e3 of the C
/// core (wmr_q24_sin, wmr_q24_one_minus_cos) for every rotary A/D count with e3 > 0, i.e.
/// e3 = (2 i + 1) * half_span / adc_max for i = 0 .. 511, as three byte planes each
/// (`trig_s`: bytes 0, 1, 2 of sin at +0, +512, +1024; `trig_o` likewise, 1536 words later); the
/// firmware takes e3 < 0 by symmetry. Throws std::invalid_argument unless adc_max = 1023 and
/// every value fits 24 bits (an angle span up to about +-90 deg).
std::string GpasmTrigTable(const wmr_law_params& p, unsigned org);

}  // namespace wmr::firmware
