// wmr-sim: runs a scenario in-process (no DDS) as fast as the CPU allows, and writes
// DIR/samples.csv and DIR/summary.json.

#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "wmr/app/exit_code.hpp"
#include "wmr/control/controller_config.hpp"
#include "wmr/scenario/scenario.hpp"
#include "wmr/scoring/rows.hpp"
#include "wmr/sim/run.hpp"

namespace {

struct SimOptions {
  std::string scenario_path;
  std::string out_dir;
  std::vector<std::string> overrides;
  std::vector<std::string> changes;
  bool quiet = false;
};

void AddOptions(CLI::App& app, SimOptions& o) {
  app.add_option("SCENARIO", o.scenario_path, "scenario YAML file")->required();
  app.add_option("--out", o.out_dir, "output folder (created if missing)")->required();
  app.add_option("--set", o.overrides,
                 "override a scenario key, e.g. --set controller.gains.k1=0.6")
      ->take_all();
  app.add_option("--change", o.changes,
                 "SEQ:name=value[,name=value...]: change live controller parameters before the "
                 "update of cycle SEQ, as wmr-controller --change does; repeatable")
      ->take_all();
  app.add_flag("-q,--quiet", o.quiet, "print nothing but errors");
}

// summary.json's "scenario" object: what ran.
nlohmann::json ScenarioJson(const wmr::scenario::Scenario& scenario, const SimOptions& o) {
  return {{"name", scenario.name},
          {"file", o.scenario_path},
          {"overrides", o.overrides},
          {"changes", o.changes},
          {"law", wmr::control::LawName(scenario.controller.law)},
          {"switching", wmr::control::SwitchingName(scenario.controller.switching)},
          {"printed_variant", scenario.controller.printed_variant},
          {"disturbance_enabled", scenario.plant.disturbance.enabled},
          {"seed", scenario.plant.disturbance.seed},
          {"errors_from", scenario.plant.sensor.source == wmr::model::ErrorSource::kGeometric
                              ? "geometric"
                              : "potentiometer"}};
}

// Maps the pages of [p, p + n) writable ahead of use, on the caller's thread, without touching
// their contents (MADV_POPULATE_WRITE, Linux 5.14). The loop writes 2.2 MB of rows into fresh
// pages: ~550 page faults on its own thread, ~10 % of its time on this VM. Only an optimisation:
// an older kernel refuses it and the loop takes the faults as before.
void PrefaultForWrite(const void* p, std::size_t n) {
#ifdef MADV_POPULATE_WRITE
  const auto page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
  const auto begin = (reinterpret_cast<std::uintptr_t>(p) + page - 1) / page * page;
  const auto end = (reinterpret_cast<std::uintptr_t>(p) + n) / page * page;
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_POPULATE_WRITE);
#else
  (void)p;
  (void)n;
#endif
}

// DIR/samples.csv, written row by row on its own thread while the loop runs (the rows appear
// in the reserved buffer of RunInto, counted by `done`): formatting ~20 doubles a row overlaps
// the loop on a second core instead of following it. The rows are formatted into a chunk that
// goes to the file in one write(2) when full (no stream buffer: no second copy). kAbort stops it.
//
// The file is made anew, not truncated: removing the old one frees its pages on this thread
// (~1.5 ms for 5.7 MB, formerly at the open on the loop's thread), and ext4 flushes a file
// truncated to zero when it is closed (auto_da_alloc), which stalled the exit path.
class CsvWriter {
 public:
  static constexpr std::size_t kAbort = static_cast<std::size_t>(-1);
  static constexpr std::size_t kChunk = std::size_t{128} << 10;

  CsvWriter(std::filesystem::path file, const wmr::metrics::SampleRow* rows, std::size_t count)
      : file_(std::move(file)),
        chunk_(new char[kChunk]),  // not value-initialised: every byte is written before use
        thread_([this, rows, count] { error_ = Write(rows, count); }) {}
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;
  ~CsvWriter() { Abort(); }

