// wmr-hil: runs a session (plant, controller, ... as separate processes over DDS) and writes
// DIR/samples.csv and DIR/summary.json. launcher/README.md: session keys, outputs, exit codes.

#include <CLI/CLI.hpp>
#include <iostream>

#include "wmr/app/cli_checks.hpp"
#include "wmr/dds/participant_factory.hpp"
#include "wmr/launcher/recorder_client.hpp"
#include "wmr/launcher/run.hpp"
#include "wmr/launcher/set.hpp"
#include "wmr/launcher/tool_target.hpp"

namespace {

int Main(int argc, char** argv) {
  CLI::App app{
      "wmr-hil: run a wmr-hil session: its processes (wmr-plant, wmr-controller, ...) over DDS,\n"
      "supervised, and DIR/samples.csv + DIR/summary.json from what they published.\n"
      "Session keys, outputs and exit codes: launcher/README.md."};
  app.require_subcommand(1);
  wmr::launcher::RunOptions o;
  CLI::App* run = app.add_subcommand("run", "run one session file");
  std::string session;
  std::string out;
  std::string bin_dir;
  std::uint32_t domain = 0;
  double duration = 0;
  double watchdog = 0;
  run->add_option("SESSION", session, "session YAML file (sessions/*.yaml)")->required();
  run->add_option("--out", out, "output folder (created if missing)")->required();
  auto* domain_opt = run->add_option("--domain", domain, "DDS domain id (overrides domain_id)");
  auto* duration_opt =
      run->add_option("--duration", duration, "robot time to run [s] (overrides duration_s)");
  auto* watchdog_opt = run->add_option(
      "--watchdog", watchdog, "wall-clock bound on the whole session [s] (overrides watchdog_s)");
  run->add_flag("-q,--quiet", o.quiet, "no progress lines; errors only");
  std::string security;
  run->add_option("--security", security,
                  "DDS Security for every process: the PKI folder made by scripts/make-pki.sh "
                  "(overrides dds_security)");
  run->add_option("--set-plant", o.overrides.set_plant, "extra --set key=value for the plant")
      ->take_all();
  run->add_option("--set-controller", o.overrides.set_controller,
                  "extra --set key=value for the controller")
      ->take_all();
  run->add_option("--bin-dir", bin_dir,
                  "folder holding wmr-plant, wmr-controller, ... (default: the build tree)");
  wmr::launcher::RecorderRequestOptions rec;
  CLI::App* recorder = app.add_subcommand(
      "recorder", "ask a running wmr-record to pause, resume, split, snapshot or give its status");
  std::string rec_target;
  double rec_timeout = 5.0;
  recorder->add_option("SESSION_OR_DOMAIN", rec_target, "a session file, or a DDS domain id")
      ->required();
  recorder->add_option("COMMAND", rec.command, "pause, resume, split, snapshot or status")
      ->required()
      ->check(CLI::IsMember({"pause", "resume", "split", "snapshot", "status"}));
  recorder->add_option("--name", rec.recorder, "the recorder's --name (default wmr-record)");
  recorder->add_option("--reason", rec.reason, "free text, kept in the file with the request");
  recorder->add_option("--timeout", rec_timeout, "seconds to wait for the recorder and its answer")
      ->check(wmr::app::NumberIn(0.1, 600));
  wmr::launcher::SetOptions so;
  CLI::App* set = app.add_subcommand(
      "set", "change live parameters of a running wmr-controller and print its answer");
  set->add_option("SESSION_OR_DOMAIN", so.target,
                  "the running session's file (its domain, robot, profiles) or a DDS domain id")
      ->required();
  set->add_option("ASSIGNMENTS", so.assignments,
                  "name=value ..., e.g. controller.gains.k1=2.0 controller.switching=sgn "
                  "(applied together or not at all)")
      ->required();
  std::uint64_t at_seq = 0;
  std::uint16_t robot = 1;
  auto* at_seq_opt = set->add_option("--at-seq", at_seq,
                                     "apply before the update of this sample (default: the next)");
  auto* robot_opt = set->add_option("--robot", robot, "robot id (default: the session's, else 1)");
  set->add_option("--profiles", so.profiles, "Fast DDS XML profiles file (default: the session's)");
  int readers = 1;
  auto* readers_opt = set->add_option(
      "--readers", readers,
      "wmr/parameter_request readers to wait for (default: 1, with a session 2 if it records)");
  std::string process;
  auto* process_opt = set->add_option(
      "--process", process,
      "the process the request is for (default: the session's controller: wmr-serial-bridge for a "
      "board, else wmr-controller)");
  set->add_option("--timeout", so.timeout_s,
                  "seconds to wait for the controller, then for the answer")
      ->check(wmr::app::PositiveUpTo(3600))
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return wmr::app::ToInt(rc == 0 ? wmr::app::ExitCode::kOk : wmr::app::ExitCode::kBadInput);
  }
  if (recorder->parsed()) {
    try {
      rec.target = wmr::launcher::ResolveToolTarget(rec_target);
    } catch (const std::exception& e) {
      std::cerr << "wmr-hil recorder: " << e.what() << "\n";
      return wmr::app::ToInt(wmr::app::ExitCode::kBadInput);
    }
    rec.timeout = std::chrono::milliseconds(static_cast<long long>(rec_timeout * 1e3));
    return wmr::launcher::SendRecorderRequest(rec, std::cout, std::cerr);
  }
  if (set->parsed()) {
    if (*at_seq_opt) so.at_seq = at_seq;
    if (*robot_opt) so.robot_id = robot;
    if (*readers_opt) so.readers = readers;
    if (*process_opt) so.process = process;
    return wmr::launcher::RunSet(so);
  }
  o.session_file = session;
  o.out_dir = out;
  o.bin_dir = bin_dir;
  o.overrides.dds_security = security;
  if (*domain_opt) o.overrides.domain_id = domain;
  if (*duration_opt) o.overrides.duration_s = duration;
  if (*watchdog_opt) o.overrides.watchdog_s = watchdog;
#ifdef WMR_LAUNCHER_PLANT_EXE
  o.compiled_executables["wmr-plant"] = WMR_LAUNCHER_PLANT_EXE;
#endif
#ifdef WMR_LAUNCHER_CONTROLLER_EXE
  o.compiled_executables["wmr-controller"] = WMR_LAUNCHER_CONTROLLER_EXE;
#endif
#ifdef WMR_LAUNCHER_RECORDER_EXE
  o.compiled_executables["wmr-record"] = WMR_LAUNCHER_RECORDER_EXE;
#endif
#ifdef WMR_LAUNCHER_BOARD_SIM_EXE
  o.compiled_executables["wmr-board-sim"] = WMR_LAUNCHER_BOARD_SIM_EXE;
#endif
#ifdef WMR_LAUNCHER_BOARD_GPSIM_EXE
  o.compiled_executables["wmr-board-gpsim"] = WMR_LAUNCHER_BOARD_GPSIM_EXE;
#endif
#ifdef WMR_LAUNCHER_SERIAL_BRIDGE_EXE
  o.compiled_executables["wmr-serial-bridge"] = WMR_LAUNCHER_SERIAL_BRIDGE_EXE;
#endif
  return wmr::launcher::RunSession(o);
}

}  // namespace

int main(int argc, char** argv) {
  int rc = wmr::app::ToInt(wmr::app::ExitCode::kError);
  try {
    rc = Main(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "wmr-hil: " << e.what() << "\n";
  }
  // RunSession's participant is gone by now; skip Fast DDS's 100 ms exit sleep.
  wmr::dds::ExitProcess(rc);
}
