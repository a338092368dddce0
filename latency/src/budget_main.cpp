// `wmr-latency budget FILE.mcap`: reads a recording with the recorder's own reading code
// (wmr::recorder::LoadRecording / DecodeTopic), joins the four cyclic topics by seq and reports
// the loop budget (budget.hpp); optionally JSON and a gnuplot PNG.

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "budget.hpp"
#include "proc_stats.hpp"
#include "subcommands.hpp"
#include "wmr/app/exit_code.hpp"
#include "wmr/msg/topics.hpp"
#include "wmr/recorder/recording.hpp"

namespace wmr::latency {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

template <class T, class F>
void Join(const recorder::LoadedRecording& r, std::string_view topic, std::uint16_t robot,
          std::map<std::uint64_t, CycleStamps>& cycles, F&& set) {
  if (r.FindChannel(topic) == nullptr) return;
  for (const T& m : recorder::DecodeTopic<T>(r, topic)) {
    if (m.robot_id() != robot) continue;
    CycleStamps& c = cycles[m.seq()];
    c.seq = m.seq();
    set(c, m);
  }
}

std::string Plot(const json& report, const std::vector<CycleStamps>& cycles, double period_ms,
                 const std::string& png) {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) return "gnuplot not found: no plot";
  char tmpl[] = "/tmp/wmr-budget-XXXXXX";
  if (mkdtemp(tmpl) == nullptr) return "no temporary directory: no plot";
  const fs::path tmp(tmpl);
  {
    std::ofstream series(tmp / "series.dat");
    for (const CycleStamps& c : cycles) {
      if (!c.sensor_ns || !c.command_ns) continue;
      const double t = static_cast<double>(c.seq) * period_ms / 1e3;
      const double h1 = static_cast<double>(*c.command_ns - *c.sensor_ns) / 1e6;
      const bool applied = c.truth_ns && c.truth_command_seq && *c.truth_command_seq == c.seq;
      series << t << ' ' << h1 << ' ';
      if (applied) {
        series << static_cast<double>(*c.truth_ns - *c.command_ns) / 1e6 << '\n';
      } else {
        series << "NaN\n";
      }
    }
  }
  std::string pct_plots;
  for (const char* name : {"sensor_to_command", "command_to_applied", "sensor_to_applied"}) {
    std::vector<double> v;
    for (const CycleStamps& c : cycles) {
      const bool applied = c.truth_ns && c.truth_command_seq && *c.truth_command_seq == c.seq;
      const std::string n = name;
      if (n == "sensor_to_command" && c.sensor_ns && c.command_ns) {
        v.push_back(static_cast<double>(*c.command_ns - *c.sensor_ns) / 1e3);
      } else if (n == "command_to_applied" && applied && c.command_ns) {
        v.push_back(static_cast<double>(*c.truth_ns - *c.command_ns) / 1e3);
      } else if (n == "sensor_to_applied" && applied && c.sensor_ns) {
        v.push_back(static_cast<double>(*c.truth_ns - *c.sensor_ns) / 1e3);
      }
    }
    if (v.empty()) continue;
    std::sort(v.begin(), v.end());
    const fs::path dat = tmp / (std::string(name) + ".dat");
    std::ofstream out(dat);
    const double n = static_cast<double>(v.size());
    for (std::size_t k = 0; k < v.size(); ++k) {
      const double p = static_cast<double>(k + 1) / n;
      out << (p >= 1.0 ? std::log10(n) : -std::log10(1.0 - p)) << ' ' << v[k] << '\n';
    }
    if (!pct_plots.empty()) pct_plots += ", ";
    pct_plots += "'" + dat.string() + "' using 1:2 with lines lw 2 title '" + name + "'";
  }
  const json& c = report["cycles"];
  const fs::path script = tmp / "budget.gp";
  std::ofstream(script)
      << "set terminal pngcairo size 1280,1000 noenhanced\n"
      << "set output '" << png << "'\n"
      << "set multiplot layout 2,1 title 'wmr-latency budget: " << report.value("file", "") << " ("
      << c.value("applied_own_command", 0) << " cycles applied their own command, "
      << c.value("applied_older_or_safe_command", 0) << " did not)'\n"
      << "set title 'per cycle (stamp_ns of the writers, CLOCK_MONOTONIC)'\n"
      << "set xlabel 'simulated time t = seq * period [s]'\nset ylabel '[ms]'\nset grid\n"
      << "set key top right\nset yrange [0:*]\n"
      << "plot '" << (tmp / "series.dat").string()
      << "' using 1:2 with points pt 7 ps 0.3 title 'sensor written -> command written', '"
      << (tmp / "series.dat").string()
      << "' using 1:3 with points pt 7 ps 0.3 title 'command written -> plant applied (truth "
         "written)', "
      << period_ms << " with lines dt 2 lc rgb 'black' title 'period'\n"
      << "set title 'percentiles'\nset xlabel 'percentile'\nset ylabel '[us]'\n"
      << "set logscale y\nset autoscale y\nset xrange [0:*]\nset key top left\n"
      << "set xtics ('0' 0, '50' 0.30103, '90' 1, '99' 2, '99.9' 3, '99.99' 4)\n"
      << "plot " << pct_plots << ", " << period_ms * 1e3
      << " with lines dt 2 lc rgb 'black' title 'period'\n"
      << "unset multiplot\n";
  const std::string cmd = "gnuplot '" + script.string() + "' 2>&1";
  const int rc = std::system(cmd.c_str());
  fs::remove_all(tmp);
  return rc == 0 ? "plot written to " + png : "gnuplot failed";
}

