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
  std::string trig_path;
  unsigned trig_org = 0x1400;
  std::vector<std::string> overrides;
  cli.add_option("--scenario", scenario_path, "scenario YAML (controller, robot, sensor)")
      ->required();
  cli.add_option("--set", overrides, "override a scenario key")->take_all();
  cli.add_option("--out", out_path, "the gpasm include of constants to write")->required();
  cli.add_option("--trig-out", trig_path, "the gpasm include of the trig table to write");
  cli.add_option("--trig-org", trig_org, "the trig table's program address");
  CLI11_PARSE(cli, argc, argv);
  try {
    const auto s = wmr::scenario::LoadScenario(scenario_path, overrides);
    const wmr_law_params p = wmr::serial::LawParamsFor(
        s.controller, wmr::scenario::ControllerSliceOf(s).nominal_robot.params(),
        s.plant.sensor.potentiometer);
    const auto write = [](const std::string& path, const std::string& text) {
      std::ofstream f(path);
      f << text;
      return static_cast<bool>(f);
    };
    if (!write(out_path, wmr::firmware::GpasmConstants(p))) {
      std::cerr << "wmr-firmware-constants: cannot write " << out_path << "\n";
      return wmr::app::ToInt(ExitCode::kError);
    }
    if (!trig_path.empty() && !write(trig_path, wmr::firmware::GpasmTrigTable(p, trig_org))) {
      std::cerr << "wmr-firmware-constants: cannot write " << trig_path << "\n";
      return wmr::app::ToInt(ExitCode::kError);
    }
  } catch (const std::exception& e) {
    std::cerr << "wmr-firmware-constants: " << e.what() << "\n";
    return wmr::app::ToInt(ExitCode::kBadInput);
  }
  return 0;
}
