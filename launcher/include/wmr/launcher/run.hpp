#pragma once

// `wmr-hil run SESSION --out DIR`: starts a session's processes, supervises them, collects the
// ground truth and the controller state over DDS, and writes DIR/samples.csv, DIR/summary.json.
// launcher/README.md describes the outputs and the exit codes.

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "wmr/app/exit_code.hpp"
#include "wmr/launcher/plan.hpp"

namespace wmr::launcher {

struct RunOptions {
  std::filesystem::path session_file;
  std::filesystem::path out_dir;
  SessionOverrides overrides;  // --domain, --duration, --watchdog, --set-plant, --set-controller
  bool quiet{false};
  std::filesystem::path bin_dir;  // where the components' executables are; empty: default
  // Build-tree paths compiled into wmr-hil, by executable name ("wmr-plant").
  std::map<std::string, std::filesystem::path> compiled_executables;
};

// Runs the session: the plan (MakePlan), its processes supervised (Supervisor), the report
// (MakeReport) written. Returns the launcher's exit code (app::ExitCode: kOk, kError, kBadInput,
// kInterrupted). Messages go to stderr.
int RunSession(const RunOptions& options);

}  // namespace wmr::launcher
