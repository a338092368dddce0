// wmr-firmware-constants: the firmware's constant table (gpasm include) from a scenario, with the
// same LawParamsFor as wmr-board-sim. Run by the build; see firmware/README.md.

#include <CLI/CLI.hpp>
#include <exception>
#include <fstream>
#include <iostream>

#include "board_constants.hpp"
#include "constants.hpp"
#include "wmr/app/exit_code.hpp"
#include "wmr/scenario/scenario.hpp"

int main(int argc, char** argv) {
  using wmr::app::ExitCode;
  CLI::App cli{"wmr-firmware-constants: the PIC firmware's constant table from a scenario"};
  std::string scenario_path;
  std::string out_path;
  std::vector<std::string> overrides;
  cli.add_option("--scenario", scenario_path, "scenario YAML (controller, robot, sensor)")
      ->required();
  cli.add_option("--set", overrides, "override a scenario key")->take_all();
  cli.add_option("--out", out_path, "the gpasm include to write")->required();
  CLI11_PARSE(cli, argc, argv);
  try {
    const auto s = wmr::scenario::LoadScenario(scenario_path, overrides);
    const wmr_law_params p = wmr::serial::LawParamsFor(
        s.controller, wmr::scenario::ControllerSliceOf(s).nominal_robot.params(),
        s.plant.sensor.potentiometer);
    const std::string text = wmr::firmware::GpasmConstants(p);
    std::ofstream f(out_path);
    f << text;
    if (!f) {
      std::cerr << "wmr-firmware-constants: cannot write " << out_path << "\n";
      return wmr::app::ToInt(ExitCode::kError);
    }
  } catch (const std::exception& e) {
    std::cerr << "wmr-firmware-constants: " << e.what() << "\n";
    return wmr::app::ToInt(ExitCode::kBadInput);
  }
  return 0;
}
