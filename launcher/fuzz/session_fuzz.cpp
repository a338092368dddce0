// Fuzz target on the session reader (fuzz/README.md): LoadSessionFromString, the in-memory twin of
// LoadSession, then what `wmr-hil run` does with a session before it starts anything (the
// scenario loaded with the session's set: overrides, the plan with a stand-in executable lookup),
// and the session as the launcher writes it back (DIR/session.yaml), which must load again to the
// same session. Bad input must be a config::ConfigError (a launcher::PlanError from MakePlan is the
// plan's own clear error); anything else escaping, a crash, a hang or a sanitizer report is a bug.
//
// Input: the session's YAML, read as if it were sessions/fuzz-input.yaml of the source tree, so
// `scenario: ../scenarios/paper-fixed-sat.yaml` resolves as for the shipped files.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "fuzz_target.hpp"
#include "wmr/launcher/plan.hpp"
#include "wmr/launcher/session.hpp"
#include "wmr/scenario/scenario.hpp"

namespace {

namespace fs = std::filesystem;
using wmr::launcher::ComponentSpec;
using wmr::launcher::Session;

constexpr char kPath[] = WMR_SOURCE_DIR "/sessions/fuzz-input.yaml";

bool SameComponent(const ComponentSpec& a, const ComponentSpec& b) {
  return a.kind == b.kind && a.set == b.set && a.args == b.args && a.port == b.port;
}

// A fleet's robots (session.yaml writes their scenarios absolute, as the top-level one).
bool SameRobots(const Session& a, const Session& b) {
  if (a.robots.size() != b.robots.size() || a.fleet_mode != b.fleet_mode) return false;
  for (std::size_t i = 0; i < a.robots.size(); ++i) {
    if (a.robots[i].robot_id != b.robots[i].robot_id || a.robots[i].set != b.robots[i].set ||
        fs::absolute(a.robots[i].scenario).lexically_normal() != b.robots[i].scenario) {
      return false;
    }
  }
  return true;
}

// What DIR/session.yaml must give back: every field (the duration as the one in force).
bool SameSession(const Session& a, const Session& b, double duration_s) {
  return a.name == b.name && a.description == b.description && a.scenario == b.scenario &&
         a.pacing == b.pacing && a.robot_id == b.robot_id && a.domain_id == b.domain_id &&
         a.dds_profiles == b.dds_profiles && b.duration_s == duration_s &&
         a.startup_timeout_s == b.startup_timeout_s && a.watchdog_s == b.watchdog_s &&
         a.command_timeout_cycles == b.command_timeout_cycles && SameComponent(a.plant, b.plant) &&
         SameComponent(a.controller, b.controller) && a.recorder_enabled == b.recorder_enabled &&
         a.recorder.args == b.recorder.args && SameRobots(a, b);
}

}  // namespace

WMR_FUZZ_TARGET(wmr::config::ConfigError) {
  const Session session = wmr::launcher::LoadSessionFromString(wmr::fuzz::AsText(bytes), kPath);

  // As `wmr-hil run` prepares a run: the plant's scenario with the session's overrides (and the
  // controller's, as wmr-controller loads it), then the plan.
  const wmr::scenario::Scenario scenario = wmr::scenario::LoadScenario(
      session.scenario.string(), wmr::launcher::ScenarioOverrides(session));
  (void)wmr::scenario::LoadScenario(session.scenario.string(), session.controller.set);
  const double duration_s = scenario.duration_s;
  wmr::launcher::PlanInputs inputs{"/nonexistent/fuzz-out", "/nonexistent/profiles.xml", duration_s,
                                   scenario.Steps(),
                                   [](std::string_view name, std::vector<fs::path>* looked_in) {
                                     fs::path p = fs::path("/nonexistent/bin") / name;
                                     if (looked_in != nullptr) looked_in->push_back(p);
                                     return p;
                                   }};
  for (const wmr::launcher::RobotSpec& r : session.robots) {  // a fleet: each robot's scenario
    const Session one = wmr::launcher::RobotSession(session, r);
    const wmr::scenario::Scenario s =
        wmr::scenario::LoadScenario(one.scenario.string(), wmr::launcher::ScenarioOverrides(one));
    inputs.robots.emplace_back(s.duration_s, s.Steps());
  }
  wmr::launcher::Plan plan;
  try {
    plan = wmr::launcher::MakePlan(session, inputs);
  } catch (const wmr::launcher::PlanError&) {
    return;
  }
  FUZZ_CHECK(!plan.processes.empty() && plan.ender < plan.processes.size());
  FUZZ_CHECK(std::isfinite(plan.watchdog_s) && plan.watchdog_s > 0);
  // The supervisor converts it to steady_clock nanoseconds (int64: 292 years); the bounds of the
  // session's and the scenario's times keep it to the default formula's largest value.
  FUZZ_CHECK(plan.watchdog_s <=
             wmr::launcher::kMaxStartupTimeoutSeconds + 2 * wmr::launcher::kMaxSessionSeconds + 30);

  // DIR/session.yaml loads again, to the same session.
  YAML::Emitter written;
  written << wmr::launcher::ToYaml(session, duration_s);
  FUZZ_CHECK(written.good());
  const Session again = wmr::launcher::LoadSessionFromString(written.c_str(), kPath);
  FUZZ_CHECK(SameSession(session, again, duration_s));
}
