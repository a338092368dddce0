// wmr-firmware-law-reference: the C board core's answer (wmr_law_update + wmr_law_to_wire, the
// law wmr-board-sim runs) to SIM_SENSOR inputs, for the firmware's law test. Reads lines
// "adc_linear adc_rotary wheel_right wheel_left torch_length omega_ref" (wire units) on stdin and
// writes "wheel_right wheel_left torch_rate s1 s2 e1 e2 e3" (wire units) per line on stdout.

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "board_constants.hpp"
#include "wmr/scenario/scenario.hpp"
#include "wmr_board.h"

int main(int argc, char** argv) {
  CLI::App cli{"wmr-firmware-law-reference: the C board core's law on SIM_SENSOR inputs"};
  std::string scenario_path;
  std::vector<std::string> overrides;
  cli.add_option("--scenario", scenario_path, "scenario YAML (controller, robot, sensor)")
      ->required();
  cli.add_option("--set", overrides, "override a scenario key")->take_all();
  CLI11_PARSE(cli, argc, argv);
  wmr_law_params p{};
  try {
    const auto s = wmr::scenario::LoadScenario(scenario_path, overrides);
    p = wmr::serial::LawParamsFor(s.controller,
                                  wmr::scenario::ControllerSliceOf(s).nominal_robot.params(),
                                  s.plant.sensor.potentiometer);
  } catch (const std::exception& e) {
    std::cerr << "wmr-firmware-law-reference: " << e.what() << "\n";
    return 2;
  }
  long adc_linear = 0, adc_rotary = 0, wr = 0, wl = 0, torch = 0, omega = 0;
  while (std::cin >> adc_linear >> adc_rotary >> wr >> wl >> torch >> omega) {
    wmr_sim_sensor in{};
    in.adc_linear = static_cast<std::uint16_t>(adc_linear);
    in.adc_rotary = static_cast<std::uint16_t>(adc_rotary);
    in.wheel_right_mrad_s = static_cast<std::int16_t>(wr);
    in.wheel_left_mrad_s = static_cast<std::int16_t>(wl);
    in.torch_length_10um = static_cast<std::uint16_t>(torch);
    in.omega_ref_100urad_s = static_cast<std::int16_t>(omega);
    wmr_law_output out{};
    wmr_law_update(&p, &in, &out);
    wmr_board_setpoint w{};
    wmr_law_to_wire(&out, &w);
    std::cout << w.wheel_right_mrad_s << ' ' << w.wheel_left_mrad_s << ' ' << w.torch_rate_2um_s
              << ' ' << w.s1_100um_s << ' ' << w.s2_mrad_s << ' ' << w.e1_10um << ' ' << w.e2_10um
              << ' ' << w.e3_100urad << '\n';
  }
  return 0;
}
