// wmr-serial-board-law: the board's fixed-point law run offline, for the tests. Reads one
// wmr/sensor sample per line on stdin ("seq pot_linear_raw pot_angle_raw w_rw w_lw l omega_r",
// whitespace separated, as wmr-export writes those columns) and prints, per line, "seq w_rw_sp
// w_lw_sp torch_rate" (%.17g): what wmr-serial-bridge publishes for that sample when the board
// computes it with the constant table of `--scenario FILE [--set k=v ...]` (LawParamsFor, as
// wmr-board-sim builds it), through the same wire quantisation (SIM_SENSOR in, BOARD_SETPOINT
// out). The expected commands of a HIL controller session with or without a parameter change,
// from a table built from scratch rather than by PARAM_SET.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "board_constants.hpp"
#include "wmr/scenario/scenario.hpp"
#include "wmr/serial/board_codec.hpp"
#include "wmr/serial/codec.h"
#include "wmr_board.h"

int main(int argc, char** argv) {
  using namespace wmr;
  CLI::App app{"wmr-serial-board-law: the board's fixed-point law on samples from stdin"};
  std::string scenario_file;
  std::vector<std::string> overrides;
  app.add_option("--scenario", scenario_file, "scenario YAML file")->required();
  app.add_option("--set", overrides, "override a scenario key")->take_all();
  CLI11_PARSE(app, argc, argv);
  scenario::Scenario s;
  try {
    s = scenario::LoadScenario(scenario_file, overrides);
  } catch (const std::exception& e) {
    std::cerr << "wmr-serial-board-law: bad scenario: " << e.what() << "\n";
    return 2;
  }
  control::ControllerParams p = s.controller;
  p.control_period_s = s.control_period_s;
  const wmr_law_params law = serial::LawParamsFor(
      p, scenario::ControllerSliceOf(s).nominal_robot.params(), s.plant.sensor.potentiometer);
  model::Measurement m;
  unsigned long long seq = 0;
  unsigned lin = 0, ang = 0;
  while (std::cin >> seq >> lin >> ang >> m.w_rw_rad_s >> m.w_lw_rad_s >> m.l_m >>
         m.omega_r_rad_s) {
    m.seq = seq;
    m.raw = {static_cast<std::uint16_t>(lin), static_cast<std::uint16_t>(ang)};
    wmr_msg w{};
    if (!serial::IsEncoded(
            serial::ToWire(serial::Message{0, serial::SimSensorFromMeasurement(m)}, w))) {
      std::cerr << "wmr-serial-board-law: sample " << seq << " cannot be put on the wire\n";
      return 1;
    }
    wmr_law_output out{};
    wmr_law_update(&law, &w.u.sim_sensor, &out);
    wmr_msg b{};
    b.version = WMR_LINK_VERSION;
    b.id = WMR_MSG_BOARD_SETPOINT;
    wmr_law_to_wire(&out, &b.u.board_setpoint);
    const model::Command c = serial::CommandFromBoardSetpoint(
        std::get<serial::BoardSetpoint>(serial::FromWire(b).payload));
    std::printf("%llu %.17g %.17g %.17g\n", seq, c.wheel_speed_sp_rad_s(0),
                c.wheel_speed_sp_rad_s(1), c.torch_rate_m_s);
  }
  return 0;
}
