#include "wmr/sim/sweep.hpp"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cmath>
#include <exception>
#include <filesystem>
#include <mutex>
#include <ostream>
#include <sstream>
#include <thread>

#include "wmr/config/yaml_reader.hpp"
#include "wmr/metrics/percentile.hpp"
#include "wmr/metrics/summary.hpp"
#include "wmr/scoring/rows.hpp"

namespace wmr::sim {
namespace {

// Grids and samples beyond this are a typing error, not a sweep (a 140 s run takes ~30 ms).
constexpr std::size_t kMaxRuns = 1'000'000;

// The scenario's value at a dotted key path, if it is a number (the tree is only read).
std::optional<double> NumberAt(const YAML::Node& root, const std::string& key) {
  YAML::Node node = root;  // a handle; reset() moves it without writing into the tree
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    const std::string part = key.substr(start, dot == std::string::npos ? dot : dot - start);
    if (!node.IsMap()) return std::nullopt;
    const YAML::Node& map = node;
    const YAML::Node child = map[part];  // const lookup: creates nothing
    if (!child) return std::nullopt;
    node.reset(child);
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  double v = 0.0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, v) || !std::isfinite(v)) {
    return std::nullopt;
  }
  return v;
}

std::string Quoted(double v) { return "'" + ShortestText(v) + "'"; }

std::string Flow(const YAML::Node& node) {
  YAML::Emitter out;
  out << YAML::Flow << node;
  return out.c_str();
}

