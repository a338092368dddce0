#include "board_constants.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <string_view>

namespace wmr::serial {

wmr_q24 ToQ24(double x) { return static_cast<wmr_q24>(std::lround(x * WMR_Q24_ONE)); }
double FromQ24(wmr_q24 x) { return static_cast<double>(x) / WMR_Q24_ONE; }

wmr_law_params LawParamsFor(const control::ControllerParams& params, const model::RobotParams& r,
                            const model::PotentiometerParams& pot) {
  const control::Gains& g = params.gains;
  const double dt = params.control_period_s;
  wmr_law_params p{};
  p.k1 = ToQ24(g.k1);
  p.k3 = ToQ24(g.k3);
  p.k22 = ToQ24(g.k22);
  p.p1 = ToQ24(g.p1);
  p.p2 = ToQ24(g.p2);
  p.q1 = ToQ24(g.q1);
  p.q2 = ToQ24(g.q2);
  p.inv_theta = ToQ24(1.0 / params.boundary_layer);
  p.use_sign = params.switching == control::Switching::kSign ? 1 : 0;
  p.nu_r = ToQ24(params.nu_r_m_s);
  p.r_half = ToQ24(r.r_m / 2.0);
  p.r_half_b = ToQ24(r.r_m / (2.0 * r.b_m));
  p.dt_over_r = ToQ24(dt / r.r_m);
  p.b_dt_over_r = ToQ24(r.b_m * dt / r.r_m);
  p.roller_radius = ToQ24(pot.roller_radius_m);
  p.linear_half_span = ToQ24(pot.linear_full_scale_m / 2.0);
  p.angle_half_span = ToQ24(pot.angle_full_scale_rad / 2.0);
  p.adc_max = static_cast<std::uint16_t>((1u << pot.adc_bits) - 1u);
  return p;
}

const std::vector<BoardParamName>& BoardParamTable() {
  static const std::vector<BoardParamName> kTable = {
      {"controller.gains.k1", WMR_PARAM_K1},        {"controller.gains.k3", WMR_PARAM_K3},
      {"controller.gains.k22", WMR_PARAM_K22},      {"controller.gains.p1", WMR_PARAM_P1},
      {"controller.gains.p2", WMR_PARAM_P2},        {"controller.gains.q1", WMR_PARAM_Q1},
      {"controller.gains.q2", WMR_PARAM_Q2},        {"controller.boundary_layer", WMR_PARAM_THETA},
      {"controller.switching", WMR_PARAM_SWITCHING}};
  return kTable;
}

namespace {

double ValueOf(std::uint8_t id, const control::ControllerParams& p) {
  switch (id) {
    case WMR_PARAM_K1:
      return p.gains.k1;
    case WMR_PARAM_K3:
      return p.gains.k3;
    case WMR_PARAM_K22:
      return p.gains.k22;
    case WMR_PARAM_P1:
      return p.gains.p1;
    case WMR_PARAM_P2:
      return p.gains.p2;
    case WMR_PARAM_Q1:
      return p.gains.q1;
    case WMR_PARAM_Q2:
      return p.gains.q2;
    default:
      return p.boundary_layer;  // WMR_PARAM_THETA
  }
}

std::string G(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", x);
  return buf;
}

}  // namespace

BoardParamConversion ToBoardParams(const std::vector<std::string>& names,
                                   const control::ControllerParams& after) {
  BoardParamConversion out;
  auto refuse = [&out](std::uint8_t problem, const std::string& name, std::string message) {
    out.problem = problem;
    out.name = name;
    out.message = std::move(message);
    out.values.clear();
    return out;
  };
  const auto& table = BoardParamTable();
  for (const std::string& name : names) {
    const BoardParamName* row = nullptr;
    for (const BoardParamName& r : table) {
      if (name == r.name) row = &r;
    }
    if (row == nullptr) {
      std::string list;
      for (const BoardParamName& r : table)
        list += (list.empty() ? "" : ", ") + std::string(r.name);
      return refuse(WMR_PARAM_NOT_SUPPORTED, name,
                    name +
                        " is not in the board's constant table (the board computes the "
                        "controllable-torch law; its live parameters: " +
                        list + ")");
    }
    ParamSet ps;
    ps.param_id = row->param_id;
    if (row->param_id == WMR_PARAM_SWITCHING) {
      ps.value = after.switching == control::Switching::kSign ? 1 : 0;
      out.values.push_back(ps);
      continue;
    }
    const double x = ValueOf(row->param_id, after);
    // Q8.24 holds [-128, 128 - 2^-24]; a round trip is within half an LSB (3.0e-8).
    const double scaled = std::round(x * WMR_Q24_ONE);
    if (!(std::fabs(scaled) <= static_cast<double>(std::numeric_limits<std::int32_t>::max()))) {
      return refuse(WMR_PARAM_OUT_OF_RANGE, name,
                    name + " = " + G(x) + ": does not fit the board's Q8.24 format (|x| < 128)");
    }
    if (x != 0.0 && scaled == 0.0) {
      return refuse(
          WMR_PARAM_OUT_OF_RANGE, name,
          name + " = " + G(x) + ": rounds to 0 in the board's Q8.24 format (resolution 6.0e-8)");
    }
    if (row->param_id == WMR_PARAM_THETA && (x < 1.0 / 127.0 || x > 127.0)) {
      return refuse(WMR_PARAM_OUT_OF_RANGE, name,
                    name + " = " + G(x) +
                        ": the board keeps 1/theta in Q8.24, so theta must be in [1/127, 127]");
    }
    ps.value = ToQ24(x);
    out.values.push_back(ps);
  }
  return out;
}

control::ControllerParams WithBoardLaw(const control::ControllerParams& base,
                                       const wmr_law_params& law) {
  control::ControllerParams p = base;
  p.gains.k1 = FromQ24(law.k1);
  p.gains.k3 = FromQ24(law.k3);
  p.gains.k22 = FromQ24(law.k22);
  p.gains.p1 = FromQ24(law.p1);
  p.gains.p2 = FromQ24(law.p2);
  p.gains.q1 = FromQ24(law.q1);
  p.gains.q2 = FromQ24(law.q2);
  p.boundary_layer = 1.0 / FromQ24(law.inv_theta);
  p.switching = law.use_sign != 0 ? control::Switching::kSign : control::Switching::kSaturation;
  return p;
}

}  // namespace wmr::serial