  std::atomic<std::size_t>& done() { return done_; }
  void Abort() {
    if (thread_.joinable()) {
      done_.store(kAbort, std::memory_order_release);
      done_.notify_all();
      thread_.join();
    }
  }
  /// Waits for the last row; an empty string when every row was written and the file closed
  /// cleanly, else what went wrong.
  std::string Finish() {
    if (thread_.joinable()) thread_.join();
    return error_;
  }

 private:
  // The whole of [p, p + n) into fd, through short writes and signals; 0 or errno.
  static int WriteAll(int fd, const char* p, std::size_t n) {
    while (n > 0) {
      const ssize_t w = ::write(fd, p, n);
      if (w < 0) {
        if (errno == EINTR) continue;
        return errno;
      }
      p += w;
      n -= static_cast<std::size_t>(w);
    }
    return 0;
  }

  std::string Failed(const char* what, int err) const {
    return std::string(what) + " " + file_.string() + ": " + std::strerror(err);
  }

  std::string Write(const wmr::metrics::SampleRow* rows, std::size_t count) {
    std::error_code ec;
    std::filesystem::remove(file_, ec);  // false without an error when there was none
    if (ec) return "cannot replace " + file_.string() + ": " + ec.message();
    const int fd = ::open(file_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd < 0) return Failed("cannot create", errno);
    PrefaultForWrite(rows, count * sizeof(wmr::metrics::SampleRow));  // ahead of the loop
    char* const begin = chunk_.get();
    char* p = begin;
    const std::string& header = wmr::metrics::CsvHeader();
    std::memcpy(p, header.data(), header.size());
    p += header.size();
    *p++ = '\n';
    std::size_t seen = 0;
    int err = 0;
    while (seen < count && err == 0) {
      const std::size_t available = done_.load(std::memory_order_acquire);
      if (available == kAbort) break;
      if (available == seen) {
        done_.wait(seen, std::memory_order_acquire);
        continue;
      }
      for (; seen < available && err == 0; ++seen) {
        if (static_cast<std::size_t>(begin + kChunk - p) < wmr::metrics::kCsvRowMaxChars) {
          err = WriteAll(fd, begin, static_cast<std::size_t>(p - begin));
          p = begin;
        }
        p = wmr::metrics::FormatCsvRow(rows[seen], p);
      }
    }
    if (err == 0 && seen == count) err = WriteAll(fd, begin, static_cast<std::size_t>(p - begin));
    const int closed = ::close(fd);
    if (err != 0) return Failed("cannot write", err);
    if (closed != 0) return Failed("cannot close", errno);
    return seen == count ? "" : "stopped before the last row of " + file_.string();
  }

  const std::filesystem::path file_;
  std::unique_ptr<char[]> chunk_;
  std::atomic<std::size_t> done_{0};
  std::string error_;
  std::thread thread_;  // last: started once every member it uses exists
};

// DIR (created) or false with the reason on stderr.
bool MakeOutputDir(const std::string& out_dir) {
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) {
    std::cerr << "wmr-sim: cannot create " << out_dir << ": " << ec.message() << "\n";
    return false;
  }
  return true;
}

void PrintReport(const wmr::scenario::Scenario& scenario, const wmr::metrics::Summary& summary,
                 double wall_s, const std::filesystem::path& dir) {
  std::printf("wmr-sim: %s: %.0f s of robot time in %.1f ms (%.0fx real time)\n",
              scenario.name.c_str(), scenario.duration_s, wall_s * 1e3,
              scenario.duration_s / wall_s);
  if (summary.convergence_time_s) {
    std::printf("  converged at %.2f s; max after: e1 %.3f mm, e2 %.3f mm, e3 %.3f deg\n",
                *summary.convergence_time_s, summary.max_abs_error_after_convergence->e1_mm,
                summary.max_abs_error_after_convergence->e2_mm,
                summary.max_abs_error_after_convergence->e3_deg);
  } else {
    std::printf("  did not converge (final e1 %.3f mm, e2 %.3f mm, e3 %.3f deg)\n",
                summary.final_error.e1_mm, summary.final_error.e2_mm, summary.final_error.e3_deg);
  }
  std::printf("  wheel sign changes in the first 5 s: right %d, left %d\n",
              summary.sign_changes_right_first, summary.sign_changes_left_first);
  std::printf("  wrote %s and %s\n", (dir / "samples.csv").c_str(), (dir / "summary.json").c_str());
}