// `values` (a list of scalars, which MapReader has no reader for) is taken out of the map by the
// caller and passed apart; m reads the rest.
SweepParameter ReadParameter(config::MapReader& m, const YAML::Node& values,
                             const YAML::Node& scenario_root, SweepMode mode) {
  SweepParameter p;
  p.key = m.String("key");
  if (p.key.empty() || p.key.find('=') != std::string::npos || p.key.front() == '.' ||
      p.key.back() == '.') {
    m.Fail("key", "= '" + p.key + "': must be a scenario key path such as controller.gains.k1");
  }
  const int kinds =
      (m.Has("scale") ? 1 : 0) + (m.Has("range") ? 1 : 0) + (values.IsDefined() ? 1 : 0);
  if (kinds != 1) m.Fail("key", "= '" + p.key + "': give exactly one of scale, range, values");
  if (values.IsDefined()) {
    if (!values.IsSequence() || values.size() == 0) {
      m.Fail("values", "= " + Flow(values) + ": must be a non-empty list of values");
    }
    for (const auto& item : values) {
      if (!item.IsScalar() || item.Scalar().empty()) {
        m.Fail("values", "= " + Flow(values) + ": every element must be a number or a name");
      }
      p.values.push_back(item.Scalar());
    }
    return p;
  }
  const bool relative = m.Has("scale");
  const std::string bounds_key = relative ? "scale" : "range";
  const std::vector<double> b = m.Numbers(bounds_key, 2);
  p.spacing =
      m.Choice("spacing", {"log", "linear"}, "log") == "log" ? Spacing::kLog : Spacing::kLinear;
  if (b[0] > b[1]) {
    m.Fail(bounds_key, "= [" + ShortestText(b[0]) + ", " + ShortestText(b[1]) +
                           "]: the first bound must not exceed the second");
  }
  if ((p.spacing == Spacing::kLog || relative) && b[0] <= 0.0) {
    m.Fail(bounds_key, "= [" + ShortestText(b[0]) + ", " + ShortestText(b[1]) +
                           "]: must be > 0 (a log spacing or a scale factor)");
  }
  if (relative) {
    p.nominal = NumberAt(scenario_root, p.key);
    if (!p.nominal) {
      m.Fail("scale", "the scenario has no number at " + p.key + " to scale");
    }
    if (*p.nominal <= 0.0 && p.spacing == Spacing::kLog) {
      m.Fail("scale", "the scenario's " + p.key + " = " + Quoted(*p.nominal) +
                          " is not > 0: a log-spaced scale needs a positive value");
    }
  }
  p.from = relative ? b[0] * *p.nominal : b[0];
  p.to = relative ? b[1] * *p.nominal : b[1];
  if (!std::isfinite(p.from) || !std::isfinite(p.to)) {
    m.Fail(bounds_key, "gives a non-finite value for " + p.key);
  }
  if (mode == SweepMode::kGrid) {
    const std::uint64_t count = m.Unsigned("count", 0);
    if (count == 0 || count > 10'000)
      m.Fail("count", "= " + std::to_string(count) + ": must be 1..10000 grid points");
    if (count == 1 && b[0] != b[1]) m.Fail("count", "= 1: needs equal bounds");
    p.count = static_cast<std::size_t>(count);
  }
  return p;
}

SweepSpec ReadSpec(const YAML::Node& root_node, const std::string& path) {
  config::MapReader root(root_node, path);
  SweepSpec s;
  s.file = path;
  s.name = root.String("name");
  if (s.name.empty() || s.name.find_first_of("/\\'\"") != std::string::npos) {
    root.Fail("name", "= '" + s.name + "': must be a non-empty name without / \\ ' \"");
  }
  s.description = root.String("description", "");
  const std::string scenario = root.String("scenario");
  const std::filesystem::path sp(scenario);
  s.scenario_path =
      sp.is_absolute() ? scenario : (std::filesystem::path(path).parent_path() / sp).string();
  s.mode =
      root.Choice("mode", {"grid", "random"}, "") == "grid" ? SweepMode::kGrid : SweepMode::kRandom;
  if (s.mode == SweepMode::kRandom) {
    const std::uint64_t n = root.Unsigned("samples", 0);
    if (n == 0 || n > kMaxRuns) {
      root.Fail("samples", "= " + std::to_string(n) + ": must be 1.." + std::to_string(kMaxRuns));
    }
    s.samples = static_cast<std::size_t>(n);
    if (!root.Has("seed")) root.Fail("seed", "missing (required in random mode)");
    s.seed = root.Unsigned("seed", 0);
  }
  YAML::Node scenario_root;
  try {
    scenario_root = config::LoadYamlWithBase(s.scenario_path, {"robot"});
  } catch (const config::ConfigError& e) {
    root.Fail("scenario", "= '" + scenario + "': " + e.what());
  }
  const std::size_t n = root.MapList("parameters").size();  // a list of maps
  if (n == 0) root.Fail("parameters", "must list at least one parameter");
  double runs = 1.0;
  for (std::size_t i = 0; i < n; ++i) {
    YAML::Node item = YAML::Clone(root_node["parameters"][i]);
    const YAML::Node& read_only = item;
    const bool has_values = static_cast<bool>(read_only["values"]);
    const YAML::Node values =
        has_values ? YAML::Clone(read_only["values"]) : YAML::Node(YAML::NodeType::Undefined);
    if (has_values) item.remove("values");
    config::MapReader m(item, path, "parameters[" + std::to_string(i) + "].");
    s.parameters.push_back(ReadParameter(m, values, scenario_root, s.mode));
    m.Finish();
    for (std::size_t i = 0; i + 1 < s.parameters.size(); ++i) {
      if (s.parameters[i].key == s.parameters.back().key) {
        m.Fail("key", "= '" + s.parameters.back().key + "': swept twice");
      }
    }
    const SweepParameter& p = s.parameters.back();
    runs *= p.values.empty() ? static_cast<double>(p.count) : static_cast<double>(p.values.size());
  }
  if (s.mode == SweepMode::kGrid && runs > static_cast<double>(kMaxRuns)) {
    root.Fail("parameters", "the grid has " + ShortestText(runs) + " points, more than " +
                                std::to_string(kMaxRuns));
  }
  root.Finish();
  return s;
}

// splitmix64's finaliser: a well-mixed 64-bit function of a 64-bit counter.
std::uint64_t Mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// u in [0, 1), a pure function of (seed, run, parameter).
double Uniform(std::uint64_t seed, std::uint64_t run, std::uint64_t parameter) {
  const std::uint64_t h = Mix(Mix(Mix(seed) ^ run) ^ (parameter + 0x632be59bd9b4e019ULL));
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

// The value at fraction u in [0, 1] of the parameter's range. Log: from · (to/from)^u, so u = 0
// is `from` exactly and the grid's middle of a symmetric scale (0.25..4) is the nominal exactly.
double At(const SweepParameter& p, double u) {
  if (p.from == p.to) return p.from;
  if (p.nominal) {
    const double a = p.from / *p.nominal;
    const double b = p.to / *p.nominal;
    const double factor = p.spacing == Spacing::kLog ? a * std::pow(b / a, u) : a + (b - a) * u;
    return *p.nominal * factor;
  }
  return p.spacing == Spacing::kLog ? p.from * std::pow(p.to / p.from, u)
                                    : p.from + (p.to - p.from) * u;
}

std::size_t Levels(const SweepParameter& p) { return p.values.empty() ? p.count : p.values.size(); }

std::string GridValue(const SweepParameter& p, std::size_t i) {
  if (!p.values.empty()) return p.values[i];
  const double u = p.count == 1 ? 0.0 : static_cast<double>(i) / static_cast<double>(p.count - 1);
  return ShortestText(At(p, u));
}

std::string RandomValue(const SweepParameter& p, double u) {
  if (!p.values.empty()) {
    const auto i = std::min(p.values.size() - 1,
                            static_cast<std::size_t>(u * static_cast<double>(p.values.size())));
    return p.values[i];
  }
  return ShortestText(At(p, u));
}

std::string Assignments(const SweepSpec& spec, const std::vector<std::string>& point) {
  std::string out;
  for (std::size_t j = 0; j < point.size(); ++j) {
    out += (j ? ", " : "") + spec.parameters[j].key + "=" + point[j];
  }
  return out;
}

void AppendNumber(std::string& out, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

}  // namespace

std::string ShortestText(double v) {
  std::string s;
  AppendNumber(s, v);
  return s;
}

SweepSpec LoadSweepSpec(const std::string& path) {
  return ReadSpec(config::LoadYamlFile(path), path);
}

SweepSpec LoadSweepSpecFromString(const std::string& yaml, const std::string& path) {
  return ReadSpec(config::ParseYaml(yaml, path), path);
}

std::vector<std::vector<std::string>> ExpandSweep(const SweepSpec& spec) {
  std::vector<std::vector<std::string>> points;
  const std::size_t n = spec.parameters.size();
  if (spec.mode == SweepMode::kRandom) {
    points.reserve(spec.samples);
    for (std::size_t i = 0; i < spec.samples; ++i) {
      std::vector<std::string> point;
      for (std::size_t j = 0; j < n; ++j) {
        point.push_back(RandomValue(spec.parameters[j], Uniform(spec.seed, i, j)));
      }
      points.push_back(std::move(point));
    }
    return points;
  }
  std::vector<std::size_t> index(n, 0);
  while (true) {
    std::vector<std::string> point;
    for (std::size_t j = 0; j < n; ++j) point.push_back(GridValue(spec.parameters[j], index[j]));
    points.push_back(std::move(point));
    std::size_t j = n;
    while (j > 0 && ++index[j - 1] == Levels(spec.parameters[j - 1])) index[--j] = 0;
    if (j == 0) break;
  }
  return points;
}

SweepFigures FiguresOf(const scenario::Scenario& s, const RunResult& result) {
  const metrics::Summary m = metrics::Summarize(result.rows, scoring::SummaryOptionsFor(s.plant));
  SweepFigures f;
  f.converged = m.convergence_time_s.has_value();
  if (f.converged) {
    f.convergence_time_s = *m.convergence_time_s;
    f.max_e1_mm = m.max_abs_error_after_convergence->e1_mm;
    f.max_e2_mm = m.max_abs_error_after_convergence->e2_mm;
    f.max_e3_deg = m.max_abs_error_after_convergence->e3_deg;
    f.welding_speed_rms_error_mm_s = m.welding_speed_rms_error_mm_s.value_or(0.0);
    f.wheel_sign_changes_after =
        m.sign_changes_right_after.value_or(0) + m.sign_changes_left_after.value_or(0);
  }
  f.final_e1_mm = m.final_error.e1_mm;
  f.final_e2_mm = m.final_error.e2_mm;
  f.final_e3_deg = m.final_error.e3_deg;
  f.peak_torque_nm = std::max(m.peak_torque_right_nm, m.peak_torque_left_nm);
  f.rejected_commands = result.rejected_commands;
  return f;
}

SweepTable RunSweep(const SweepSpec& spec, unsigned threads) {
  SweepTable table{spec, ExpandSweep(spec), {}};
  // Every scenario is built (and checked) before anything runs, on this thread: yaml-cpp trees
  // are not shared between threads, and a bad value stops the sweep before its first run.
  const YAML::Node base = config::LoadYamlWithBase(spec.scenario_path, {"robot"});
  std::vector<scenario::Scenario> scenarios;
  scenarios.reserve(table.points.size());
  for (std::size_t i = 0; i < table.points.size(); ++i) {
    std::vector<std::string> overrides;
    for (std::size_t j = 0; j < spec.parameters.size(); ++j) {
      overrides.push_back(spec.parameters[j].key + "=" + table.points[i][j]);
    }
    try {
      YAML::Node root = YAML::Clone(base);
      for (const std::string& o : overrides) config::ApplyOverride(root, o);
      // As scenario::LoadScenario does: file keys are already resolved by LoadYamlWithBase.
      scenarios.push_back(scenario::ReadScenario(root, spec.scenario_path, "."));
    } catch (const config::ConfigError& e) {
      throw config::ConfigError(spec.file + ": run " + std::to_string(i) + " (" +
                                Assignments(spec, table.points[i]) +
                                "): the scenario rejects it: " + e.what());
    }
  }
  table.figures.resize(scenarios.size());
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  threads = static_cast<unsigned>(std::min<std::size_t>(threads, scenarios.size()));
  // One task per run; each writes only its own slot of `figures`.
  std::atomic<std::size_t> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  const auto work = [&] {
    for (std::size_t i = next++; i < scenarios.size(); i = next++) {
      try {
        const RunResult r = Run(scenarios[i]);
        table.figures[i] = FiguresOf(scenarios[i], r);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        next = scenarios.size();
      }
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  return table;
}

void WriteSweepCsv(std::ostream& out, const SweepTable& table) {
  std::string line = "run";
  for (const auto& p : table.spec.parameters) line += "," + p.key;
  line +=
      ",converged,convergence_time_s,max_e1_mm,max_e2_mm,max_e3_deg,welding_speed_rms_error_mm_s,"
      "final_e1_mm,final_e2_mm,final_e3_deg,wheel_sign_changes_after,peak_torque_nm,"
      "rejected_commands\n";
  out << line;
  for (std::size_t i = 0; i < table.figures.size(); ++i) {
    const SweepFigures& f = table.figures[i];
    line = std::to_string(i);
    for (const auto& v : table.points[i]) line += "," + v;
    line += f.converged ? ",1," : ",0,";
    const auto after = [&](double v) {
      if (f.converged) AppendNumber(line, v);
      line += ',';
    };
    after(f.convergence_time_s);
    after(f.max_e1_mm);
    after(f.max_e2_mm);
    after(f.max_e3_deg);
    after(f.welding_speed_rms_error_mm_s);
    AppendNumber(line, f.final_e1_mm);
    line += ',';
    AppendNumber(line, f.final_e2_mm);
    line += ',';
    AppendNumber(line, f.final_e3_deg);
    line += ',';
    if (f.converged) line += std::to_string(f.wheel_sign_changes_after);
    line += ',';
    AppendNumber(line, f.peak_torque_nm);
    line += "," + std::to_string(f.rejected_commands) + "\n";
    out << line;
  }
}

nlohmann::json SweepStatistics(const SweepTable& table) {
  const std::size_t n = table.figures.size();
  std::size_t converged = 0;
  for (const auto& f : table.figures) converged += f.converged ? 1 : 0;
  nlohmann::json j{{"name", table.spec.name},
                   {"scenario", table.spec.scenario_path},
                   {"mode", table.spec.mode == SweepMode::kGrid ? "grid" : "random"},
                   {"runs", n},
                   {"converged", converged},
                   {"converged_fraction", n ? static_cast<double>(converged) / n : 0.0}};
  nlohmann::json params = nlohmann::json::array();
  for (const auto& p : table.spec.parameters) {
    nlohmann::json q{{"key", p.key}};
    if (p.values.empty()) {
      q["from"] = p.from;
      q["to"] = p.to;
      q["spacing"] = p.spacing == Spacing::kLog ? "log" : "linear";
      if (p.nominal) q["nominal"] = *p.nominal;
    } else {
      q["values"] = p.values;
    }
    params.push_back(q);
  }
  j["parameters"] = params;
  const std::vector<std::pair<const char*, double SweepFigures::*>> figures = {
      {"convergence_time_s", &SweepFigures::convergence_time_s},
      {"max_e1_mm", &SweepFigures::max_e1_mm},
      {"max_e2_mm", &SweepFigures::max_e2_mm},
      {"max_e3_deg", &SweepFigures::max_e3_deg},
      {"welding_speed_rms_error_mm_s", &SweepFigures::welding_speed_rms_error_mm_s}};
  nlohmann::json stats = nlohmann::json::object();
  for (const auto& [name, member] : figures) {
    std::vector<double> v;
    for (const auto& f : table.figures) {
      if (f.converged) v.push_back(f.*member);
    }
    if (v.empty()) {
      stats[name] = nullptr;
      continue;
    }
    std::sort(v.begin(), v.end());
    const double p10 = metrics::NearestRank(v, 0.10);
    const double p90 = metrics::NearestRank(v, 0.90);
    stats[name] = {{"min", v.front()},
                   {"p10", p10},
                   {"p50", metrics::NearestRank(v, 0.50)},
                   {"p90", p90},
                   {"max", v.back()},
                   {"spread_p90_minus_p10", p90 - p10},
                   {"spread_p90_over_p10", p10 > 0.0 ? nlohmann::json(p90 / p10) : nullptr}};
  }
  j["over_converged_runs"] = stats;
  return j;
}

}  // namespace wmr::sim
