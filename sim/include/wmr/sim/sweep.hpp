#pragma once
// Parameter sweeps: a scenario run in-process once per parameter set of a grid or of a seeded
// random sample, on a pool of threads, each run a pure function of its parameter set (no shared
// mutable state), summarised to one table row. The sweep file (keys in sim/README.md, "Sweeps")
// is read as strictly as a scenario: unknown keys, bad ranges and non-finite values are errors
// naming the file and the key. The sensitivity measure of the paper's claim (ii) is computed
// from the table (SweepStatistics).

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "wmr/scenario/scenario.hpp"
#include "wmr/sim/run.hpp"

namespace wmr::sim {

enum class SweepMode : std::uint8_t { kGrid, kRandom };
enum class Spacing : std::uint8_t { kLinear, kLog };

/// One swept scenario key: either numbers between `from` and `to` (absolute, or `scale` times
/// the scenario's own value `nominal`), or a list of values written as in the scenario file.
struct SweepParameter {
  std::string key;                  ///< a scenario key path, e.g. controller.gains.k1
  std::vector<std::string> values;  ///< `values:`; empty for a numeric range
  double from{0}, to{0};            ///< absolute bounds (scale × nominal for `scale:`)
  std::optional<double> nominal;    ///< the scenario's value when the range is a `scale:`
  Spacing spacing{Spacing::kLog};
  std::size_t count{0};  ///< grid points (grid mode with a range)
};

struct SweepSpec {
  std::string file;  ///< the sweep file, for messages
  std::string name;
  std::string description;
  std::string scenario_path;  ///< resolved against the sweep file's folder
  SweepMode mode{SweepMode::kGrid};
  std::size_t samples{0};  ///< random mode
  std::uint64_t seed{0};   ///< random mode
  std::vector<SweepParameter> parameters;
};

/// Reads a sweep file. Throws config::ConfigError naming the file and the key.
SweepSpec LoadSweepSpec(const std::string& path);
/// The same for a sweep's text held in memory, read as if it were the file `path`.
SweepSpec LoadSweepSpecFromString(const std::string& yaml, const std::string& path);

/// Grid: every combination, the last parameter varying fastest. Random: `samples` sets; the
/// value of parameter j in set i is a pure function of (seed, i, j), so two sweep files with the
/// same seed, sample count and parameter ranges draw the same relative factors for their j-th
/// parameters (a paired comparison). Each value as the text of a scenario override.
std::vector<std::vector<std::string>> ExpandSweep(const SweepSpec& spec);

/// The figures of one run (summary.json's definitions, sim/README.md).
struct SweepFigures {
  bool converged{false};
  double convergence_time_s{0};
  double max_e1_mm{0}, max_e2_mm{0}, max_e3_deg{0};  ///< after convergence
  double welding_speed_rms_error_mm_s{0};            ///< after convergence
  double final_e1_mm{0}, final_e2_mm{0}, final_e3_deg{0};
  int wheel_sign_changes_after{0};  ///< right + left, after convergence
  double peak_torque_nm{0};         ///< max over both wheels
  std::uint64_t rejected_commands{0};
};

struct SweepTable {
  SweepSpec spec;
  std::vector<std::vector<std::string>> points;  ///< ExpandSweep(spec)
  std::vector<SweepFigures> figures;             ///< one per point, same order
};

/// Builds every run's scenario first (a value the scenario rejects is a config::ConfigError
/// naming the sweep file, the parameter and the value; nothing has run then), then runs them on
/// `threads` threads (0: std::thread::hardware_concurrency()). The table does not depend on the
/// thread count.
SweepTable RunSweep(const SweepSpec& spec, unsigned threads);

/// The figures of one finished run.
SweepFigures FiguresOf(const scenario::Scenario& s, const RunResult& result);

/// sweep.csv: header `run,<key>...,converged,convergence_time_s,max_e1_mm,max_e2_mm,max_e3_deg,
/// welding_speed_rms_error_mm_s,final_e1_mm,final_e2_mm,final_e3_deg,wheel_sign_changes_after,
/// peak_torque_nm,rejected_commands`; figures after convergence empty when the run never
/// converged; numbers in their shortest form that reads back exactly.
void WriteSweepCsv(std::ostream& out, const SweepTable& table);

/// The sensitivity of the table (sim/README.md, "Sensitivity"): runs, converged fraction, and
/// for each figure over the converged runs the nearest-rank p10, p50, p90 and the spreads
/// p90 - p10 (the figure's unit) and p90 / p10.
nlohmann::json SweepStatistics(const SweepTable& table);

/// The shortest decimal text that reads back to exactly v (std::to_chars).
std::string ShortestText(double v);

}  // namespace wmr::sim
