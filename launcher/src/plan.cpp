#include "wmr/launcher/plan.hpp"

#include "wmr/config/yaml_reader.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>

namespace wmr::launcher {
namespace fs = std::filesystem;

Session ApplyOverrides(Session session, const SessionOverrides& o) {
  if (o.domain_id) {
    if (*o.domain_id > 232) throw config::ConfigError("--domain: must be 0..232");
    session.domain_id = *o.domain_id;
  }
  const auto seconds = [](const char* flag, double v) {
    if (!(v > 0) || v > kMaxSessionSeconds) {
      throw config::ConfigError(std::string(flag) + ": = " + FormatDouble(v) +
                                ": must be > 0 and <= " + FormatDouble(kMaxSessionSeconds) + " s");
    }
    return v;
  };
  if (o.duration_s) session.duration_s = seconds("--duration", *o.duration_s);
  if (o.watchdog_s) session.watchdog_s = seconds("--watchdog", *o.watchdog_s);
  if (!o.dds_security.empty()) {
    CheckPkiFolder(o.dds_security, "--security");
    session.dds_security = o.dds_security;
  }
  session.plant.set.insert(session.plant.set.end(), o.set_plant.begin(), o.set_plant.end());
  session.controller.set.insert(session.controller.set.end(), o.set_controller.begin(),
                                o.set_controller.end());
  return session;
}

std::vector<std::string> ScenarioOverrides(const Session& session) {
  std::vector<std::string> overrides = session.plant.set;
  if (session.duration_s) overrides.push_back("duration_s=" + FormatDouble(*session.duration_s));
  return overrides;
}

namespace {

const ComponentSpec& SpecOf(const Session& session, const std::string& component) {
  if (component == "plant") return session.plant;
  if (component == "controller") return session.controller;
  return session.recorder;
}

// The files and the command line of attempt `attempt` of `p` (its name, component, executable
// and port are set).
void SetAttempt(const Plan& plan, const ProcessRow& row, unsigned attempt, PlannedProcess& p) {
  const std::string stem = p.name + (attempt == 0 ? "" : ".restart" + std::to_string(attempt));
  p.attempt = attempt;
  p.log = plan.out_dir / (stem + ".log");
  p.stats_file = plan.out_dir / (stem + ".stats.json");
  // A fleet's plant or controller runs its robot's session (robot_id, scenario, set:).
  const PlannedRobot* robot = nullptr;
  for (const PlannedRobot& r : plan.robots) {
    if (p.robot && r.spec.robot_id == *p.robot) robot = &r;
  }
  const Session session = robot != nullptr ? RobotSession(plan.session, robot->spec) : Session{};
  const Session& run_as = robot != nullptr ? session : plan.session;
  LaunchContext context{run_as,
                        plan.profiles_file,
                        robot != nullptr ? robot->duration_s : plan.duration_s,
                        p.stats_file,
                        plan.session.recorder_enabled ? 1 : 0,
                        p.port,
                        attempt};
  context.controllers = plan.robots.empty() ? 1 : static_cast<int>(plan.robots.size());
  if (plan.instances() && robot == nullptr &&
      (p.component == "plant" || p.component == "controller")) {
    context.controllers = 1;  // one controller serves every robot
    context.robots_file = RobotsFilePath(plan, p.component);
  }
  p.argv = {p.executable.string()};
  const auto rest = row.make_args(context, SpecOf(run_as, p.component));
  p.argv.insert(p.argv.end(), rest.begin(), rest.end());
}

// A component of kind external: a planned process that is never started.
PlannedProcess ExternalProcess(const Plan& plan, const std::string& component,
                               const ComponentSpec& spec, const KindRow& row) {
  PlannedProcess p;
  p.name = component;
  p.component = component;
  p.kind = spec.kind;
  p.external = true;
  p.participant = false;  // on its own host
  p.health_name = spec.health_name.empty() ? std::string{row.health_name} : spec.health_name;
  p.ends_session = component == "plant";
  p.restart = spec.restart;
  const KindRow* like = FindKind(component, row.external_like);
  if (like != nullptr && like->processes.size() == 1) {
    const ProcessRow& process = like->processes[0];
    const LaunchContext context{plan.session,
                                plan.profiles_file,
                                plan.duration_s,
                                {},
                                plan.session.recorder_enabled ? 1 : 0,
                                {},
                                0};
    p.suggested_command = {std::string{process.executable}};
    const auto rest = process.make_args(context, spec);
    p.suggested_command.insert(p.suggested_command.end(), rest.begin(), rest.end());
  }
  return p;
}

}  // namespace

PlannedProcess RestartOf(const Plan& plan, std::size_t index, unsigned attempt) {
  PlannedProcess p = plan.processes.at(index);
  const KindRow* row = FindKind(p.component, p.kind);
  if (row == nullptr || p.row_process >= row->processes.size()) {
    throw PlanError("no kind " + p.kind + " for " + p.component);  // a plan MakePlan did not make
  }
  SetAttempt(plan, row->processes[p.row_process], attempt, p);
  return p;
}

Plan MakePlan(const Session& session, const PlanInputs& in) {
  Plan plan;
  plan.session = session;
  plan.out_dir = in.out_dir;
  plan.profiles_file = in.profiles_file;
  plan.duration_s = in.duration_s;
  plan.last_seq = in.last_seq;
  if (session.fleet()) {
    if (in.robots.size() != session.robots.size()) {
      throw PlanError("a fleet plan needs each robot's duration and last seq");  // a caller's bug
    }
    for (std::size_t r = 0; r < session.robots.size(); ++r) {
      const RobotSpec& spec = session.robots[r];
      plan.robots.push_back(
          {spec, in.robots[r].first, in.robots[r].second, in.out_dir / RobotName(spec.robot_id)});
      plan.duration_s = std::max(plan.duration_s, in.robots[r].first);
      plan.last_seq = std::max(plan.last_seq, in.robots[r].second);
    }
  }
  plan.watchdog_s = WatchdogSeconds(session, plan.duration_s);

  // Start order: the recorder (its readers must match first), the controller (the plant waits
  // for it), the plant; in a fleet every robot's controller, then every robot's plant.
  struct Wanted {
    std::string component;
    const ComponentSpec* spec;
    std::optional<std::uint16_t> robot;
  };
  std::vector<Wanted> wanted;
  if (session.recorder_enabled) wanted.push_back({"recorder", &plan.session.recorder, {}});
  // fleet_mode instances: one controller and one plant for every robot, as in a one-robot session.
  const bool per_robot = session.fleet() && session.fleet_mode == FleetMode::kProcessPerRobot;
  if (!per_robot) {
    wanted.push_back({"controller", &plan.session.controller, {}});
    wanted.push_back({"plant", &plan.session.plant, {}});
  }
  for (const char* component : {"controller", "plant"}) {
    for (const RobotSpec& r : per_robot ? session.robots : std::vector<RobotSpec>{}) {
      wanted.push_back({component, &SpecOf(plan.session, component), r.robot_id});
    }
  }
  for (const auto& [component, spec, robot] : wanted) {
    const KindRow* row = FindKind(component, spec->kind);
    if (row == nullptr) {
      throw PlanError("bad session: components." + component + ".kind = '" + spec->kind +
                      "' has no command");
    }
    if (component == "plant") plan.truth = row->truth;
    if (row->external && session.fleet()) {
      throw PlanError("bad session: components." + component +
                      ".kind = external in a fleet session (robots:): not supported; the "
                      "launcher supervises an external component of a one-robot session only (run "
                      "one session per robot, or start the fleet's processes on this host)");
    }
    if (row->external) {
      plan.processes.push_back(ExternalProcess(plan, component, *spec, *row));
      const PlannedProcess& p = plan.processes.back();
      std::string cmd;
      for (const auto& a : p.suggested_command) cmd += (cmd.empty() ? "" : " ") + a;
      plan.notes.push_back(
          "note: components." + component + " is kind: external: not started here; waiting up to " +
          FormatDouble(session.startup_timeout_s) +
          " s (startup_timeout_s) for its wmr/health as '" + p.health_name + "' on domain " +
          std::to_string(session.domain_id) + "; start it on its host as: " + cmd +
          " (--profiles: that host's profiles file)");
      continue;
    }
    if (row->processes.empty()) {
      plan.notes.push_back(
          "note: components." + component + " is kind: " + spec->kind + ": not started" +
          (component == "controller" ? "; nothing will answer wmr/sensor, so the plant should stop "
                                       "after its startup timeout"
                                     : ""));
      continue;
    }
    fs::path port;
    if (row->serial) port = spec->port.empty() ? in.out_dir / (component + ".pty") : spec->port;
    for (std::size_t r = 0; r < row->processes.size(); ++r) {
      const ProcessRow& process = row->processes[r];
      PlannedProcess p;
      p.name = process.suffix.empty() ? component : component + "." + std::string{process.suffix};
      if (robot) p.name = RobotName(*robot) + "/" + p.name;
      p.robot = robot;
      p.component = component;
      p.kind = spec->kind;
      const std::string exe_name{process.executable};
      std::vector<fs::path> looked;
      p.executable = in.find_executable(exe_name, &looked);
      if (p.executable.empty()) {
        std::string where;
        for (const auto& l : looked) where += "\n    " + l.string();
        throw PlanError(component + ": no executable " + exe_name +
                        " (build it, or pass --bin-dir); looked in:" + where);
      }
      p.port = port;
      p.makes_port = process.makes_port;
      p.ends_session = process.ends_session;
      p.restart = spec->restart;
      p.row_process = r;
      p.participant = process.participant;
      SetAttempt(plan, process, 0, p);
      plan.processes.push_back(std::move(p));
    }
  }
  std::size_t enders = 0;
  for (std::size_t i = 0; i < plan.processes.size(); ++i) {
    if (plan.processes[i].ends_session && enders++ == 0) plan.ender = i;
  }
  if (enders > 1 && !session.fleet()) {
    throw PlanError("bad plan: " + std::to_string(enders) + " processes own robot time");
  }
  if (enders == 0) {
    throw PlanError("bad session: components.plant is not started: the session would never end");
  }
  return plan;
}

Plan RobotPlan(const Plan& plan, std::size_t robot_index, std::vector<std::size_t>* indices) {
  const PlannedRobot& robot = plan.robots.at(robot_index);
  Plan p;
  p.session = RobotSession(plan.session, robot.spec);
  p.out_dir = plan.out_dir;
  p.profiles_file = plan.profiles_file;
  p.duration_s = robot.duration_s;
  p.last_seq = robot.last_seq;
  p.watchdog_s = plan.watchdog_s;
  p.truth = plan.truth;
  p.notes = plan.notes;
  for (std::size_t i = 0; i < plan.processes.size(); ++i) {
    const PlannedProcess& pp = plan.processes[i];
    const bool shared = !pp.robot && (pp.component == "recorder" || plan.instances());
    if (pp.robot ? *pp.robot != robot.spec.robot_id : !shared) continue;
    if (pp.ends_session) p.ender = p.processes.size();
    p.processes.push_back(pp);
    // Instances: the robot's own counters are in its folder (--robot-stats-file).
    if (plan.instances() && pp.component != "recorder") {
      p.processes.back().stats_file = RobotStatsFileOf(plan, robot_index, pp.stats_file);
    }
    if (indices != nullptr) indices->push_back(i);
  }
  return p;
}

std::filesystem::path RobotStatsFileOf(const Plan& plan, std::size_t robot_index,
                                       const std::filesystem::path& process_stats_file) {
  return plan.robots.at(robot_index).dir / process_stats_file.filename();
}

std::filesystem::path RobotsFilePath(const Plan& plan, const std::string& component) {
  return plan.out_dir / (component + ".robots.yaml");
}

std::string RobotsFileText(const Plan& plan, const std::string& component) {
  YAML::Node root;
  root["robots"] = YAML::Node(YAML::NodeType::Sequence);
  for (const PlannedRobot& r : plan.robots) {
    const Session one = RobotSession(plan.session, r.spec);
    YAML::Node m;
    m["robot_id"] = r.spec.robot_id;
    m["scenario"] = fs::absolute(one.scenario).lexically_normal().string();
    m["set"] = YAML::Node(YAML::NodeType::Sequence);
    // What the robot's own process gets in process-per-robot: --set of its session, and for the
    // plant --duration (its scenario's, or the session's).
    for (const auto& v : SpecOf(one, component).set) m["set"].push_back(v);
    if (component == "plant") m["set"].push_back("duration_s=" + FormatDouble(r.duration_s));
    root["robots"].push_back(m);
  }
  YAML::Emitter out;
  out << root;
  return std::string("# Written by wmr-hil (fleet_mode: instances): the robots wmr-") + component +
         " serves (--robots).\n" + out.c_str() + "\n";
}

ParticipantCount CountHostParticipants(const Plan& plan) {
  ParticipantCount c;
  c.total = 1 + kToolParticipants;
  c.detail = "launcher 1";
  for (const PlannedProcess& p : plan.processes) {
    if (!p.participant) continue;
    ++c.total;
    c.detail += ", " + p.name + " 1";
  }
  c.detail += ", tools " + std::to_string(kToolParticipants) + " (kept free)";
  return c;
}

void CheckParticipantLimit(const Plan& plan, std::optional<std::uint32_t> limit,
                           const fs::path& profiles_file) {
  if (!limit) return;
  const ParticipantCount c = CountHostParticipants(plan);
  if (c.total <= *limit) return;
  throw PlanError(
      "too many DDS participants for this host: the session would create " +
      std::to_string(c.total) + " on domain " + std::to_string(plan.session.domain_id) + " (" +
      c.detail + "), more than the " + std::to_string(*limit) + " the profiles file " +
      profiles_file.string() +
      " allows (its UDPv4 transport's maxInitialPeersRange: with unicast discovery to initial "
      "peers, participants past that many on one host never discover each other, and the "
      "session would stall without an error). Ways past it: a profiles file (dds_profiles:, "
      "--profiles) whose transport has a larger maxInitialPeersRange (config/dds/loopback.xml "
      "says how), or discovery through a Fast DDS Discovery Server (docs/TWO-HOSTS.md), which has "
      "no such limit; or fewer processes on this host (kind external for a component run "
      "elsewhere)");
}

ExecutableLookup DefaultExecutableLookup(fs::path bin_dir,
                                         std::map<std::string, fs::path> compiled) {
  return [bin_dir = std::move(bin_dir), compiled = std::move(compiled)](
             std::string_view name, std::vector<fs::path>* looked_in) {
    const auto it = compiled.find(std::string{name});
    return FindExecutable(name, bin_dir, it == compiled.end() ? fs::path{} : it->second, looked_in);
  };
}

}  // namespace wmr::launcher
