#include "wmr/model/robot.hpp"

#include <Eigen/LU>

#include "wmr/model/validate.hpp"

namespace wmr::model {

RobotModel::RobotModel(const RobotParams& p) : params_(p) {
  RequirePositive("b_m", p.b_m);
  RequirePositive("r_m", p.r_m);
  RequireNonNegative("d_m", p.d_m);
  RequirePositive("m_c_kg", p.m_c_kg);
  RequirePositive("m_w_kg", p.m_w_kg);
  RequirePositive("I_c_kg_m2", p.I_c_kg_m2);
  RequirePositive("I_w_kg_m2", p.I_w_kg_m2);
  RequirePositive("I_m_kg_m2", p.I_m_kg_m2);

  const double b = p.b_m;
  const double r = p.r_m;
  mass_ = p.m_c_kg + 2.0 * p.m_w_kg;
  inertia_ = p.m_c_kg * p.d_m * p.d_m + 2.0 * p.m_w_kg * b * b + p.I_c_kg_m2 + 2.0 * p.I_m_kg_m2;
  // Eq. (9): a = r²(m b² + I)/(4b²), c = r²(m b² − I)/(4b²).
  const double a = r * r * (mass_ * b * b + inertia_) / (4.0 * b * b);
  const double c = r * r * (mass_ * b * b - inertia_) / (4.0 * b * b);
  M_ << a + p.I_w_kg_m2, c, c, a + p.I_w_kg_m2;
  M_inv_ = M_.inverse();
  coriolis_gain_ = r * r * p.m_c_kg * p.d_m / (2.0 * b);
  T_ << 1.0 / r, b / r, 1.0 / r, -b / r;
  T_inv_ = T_.inverse();
}

}  // namespace wmr::model
