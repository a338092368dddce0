// wmr-plot: the paper's figures (tools/plot/plot_samples.gp, gnuplot, PNG) from a recording or a
// samples.csv. See recorder/README.md.

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "wmr/app/child_process.hpp"
#include "wmr/app/exit_code.hpp"
#include "wmr/metrics/samples.hpp"
#include "wmr/recorder/recording.hpp"

namespace {

constexpr int kExitOk = wmr::app::ToInt(wmr::app::ExitCode::kOk);
constexpr int kExitError = wmr::app::ToInt(wmr::app::ExitCode::kError);
constexpr int kExitBadInput = wmr::app::ToInt(wmr::app::ExitCode::kBadInput);

// The script: next to the executable (installed or copied), else in the source tree this was
// built from.
std::filesystem::path FindScript(const char* argv0) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path dir =
      ec ? std::filesystem::path(argv0).parent_path() : self.parent_path();
  for (const auto& p : {dir / "plot_samples.gp", dir / "../share/wmr_hil/plot/plot_samples.gp",
                        std::filesystem::path(WMR_PLOT_SCRIPT)}) {
    if (std::filesystem::is_regular_file(p, ec)) return p;
  }
  throw std::runtime_error("plot_samples.gp not found next to " + dir.string() + " nor at " +
                           WMR_PLOT_SCRIPT);
}

// DIR/parameter_changes.gp: a dashed vertical line and a label at the time of each applied
// parameter change, for the script to load on the time-axis figures.
void WriteChangeMarks(const std::vector<wmr::msg::ParameterAnswer>& applied,
                      const std::filesystem::path& file) {
  std::ofstream gp(file);
  int n = 0;
  for (const auto& a : applied) {
    ++n;
    std::string label = a.message().to_string();
    // "controller.gains.k1=2,controller.gains.q1=3" -> "k1=2,q1=3"; no quote can end the string.
    for (const std::string prefix : {"controller.gains.", "controller."}) {
      for (std::size_t at; (at = label.find(prefix)) != std::string::npos;)
        label.erase(at, prefix.size());
    }
    std::erase(label, '"');
    std::erase(label, '\\');
    char t[64];
    std::snprintf(t, sizeof t, "%.17g", a.applied_t_s());
    gp << "set arrow " << n << " from first " << t << ", graph 0 to first " << t
       << ", graph 1 nohead dt 2 lw 1.5 lc rgb \"dark-violet\" front\n";
    gp << "set label " << n << " \"" << label << " (seq " << a.applied_seq() << ")\" at first " << t
       << ", graph 0.98 rotate by 90 right offset -0.6,0 font \",9\" tc rgb \"dark-violet\" "
          "front\n";
  }
  if (!gp) throw std::runtime_error("cannot write " + file.string());
}

int RunGnuplot(const std::filesystem::path& script, const std::filesystem::path& dir,
               const std::string& title, bool with_changes) {
  // Quotes in the names would end gnuplot's string literals.
  for (const std::string& s : {dir.string(), title}) {
    if (s.find('\'') != std::string::npos) {
      throw std::runtime_error("a folder or title with ' cannot be passed to gnuplot: " + s);
    }
  }
  std::string expr = "dir='" + dir.string() + "'; title='" + title + "'";
  if (with_changes) expr += "; changes='" + (dir / "parameter_changes.gp").string() + "'";
  wmr::app::ChildOptions options;
  options.search_path = true;
  options.own_process_group = false;  // a Ctrl-C stops gnuplot with wmr-plot
  wmr::app::ChildProcess gnuplot("gnuplot", {"gnuplot", "-e", expr, script.string()}, options);
  // No timeout: gnuplot on a few figures takes seconds; the user can interrupt it.
  std::optional<wmr::app::ExitStatus> status;
  while (!(status = gnuplot.Wait(std::chrono::hours(1)))) {
  }
  return status->ShellCode();
}

int Main(int argc, char** argv) {
  CLI::App app{
      "wmr-plot: write the sample table of a recording (or copy a samples.csv) into DIR and draw\n"
      "the paper's figures there with gnuplot (tools/plot/plot_samples.gp, PNG).\n"
      "Exit codes: 0 done, 1 error (gnuplot failed), 2 unreadable input."};
  std::string input;
  std::string out;
  std::string title;
  std::uint16_t robot_id = 1;
  bool allow_incomplete = false;
  app.add_option("INPUT", input, "FILE.mcap or samples.csv")->required();
  app.add_option("--out", out, "output folder (created if missing)")->required();
  app.add_option("--title", title, "figure title (default: the input's name)");
  app.add_option("--robot-id", robot_id, "the robot whose samples to plot (MCAP input)");
  app.add_flag("--allow-incomplete", allow_incomplete, "accept a recording without footer");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }
  const std::filesystem::path dir(out);
  std::filesystem::create_directories(dir);
  std::vector<wmr::metrics::SampleRow> rows;
  std::vector<wmr::msg::ParameterAnswer> applied;
  try {
    if (std::filesystem::path(input).extension() == ".csv") {
      std::ifstream in(input);
      if (!in) throw wmr::recorder::RecordingError(input + ": cannot read");
      try {
        rows = wmr::metrics::ReadCsv(in);
      } catch (const std::runtime_error& e) {
        throw wmr::recorder::RecordingError(input + ": not a samples.csv: " + e.what());
      }
    } else {
      const wmr::recorder::LoadedRecording rec =
          wmr::recorder::LoadRecording(input, allow_incomplete);
      rows = wmr::recorder::JoinRecordedSamples(rec, robot_id).rows;
      applied = wmr::recorder::AppliedParameterChanges(rec, robot_id);
    }
  } catch (const wmr::recorder::RecordingError& e) {
    std::cerr << "wmr-plot: " << e.what() << "\n";
    return kExitBadInput;
  }
  {
    std::ofstream csv(dir / "samples.csv");
    wmr::metrics::WriteCsv(csv, rows);
    if (!csv) throw std::runtime_error("cannot write " + (dir / "samples.csv").string());
  }
  if (!applied.empty()) {
    std::ofstream csv(dir / "parameter_changes.csv");
    wmr::recorder::WriteParameterChangesCsv(applied, csv);
    WriteChangeMarks(applied, dir / "parameter_changes.gp");
  }
  const std::filesystem::path script = FindScript(argv[0]);
  const int rc =
      RunGnuplot(script, dir, title.empty() ? std::filesystem::path(input).stem().string() : title,
                 !applied.empty());
  if (rc != 0) {
    std::cerr << "wmr-plot: gnuplot " << script << " failed (exit " << rc << ")\n";
    return kExitError;
  }
  std::cerr << "wmr-plot: " << rows.size() << " samples";
  if (!applied.empty()) std::cerr << ", " << applied.size() << " parameter changes marked";
  std::cerr << "; figures in " << dir << "\n";
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Main(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "wmr-plot: " << e.what() << "\n";
    return kExitError;
  }
}