int Main(int argc, char** argv) {
  CLI::App app{
      "wmr-sim: run a wmr-hil scenario in-process (plant + controller, no DDS) and write\n"
      "DIR/samples.csv (10 ms samples) and DIR/summary.json (convergence, errors, chattering).\n"
      "Scenario keys: sim/README.md."};
  SimOptions o;
  AddOptions(app, o);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? wmr::app::ToInt(wmr::app::ExitCode::kOk)
                            : wmr::app::ToInt(wmr::app::ExitCode::kBadInput);
  }
  wmr::scenario::Scenario scenario;
  try {
    scenario = wmr::scenario::LoadScenario(o.scenario_path, o.overrides);
  } catch (const std::exception& e) {
    std::cerr << "wmr-sim: bad scenario: " << e.what() << "\n";
    return wmr::app::ToInt(wmr::app::ExitCode::kBadInput);
  }
  std::vector<wmr::control::ParameterChange> changes;
  try {
    changes = wmr::control::CheckedScheduledChanges(o.changes, scenario.controller);
  } catch (const std::exception& e) {
    std::cerr << "wmr-sim: bad --change: " << e.what() << "\n";
    return wmr::app::ToInt(wmr::app::ExitCode::kBadInput);
  }

  if (!MakeOutputDir(o.out_dir)) return wmr::app::ToInt(wmr::app::ExitCode::kError);
  const std::filesystem::path dir(o.out_dir);
  wmr::sim::RunResult result;
  const std::size_t rows = scenario.Steps() + 1;
  result.rows.reserve(rows);  // RunInto keeps this buffer: the writer reads it as rows appear
  CsvWriter csv(dir / "samples.csv", result.rows.data(), rows);

  const auto t0 = std::chrono::steady_clock::now();
  wmr::sim::RunInto(scenario, result, &csv.done(), changes);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const wmr::metrics::SummaryOptions options = wmr::scoring::SummaryOptionsFor(scenario.plant);
  const wmr::metrics::Summary summary = wmr::metrics::Summarize(result.rows, options);
  nlohmann::json j = wmr::metrics::ToJson(summary, options);
  j["scenario"] = ScenarioJson(scenario, o);
  j["runner"] = {{"kind", "in-process"},
                 {"wall_time_s", wall_s},
                 {"speed_vs_real_time", scenario.duration_s / wall_s},
                 {"rejected_commands", result.rejected_commands},
                 {"invalid_measurements", result.invalid_measurements}};
  // A fresh file, as samples.csv: truncating the old one costs an ext4 flush at its close.
  std::error_code removed;
  std::filesystem::remove(dir / "summary.json", removed);
  std::ofstream json(dir / "summary.json");
  json << j.dump(2) << "\n";
  json.close();
  const std::string csv_error = csv.Finish();
  if (!csv_error.empty() || !json) {
    std::cerr << "wmr-sim: " << (csv_error.empty() ? "cannot write into " + o.out_dir : csv_error)
              << "\n";
    return wmr::app::ToInt(wmr::app::ExitCode::kError);
  }
  if (!o.quiet) PrintReport(scenario, summary, wall_s, dir);
  return wmr::app::ToInt(wmr::app::ExitCode::kOk);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Main(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "wmr-sim: " << e.what() << "\n";
    return wmr::app::ToInt(wmr::app::ExitCode::kError);
  }
}
