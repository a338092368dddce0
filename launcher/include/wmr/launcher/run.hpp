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

namespace wmr::launcher {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailed = 1;    // a process failed, data is missing, the watchdog fired
inline constexpr int kExitBadInput = 2;  // bad session, command line or installation
inline constexpr int kExitInterrupted = 130;  // SIGINT or SIGTERM to the launcher

struct RunOptions {
  std::filesystem::path session_file;
  std::filesystem::path out_dir;
  std::optional<std::uint32_t> domain_id;
  std::optional<double> duration_s;
  std::optional<double> watchdog_s;
  bool quiet{false};
  std::vector<std::string> set_plant;       // appended to the plant's set:
  std::vector<std::string> set_controller;  // appended to the controller's set:
  std::filesystem::path bin_dir;            // where the components' executables are; empty: default
  // Build-tree paths compiled into wmr-hil, by executable name ("wmr-plant").
  std::map<std::string, std::filesystem::path> compiled_executables;
};

// Runs the session; returns the launcher's exit code. Messages go to stderr.
int RunSession(const RunOptions& options);

}  // namespace wmr::launcher
