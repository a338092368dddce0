// wmr-sweep: runs a scenario in-process once per parameter set of a sweep file (a grid or a
// seeded random sample) on a pool of threads, and writes DIR/sweep.csv (one row per run),
// DIR/sweep.json (the sensitivity statistics and how fast it ran) and, for a two-parameter grid
// of numbers, heat maps (tools/plot/plot_sweep.gp, gnuplot). sim/README.md, "Sweeps".

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <thread>

#include "wmr/app/child_process.hpp"
#include "wmr/app/exit_code.hpp"
#include "wmr/config/yaml_reader.hpp"
#include "wmr/sim/sweep.hpp"

namespace {

constexpr int kExitOk = wmr::app::ToInt(wmr::app::ExitCode::kOk);
constexpr int kExitError = wmr::app::ToInt(wmr::app::ExitCode::kError);
constexpr int kExitBadInput = wmr::app::ToInt(wmr::app::ExitCode::kBadInput);

struct SweepOptions {
  std::string spec_path;
  std::string out_dir;
  unsigned threads = 0;
  bool no_plot = false;
  bool quiet = false;
};

// The script: next to the executable, else in the source tree this was built from.
std::filesystem::path FindScript() {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  for (const auto& p :
       {self.parent_path() / "plot_sweep.gp", std::filesystem::path(WMR_SWEEP_PLOT_SCRIPT)}) {
    if (!ec && std::filesystem::is_regular_file(p)) return p;
  }
  throw std::runtime_error(std::string("plot_sweep.gp not found (looked beside the executable "
                                       "and at ") +
                           WMR_SWEEP_PLOT_SCRIPT + ")");
}

// A short tic label: the factor of the scenario's value for a scale, else the value.
std::string TicLabel(const wmr::sim::SweepParameter& p, const std::string& value) {
  const double v = std::stod(value);
  char buf[32];
  if (p.nominal) {
    std::snprintf(buf, sizeof buf, "%.3g", v / *p.nominal);
  } else {
    std::snprintf(buf, sizeof buf, "%.3g", v);
  }
  return buf;
}

std::string AxisLabel(const wmr::sim::SweepParameter& p) {
  if (!p.nominal) return p.key;
  return p.key + " / " + wmr::sim::ShortestText(*p.nominal) + " (scenario value)";
}

// DIR/heatmap.dat (ix iy x y convergence_time_s max_e2_mm welding_speed_rms_error_mm_s, NaN
// where the run never converged) and the three PNGs. Only for a grid of two numeric ranges.
// Returns false (reason on stderr) if gnuplot failed.
bool DrawHeatMaps(const wmr::sim::SweepTable& t, const std::filesystem::path& dir) {
  const auto& px = t.spec.parameters[0];
  const auto& py = t.spec.parameters[1];
  {
    std::ofstream dat(dir / "heatmap.dat");
    dat << "# ix iy " << px.key << " " << py.key
        << " convergence_time_s max_e2_mm welding_speed_rms_error_mm_s\n";
    for (std::size_t i = 0; i < t.points.size(); ++i) {
      const auto& f = t.figures[i];
      const auto fig = [&](double v) { return f.converged ? wmr::sim::ShortestText(v) : "NaN"; };
      dat << i / py.count << " " << i % py.count << " " << t.points[i][0] << " " << t.points[i][1]
          << " " << fig(f.convergence_time_s) << " " << fig(f.max_e2_mm) << " "
          << fig(f.welding_speed_rms_error_mm_s) << "\n";
    }
    if (!dat) {
      std::cerr << "wmr-sweep: cannot write " << (dir / "heatmap.dat") << "\n";
      return false;
    }
  }
  const auto tics = [&](const wmr::sim::SweepParameter& p, std::size_t column) {
    std::string s;
    for (std::size_t k = 0; k < p.count; ++k) {
      const std::size_t row = column == 0 ? k * py.count : k;
      s += (k ? ", " : "") + std::string("\"") + TicLabel(p, t.points[row][column]) + "\" " +
           std::to_string(k);
    }
    return s;
  };
  const std::string title = t.spec.name;
  for (const std::string& s : {dir.string(), title, AxisLabel(px), AxisLabel(py)}) {
    if (s.find('\'') != std::string::npos) {
      std::cerr << "wmr-sweep: a ' in " << s << " cannot be passed to gnuplot: no heat maps\n";
      return false;
    }
  }
  const std::string expr = "dir='" + dir.string() + "'; title='" + title + "'; xl='" +
                           AxisLabel(px) + "'; yl='" + AxisLabel(py) + "'; xt='" + tics(px, 0) +
                           "'; yt='" + tics(py, 1) + "'";
  wmr::app::ChildOptions options;
  options.search_path = true;
  options.own_process_group = false;
  wmr::app::ChildProcess gnuplot("gnuplot", {"gnuplot", "-e", expr, FindScript().string()},
                                 options);
  std::optional<wmr::app::ExitStatus> status;
  while (!(status = gnuplot.Wait(std::chrono::hours(1)))) {
  }
  if (status->ShellCode() != 0) {
    std::cerr << "wmr-sweep: gnuplot failed (exit " << status->ShellCode() << ")\n";
    return false;
  }
  return true;
}

int Main(int argc, char** argv) {
  CLI::App app{
      "wmr-sweep: run a scenario in-process once per parameter set of SWEEP (a grid or a seeded\n"
      "random sample, on all cores) and write DIR/sweep.csv (one row per run), DIR/sweep.json\n"
      "(sensitivity statistics) and, for a grid of two numeric parameters, heat maps.\n"
      "Sweep keys: sim/README.md. Exit codes: 0 done, 1 outputs not written, 2 bad input."};
  SweepOptions o;
  app.add_option("SWEEP", o.spec_path, "sweep YAML file")->required();
  app.add_option("--out", o.out_dir, "output folder (created if missing)")->required();
  app.add_option("--threads", o.threads, "worker threads (default: every core)");
  app.add_flag("--no-plot", o.no_plot, "write no heat maps");
  app.add_flag("-q,--quiet", o.quiet, "print nothing but errors");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }
  wmr::sim::SweepSpec spec;
  try {
    spec = wmr::sim::LoadSweepSpec(o.spec_path);
  } catch (const wmr::config::ConfigError& e) {
    std::cerr << "wmr-sweep: bad sweep: " << e.what() << "\n";
    return kExitBadInput;
  }
  const unsigned threads =
      o.threads ? o.threads : std::max(1u, std::thread::hardware_concurrency());
  const auto t0 = std::chrono::steady_clock::now();
  wmr::sim::SweepTable table;
  try {
    table = wmr::sim::RunSweep(spec, threads);
  } catch (const wmr::config::ConfigError& e) {
    std::cerr << "wmr-sweep: bad sweep: " << e.what() << "\n";
    return kExitBadInput;
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const std::filesystem::path dir(o.out_dir);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    std::cerr << "wmr-sweep: cannot create " << dir << ": " << ec.message() << "\n";
    return kExitError;
  }
  nlohmann::json j = wmr::sim::SweepStatistics(table);
  j["file"] = o.spec_path;
  j["runner"] = {{"threads", threads},
                 {"wall_time_s", wall_s},
                 {"runs_per_s", static_cast<double>(table.figures.size()) / wall_s}};
  {
    std::ofstream csv(dir / "sweep.csv");
    wmr::sim::WriteSweepCsv(csv, table);
    std::ofstream json(dir / "sweep.json");
    json << j.dump(2) << "\n";
    if (!csv || !json) {
      std::cerr << "wmr-sweep: cannot write into " << dir << "\n";
      return kExitError;
    }
  }
  const bool heat_maps = spec.mode == wmr::sim::SweepMode::kGrid && spec.parameters.size() == 2 &&
                         spec.parameters[0].values.empty() && spec.parameters[1].values.empty();
  if (heat_maps && !o.no_plot && !DrawHeatMaps(table, dir)) return kExitError;
  if (!o.quiet) {
    std::printf("wmr-sweep: %s: %zu runs in %.2f s on %u threads (%.1f runs/s); %zu converged\n",
                spec.name.c_str(), table.figures.size(), wall_s, threads,
                static_cast<double>(table.figures.size()) / wall_s,
                j["converged"].get<std::size_t>());
    std::printf("  wrote %s%s\n", (dir / "sweep.csv").c_str(),
                heat_maps && !o.no_plot ? " and heat maps" : "");
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Main(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "wmr-sweep: " << e.what() << "\n";
    return kExitError;
  }
}