void PrintTable(const json& j) {
  const json& c = j["cycles"];
  std::printf(
      "%s: robot %d, period %.3g ms; %zu seqs, %zu with sensor, %zu with command, %zu "
      "with ground truth; %zu applied their own command, %zu an older one or the safe "
      "state\n",
      j.value("file", "").c_str(), j.value("robot_id", 0), j.value("period_ms", 0.0),
      c.value("seqs", std::size_t{0}), c.value("with_sensor", std::size_t{0}),
      c.value("with_command", std::size_t{0}), c.value("with_ground_truth", std::size_t{0}),
      c.value("applied_own_command", std::size_t{0}),
      c.value("applied_older_or_safe_command", std::size_t{0}));
  std::printf("%-20s %8s %9s %9s %9s %9s %9s %9s\n", "hop [us]", "n", "min", "p50", "p90", "p99",
              "max", "p99 %T");
  for (const std::string& name : BudgetHopNames()) {
    const json& h = j["hops"][name];
    const json& u = h["us"];
    const double share =
        h["share_of_period_pct"].is_object() ? h["share_of_period_pct"].value("p99", 0.0) : 0.0;
    std::printf("%-20s %8zu %9.1f %9.1f %9.1f %9.1f %9.1f %8.2f%%\n", name.c_str(),
                u.value("samples", std::size_t{0}), u.value("min", 0.0), u.value("p50", 0.0),
                u.value("p90", 0.0), u.value("p99", 0.0), u.value("max", 0.0), share);
  }
}

}  // namespace

int RunBudget(const BudgetOptions& o) {
  std::map<std::uint64_t, CycleStamps> by_seq;
  try {
    const recorder::LoadedRecording r = recorder::LoadRecording(o.file, o.allow_incomplete);
    Join<msg::SensorSample>(r, msg::kSensorTopic, o.robot_id, by_seq,
                            [](CycleStamps& c, const auto& m) {
                              if (!c.sensor_ns) c.sensor_ns = m.stamp_ns();
                            });
    Join<msg::ControllerState>(r, msg::kControllerStateTopic, o.robot_id, by_seq,
                               [](CycleStamps& c, const auto& m) {
                                 if (!c.state_ns) c.state_ns = m.stamp_ns();
                               });
    Join<msg::Command>(r, msg::kCommandTopic, o.robot_id, by_seq,
                       [](CycleStamps& c, const auto& m) {
                         if (!c.command_ns) c.command_ns = m.stamp_ns();
                       });
    Join<msg::GroundTruth>(r, msg::kGroundTruthTopic, o.robot_id, by_seq,
                           [](CycleStamps& c, const auto& m) {
                             if (!c.truth_ns) {
                               c.truth_ns = m.stamp_ns();
                               c.truth_command_seq = m.command_seq();
                             }
                           });
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wmr-latency budget: %s\n", e.what());
    return wmr::app::ToInt(wmr::app::ExitCode::kBadInput);
  }
  std::vector<CycleStamps> cycles;
  cycles.reserve(by_seq.size());
  for (auto& [seq, c] : by_seq) cycles.push_back(c);
  json j = ComputeBudget(cycles, o.period_ms);
  j["file"] = o.file;
  j["robot_id"] = o.robot_id;
  j["machine"] = MachineJson();
  j["method"] =
      "Every figure is a difference of two writers' stamp_ns (CLOCK_MONOTONIC read just before "
      "write(); one host, so one clock) of the same seq and robot, from the recording. Cycles "
      "missing either stamp (a best-effort sample the recorder did not get) are left out of that "
      "hop. Percentiles are nearest-rank. share_of_period_pct = value / period * 100.";
  if (!o.plot.empty()) j["plot"] = Plot(j, cycles, o.period_ms, o.plot);
  PrintTable(j);
  if (j.contains("plot")) std::printf("%s\n", j["plot"].get<std::string>().c_str());
  if (!o.json.empty()) {
    std::ofstream out(o.json);
    out << j.dump(2) << '\n';
    if (!out) {
      std::fprintf(stderr, "wmr-latency budget: cannot write %s\n", o.json.c_str());
      return wmr::app::ToInt(wmr::app::ExitCode::kError);
    }
  }
  // No cycle with both stamps: the recording cannot give a budget.
  return j["hops"]["sensor_to_command"]["us"].value("samples", 0) > 0
             ? wmr::app::ToInt(wmr::app::ExitCode::kOk)
             : wmr::app::ToInt(wmr::app::ExitCode::kBadInput);
}

}  // namespace wmr::latency
