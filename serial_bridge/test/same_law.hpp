#pragma once
// For the board's tests and the host session's: two constant tables of the board's law compared.

#include "wmr_board.h"

namespace wmr::serial {

// Field by field (the struct has padding, which memcmp would compare too).
inline bool SameLaw(const wmr_law_params& a, const wmr_law_params& b) {
  return a.k1 == b.k1 && a.k3 == b.k3 && a.k22 == b.k22 && a.p1 == b.p1 && a.p2 == b.p2 &&
         a.q1 == b.q1 && a.q2 == b.q2 && a.inv_theta == b.inv_theta && a.use_sign == b.use_sign &&
         a.nu_r == b.nu_r && a.r_half == b.r_half && a.r_half_b == b.r_half_b &&
         a.dt_over_r == b.dt_over_r && a.b_dt_over_r == b.b_dt_over_r &&
         a.roller_radius == b.roller_radius && a.linear_half_span == b.linear_half_span &&
         a.angle_half_span == b.angle_half_span && a.adc_max == b.adc_max;
}

}  // namespace wmr::serial
