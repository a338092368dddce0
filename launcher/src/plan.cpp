#include "wmr/launcher/plan.hpp"

#include "wmr/config/yaml_reader.hpp"

namespace wmr::launcher {
namespace fs = std::filesystem;

Session ApplyOverrides(Session session, const SessionOverrides& o) {
  if (o.domain_id) {
    if (*o.domain_id > 232) throw config::ConfigError("--domain: must be 0..232");
    session.domain_id = *o.domain_id;
  }
  if (o.duration_s) {
    if (!(*o.duration_s > 0)) throw config::ConfigError("--duration: must be > 0");
    session.duration_s = *o.duration_s;
  }
  if (o.watchdog_s) {
    if (!(*o.watchdog_s > 0)) throw config::ConfigError("--watchdog: must be > 0");
    session.watchdog_s = *o.watchdog_s;
  }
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

Plan MakePlan(const Session& session, const PlanInputs& in) {
  Plan plan;
  plan.session = session;
  plan.out_dir = in.out_dir;
  plan.profiles_file = in.profiles_file;
  plan.duration_s = in.duration_s;
  plan.last_seq = in.last_seq;
  plan.watchdog_s = WatchdogSeconds(session, in.duration_s);

  // Start order: the recorder (its readers must match first), the controller (the plant waits
  // for it), the plant.
  std::vector<std::pair<std::string, const ComponentSpec*>> wanted;
  if (session.recorder_enabled) wanted.emplace_back("recorder", &plan.session.recorder);
  wanted.emplace_back("controller", &plan.session.controller);
  wanted.emplace_back("plant", &plan.session.plant);
  for (const auto& [component, spec] : wanted) {
    const KindRow* row = FindKind(component, spec->kind);
    if (row == nullptr) {
      throw PlanError("bad session: components." + component + ".kind = '" + spec->kind +
                      "' has no command");
    }
    if (component == "plant") plan.truth = row->truth;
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
    for (const ProcessRow& process : row->processes) {
      PlannedProcess p;
      p.name = process.suffix.empty() ? component : component + "." + std::string{process.suffix};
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
      p.log = in.out_dir / (p.name + ".log");
      p.stats_file = in.out_dir / (p.name + ".stats.json");
      p.port = port;
      p.makes_port = process.makes_port;
      p.ends_session = process.ends_session;
      const LaunchContext context{plan.session,
                                  in.profiles_file,
                                  in.duration_s,
                                  p.stats_file,
                                  session.recorder_enabled ? 1 : 0,
                                  port};
      p.argv = {p.executable.string()};
      const auto rest = process.make_args(context, *spec);
      p.argv.insert(p.argv.end(), rest.begin(), rest.end());
      plan.processes.push_back(std::move(p));
    }
  }
  std::size_t enders = 0;
  for (std::size_t i = 0; i < plan.processes.size(); ++i) {
    if (plan.processes[i].ends_session && enders++ == 0) plan.ender = i;
  }
  if (enders == 0) {
    throw PlanError("bad session: components.plant is not started: the session would never end");
  }
  return plan;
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
