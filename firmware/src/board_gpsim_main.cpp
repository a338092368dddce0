// wmr-board-gpsim: the main board's firmware in gpsim behind a pty, started like wmr-board-sim
// (--role controller --pty-link P --scenario S [--set k=v] [--stats-file F]), so that a session
// swaps the emulated board for the firmware by its kind alone (launcher/README.md,
// serial-gpsim). A thin shell: it checks that the firmware in the build was assembled with this
// scenario's constants, then replaces itself with `gpsim -i -c wmr_board.stc` (stdin
// /dev/null), the wmr_link module configured through its environment. See firmware/README.md.

#include <fcntl.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "board_constants.hpp"
#include "constants.hpp"
#include "wmr/app/exit_code.hpp"
#include "wmr/scenario/scenario.hpp"

namespace {

namespace fs = std::filesystem;
using wmr::app::ExitCode;

#ifndef WMR_FIRMWARE_DIR
#define WMR_FIRMWARE_DIR ""
#endif

int Fail(ExitCode code, const std::string& what) {
  std::cerr << "wmr-board-gpsim: " << what << "\n";
  return wmr::app::ToInt(code);
}

std::string FindInPath(const std::string& name) {
  if (name.find('/') != std::string::npos) return access(name.c_str(), X_OK) == 0 ? name : "";
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path != nullptr ? path : "");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const std::string p = (dir.empty() ? "." : dir) + "/" + name;
    if (access(p.c_str(), X_OK) == 0) return p;
  }
  return "";
}

std::string ReadFile(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"wmr-board-gpsim: the main board's PIC firmware in gpsim behind a pty"};
  std::string role = "controller";
  std::string pty_link, scenario_path, stats_file, control, pacing = "realtime";
  std::vector<std::string> overrides;
  std::string gpsim = "gpsim";
  fs::path firmware_dir = WMR_FIRMWARE_DIR;
  cli.add_option("--role", role, "the firmware's role: controller (the only one it implements)");
  cli.add_option("--pty-link", pty_link, "make this path a symlink to the pty (the bridge's port)")
      ->required();
  cli.add_option("--scenario", scenario_path,
                 "the session's scenario: its controller constants must be the firmware's")
      ->required();
  cli.add_option("--set", overrides, "override a scenario key")->take_all();
  cli.add_option("--stats-file", stats_file, "gpsim's statistics (JSON) at exit");
  cli.add_option("--control", control,
                 "the run-time control FIFO (lines: stats, quit); default: <pty-link>.ctl");
  cli.add_option("--pacing", pacing, "realtime (simulated time on the wall clock) or free")
      ->check(CLI::IsMember({"realtime", "free"}));
  cli.add_option("--gpsim", gpsim, "the gpsim executable");
  cli.add_option("--firmware-dir", firmware_dir,
                 "the build's firmware folder (wmr_board.stc, law_constants.inc)");
  CLI11_PARSE(cli, argc, argv);

  if (role != "controller") {
    return Fail(ExitCode::kBadInput, "--role " + role +
                                         ": the firmware implements the controller role only "
                                         "(the robot role needs the board's sensors)");
  }
  const fs::path script = firmware_dir / "wmr_board.stc";
  const fs::path constants = firmware_dir / "law_constants.inc";
  if (!fs::exists(script) || !fs::exists(constants)) {
    return Fail(ExitCode::kBadInput,
                "no firmware in " + firmware_dir.string() +
                    " (wmr_board.stc, law_constants.inc): build the target wmr_firmware (needs "
                    "gputils and gpsim-dev: apt-get install gputils gpsim gpsim-dev)");
  }
  try {
    const auto s = wmr::scenario::LoadScenario(scenario_path, overrides);
    const std::string wanted = wmr::firmware::GpasmConstants(wmr::serial::LawParamsFor(
        s.controller, wmr::scenario::ControllerSliceOf(s).nominal_robot.params(),
        s.plant.sensor.potentiometer));
    if (wanted != ReadFile(constants)) {
      return Fail(ExitCode::kBadInput,
                  "the firmware in " + firmware_dir.string() +
                      " was assembled with other controller constants than " + scenario_path +
                      " (and --set) gives: configure the build with "
                      "-DWMR_FIRMWARE_SCENARIO=<this scenario> and rebuild wmr_firmware");
    }
  } catch (const std::exception& e) {
    return Fail(ExitCode::kBadInput, std::string("bad scenario: ") + e.what());
  }
  const std::string gpsim_path = FindInPath(gpsim);
  if (gpsim_path.empty()) {
    return Fail(ExitCode::kBadInput,
                gpsim + " not found (apt-get install gpsim, or --gpsim /path/to/gpsim)");
  }
  if (control.empty()) control = pty_link + ".ctl";
  setenv("WMR_GPSIM_LINK", pty_link.c_str(), 1);
  setenv("WMR_GPSIM_CONTROL", control.c_str(), 1);
  setenv("WMR_GPSIM_PACING", pacing.c_str(), 1);
  if (!stats_file.empty()) {
    setenv("WMR_GPSIM_STATS", stats_file.c_str(), 1);
  } else {
    unsetenv("WMR_GPSIM_STATS");
  }
  // gpsim's command line reads stdin: /dev/null, so that nothing there is taken as a command.
  const int null_fd = open("/dev/null", O_RDONLY);
  if (null_fd < 0 || dup2(null_fd, 0) < 0) {
    return Fail(ExitCode::kError, std::string("/dev/null: ") + std::strerror(errno));
  }
  close(null_fd);
  const std::string script_s = script.string();
  std::vector<char*> args{const_cast<char*>(gpsim_path.c_str()), const_cast<char*>("-i"),
                          const_cast<char*>("-c"), const_cast<char*>(script_s.c_str()), nullptr};
  execv(gpsim_path.c_str(), args.data());
  return Fail(ExitCode::kError, "exec " + gpsim_path + ": " + std::strerror(errno));
}
