#include "wmr/launcher/report.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "wmr/app/exit_code.hpp"

namespace wmr::launcher {

namespace {

// A counter summed over the processes' stats files (a missing key counts as absent).
std::uint64_t SumStat(const nlohmann::json& processes, const std::string& key) {
  std::uint64_t sum = 0;
  for (const auto& [name, p] : processes.items()) {
    if (!p.is_object() || !p.contains("stats")) continue;
    const auto& stats = p["stats"];
    if (stats.is_object() && stats.contains(key) && stats[key].is_number()) {
      sum += stats[key].get<std::uint64_t>();
    }
  }
  return sum;
}

// One process's last wmr/health, every figure it carries.
nlohmann::json HealthFigures(const HealthView& h) {
  return {{"state", std::string{ToString(h.state)}},
          {"cycles", h.cycles},
          {"deadline_misses", h.deadline_misses},
          {"late_samples", h.late_samples},
          {"overruns", h.overruns},
          {"liveliness_lost", h.liveliness_lost},
          {"jitter_p50_us", h.jitter_p50_us},
          {"jitter_max_us", h.jitter_max_us},
          {"samples", h.samples},
          {"message", h.message}};
}

// summary.json processes: every planned process; command, exit and stats for the started ones.
nlohmann::json ProcessesJson(const ReportInputs& in) {
  const Plan& plan = in.plan;
  nlohmann::json processes = nlohmann::json::object();
  for (const auto& p : plan.processes) {
    processes[p.name] = {
        {"component", p.component}, {"kind", p.kind}, {"executable", p.executable.string()}};
    if (!p.port.empty()) processes[p.name]["port"] = p.port.string();
  }
  if (plan.session.controller.kind == "none") processes["controller"] = {{"kind", "none"}};
  for (std::size_t i = 0; i < plan.processes.size(); ++i) {
    const ProcessOutcome& o = in.outcomes.at(i);
    if (!o.started) continue;
    const PlannedProcess& pp = plan.processes[i];
    nlohmann::json& p = processes[pp.name];
    if (pp.external) {
      // Not started here: no command, exit code, log or stats file; what it said on wmr/health.
      p["external"] = true;
      p["health_name"] = pp.health_name;
      p["suggested_command"] = pp.suggested_command;
      p["seen_after_s"] =
          o.external_seen_s ? nlohmann::json(*o.external_seen_s) : nlohmann::json(nullptr);
      p["state"] = std::string{ToString(o.external.state)};
      p["detail"] = o.external.detail;
      const auto h = in.health.find(pp.health_name);
      p["health"] = h == in.health.end() ? nlohmann::json(nullptr) : HealthFigures(h->second);
      p["stats"] = nullptr;
      continue;
    }
    p["command"] = pp.argv;
    p["log"] = (o.log.empty() ? pp.log : o.log).string();
    p["restarts"] = o.restarts;
    const auto& st = o.status;
    p["exit_code"] = st && !st->signaled ? nlohmann::json(st->code) : nlohmann::json(nullptr);
    p["signal"] =
        st && st->signaled ? nlohmann::json(app::SignalName(st->code)) : nlohmann::json(nullptr);
    p["killed_after_sigterm_timeout"] = o.killed_after_grace;
    p["stats"] = in.stats.at(i);
  }
  return processes;
}

// summary.json health: keyed by the process's own name (e.g. plant_server), not the component's.
nlohmann::json HealthJson(const std::map<std::string, HealthView>& health) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [name, h] : health) {
    j[name] = HealthFigures(h);
  }
  return j;
}

// summary.json dds: the samples' counts, and the counters summed over the stats files (over the
// last health when no process wrote one).
nlohmann::json DdsJson(const ReportInputs& in, const nlohmann::json& processes) {
  const scoring::JoinResult& join = in.join;
  bool have_stats = false;
  for (const auto& [name, p] : processes.items()) {
    have_stats = have_stats || (p.contains("stats") && p["stats"].is_object());
  }
  std::uint64_t health_deadline = 0;
  std::uint64_t health_late = 0;
  for (const auto& [name, h] : in.health) {
    health_deadline += h.deadline_misses;
    health_late += h.late_samples;
  }
  // External components write no stats file here: their deadline misses come from their health.
  std::uint64_t external_deadline = 0;
  nlohmann::json external_from_health = nlohmann::json::array();
  for (const PlannedProcess& p : in.plan.processes) {
    if (!p.external) continue;
    external_from_health.push_back(p.name);
    if (const auto h = in.health.find(p.health_name); h != in.health.end()) {
      external_deadline += h->second.deadline_misses;
    }
  }
  const dds::EndpointCounts& gt = in.ground_truth_counts;
  const dds::EndpointCounts& cs = in.controller_state_counts;
  return {{"ground_truth_expected", in.plan.last_seq + 1},
          {"ground_truth_received", join.ground_truth_received},
          {"ground_truth_missing", join.ground_truth_missing},
          {"ground_truth_duplicates", join.ground_truth_duplicates},
          {"ground_truth_late", join.ground_truth_late},
          {"controller_state_received", join.rows.size() - join.controller_state_missing},
          {"controller_state_missing", join.controller_state_missing},
          {"deadline_misses", have_stats ? SumStat(processes, "deadline_misses") + external_deadline
                                         : health_deadline},
          {"late_commands", have_stats ? SumStat(processes, "late_commands") : health_late},
          {"safe_state_entries", SumStat(processes, "safe_state_entries")},
          {"counters_from", have_stats ? "stats-files" : "health"},
          {"external_counters_from_health", external_from_health},
          {"launcher_readers",
           {{"ground_truth_samples_lost", gt.samples_lost},
            {"ground_truth_samples_rejected", gt.samples_rejected},
            {"controller_state_samples_lost", cs.samples_lost},
            {"incompatible_qos", gt.incompatible_qos + cs.incompatible_qos}}}};
}

std::int64_t StampNs(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
}

std::string Seconds(double s, int decimals = 2) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*f", decimals, s);
  return b;
}

// Every safe_state_events entry of process j's stats files (its last attempt's and those of its
// failed attempts), with a CLOCK_MONOTONIC stamp_ns, in [from_ns, to_ns).
std::vector<nlohmann::json> SafeStateEventsOf(const ReportInputs& in, std::size_t j,
                                              std::int64_t from_ns, std::int64_t to_ns) {
  std::vector<const nlohmann::json*> files{&in.stats.at(j)};
  for (std::size_t f = 0; f < in.faults.size() && f < in.fault_stats.size(); ++f) {
    if (in.faults[f].process == j) files.push_back(&in.fault_stats[f]);
  }
  std::vector<nlohmann::json> out;
  for (const nlohmann::json* stats : files) {
    if (!stats->is_object() || !stats->contains("safe_state_events")) continue;
    for (const auto& e : (*stats)["safe_state_events"]) {
      if (!e.is_object() || !e.contains("stamp_ns") || !e["stamp_ns"].is_number()) continue;
      const auto stamp = e["stamp_ns"].get<std::int64_t>();
      if (stamp >= from_ns && stamp < to_ns) out.push_back(e);
    }
  }
  std::sort(out.begin(), out.end(), [](const nlohmann::json& a, const nlohmann::json& b) {
    return a["stamp_ns"].get<std::int64_t>() < b["stamp_ns"].get<std::int64_t>();
  });
  return out;
}

// "sample 517" / "cycle 88" / "tick 90": where in its own cycles a process put an event.
std::string EventPlace(const nlohmann::json& e) {
  for (const char* key : {"sample", "cycle", "tick"}) {
    if (e.contains(key) && e[key].is_number()) {
      return std::string(key) + " " + std::to_string(e[key].get<std::uint64_t>());
    }
  }
  return "an unknown cycle";
}

}  // namespace

nlohmann::json FaultJson(const ReportInputs& in, std::size_t k) {
  const Plan& plan = in.plan;
  const Fault& f = in.faults.at(k);
  const PlannedProcess& pp = plan.processes.at(f.process);
  const bool died = f.kind == Fault::Kind::kDied;
  nlohmann::json j = {{"process", pp.name},
                      {"component", pp.component},
                      {"event", died ? "died" : "stopped"},
                      {"attempt", f.attempt},
                      {"pid", f.pid},
                      {"session_time_s", f.session_s},
                      {"stamp_ns", StampNs(f.at)},
                      {"plant_cycle", f.plant_cycle ? nlohmann::json(*f.plant_cycle) : nullptr},
                      {"log", f.log.string()},
                      {"action", std::string(ToString(f.action))},
                      {"detail", f.detail}};
  std::string what;
  if (died) {
    j["exit_code"] = f.status.signaled ? nlohmann::json(nullptr) : nlohmann::json(f.status.code);
    j["signal"] = f.status.signaled ? nlohmann::json(app::SignalName(f.status.code))
                                    : nlohmann::json(nullptr);
    j["stats"] = k < in.fault_stats.size() ? in.fault_stats[k] : nlohmann::json(nullptr);
    what = pp.name + " died (" + f.status.Describe(true) + ")";
    if (pp.external) {
      const ExternalStatus& ext = in.outcomes.at(f.process).external;
      j["external"] = true;
      j["external_detail"] = ext.detail;
      what = pp.name + " (kind external) " +
             (ext.state == ExternalStatus::State::kLost ? "was lost" : "reported FAULT") + " (" +
             ext.detail + ")";
    }
  } else {
    j["signal"] = app::SignalName(f.stop_signal);
    what = pp.name + " was stopped by " + app::SignalName(f.stop_signal);
  }
  if (f.restarted_s) {
    j["restarted_at_s"] = *f.restarted_s;
    j["restarted_pid"] = f.restarted_pid;
  }
  if (f.continued_s) {
    j["continued_at_s"] = *f.continued_s;
    j["stopped_for_s"] = *f.continued_s - f.session_s;
  }
  std::vector<std::string> said{
      what + " at t=" + Seconds(f.session_s) + " s" +
      (f.plant_cycle ? " (plant cycle " + std::to_string(*f.plant_cycle) + ")" : "") +
      "; the launcher: " + f.detail};
  // The others' events from the launcher's last sight of the process running (the fault came
  // after it, however late a loaded host let the launcher see it) to the next fault's. They are
  // what followed the fault, not proof that it caused them (a host stall can put the plant in
  // its safe state at any time).
  const std::int64_t at_ns = StampNs(f.at);
  const std::int64_t since_ns = StampNs(f.since);
  const std::int64_t until_ns = k + 1 < in.faults.size() ? StampNs(in.faults[k + 1].since)
                                                         : std::numeric_limits<std::int64_t>::max();
  nlohmann::json others = nlohmann::json::object();
  for (std::size_t o = 0; o < plan.processes.size(); ++o) {
    if (o == f.process || !in.outcomes.at(o).started) continue;
    const std::string& name = plan.processes[o].name;
    const bool running = std::find(f.running.begin(), f.running.end(), o) != f.running.end();
    nlohmann::json events = nlohmann::json::array();
    // The episode this fault caused: up to its first resumption (or to a second entry, for a
    // process that logs none); later ones are only counted (a liveliness flap of a loaded host
    // seconds later is not this fault's doing).
    std::vector<nlohmann::json> window = SafeStateEventsOf(in, o, since_ns, until_ns);
    std::size_t episode = 0;
    for (bool entered = false; episode < window.size(); ++episode) {
      const std::string event = window[episode].value("event", "");
      if (event == "enter" && entered) break;
      entered = entered || event == "enter";
      if (event == "resume") {
        ++episode;
        break;
      }
    }
    const std::size_t later = window.size() - episode;
    window.resize(episode);
    for (auto& e : window) {
      const double after_ms = static_cast<double>(e["stamp_ns"].get<std::int64_t>() - at_ns) / 1e6;
      const std::string event = e.value("event", "?");
      const std::string reason = e.value("reason", "");
      said.push_back(name + ": " +
                     (event == "enter"    ? "safe state"
                      : event == "resume" ? "left its safe state"
                                          : event) +
                     " at " + EventPlace(e) + ", " +
                     (after_ms >= 0 ? Seconds(after_ms, 0) + " ms after the fault was seen"
                                    : Seconds(-after_ms, 0) + " ms before the launcher saw it") +
                     (reason.empty() ? "" : " (" + reason + ")"));
      e["after_fault_ms"] = after_ms;
      events.push_back(std::move(e));
    }
    std::string then;
    if (!running) {
      then = "was not running";
    } else {
      const Fault* own = nullptr;
      for (std::size_t g = k + 1; g < in.faults.size() && own == nullptr; ++g) {
        if (in.faults[g].process == o) own = &in.faults[g];
      }
      const auto& st = in.outcomes[o].status;
      const std::string end = st ? st->Describe(true) : "still running";
      if (own != nullptr) {
        then = "kept running until it " +
               (own->kind == Fault::Kind::kDied
                    ? std::string("died")
                    : "was stopped by " + app::SignalName(own->stop_signal)) +
               " at t=" + Seconds(own->session_s) + " s";
      } else if (f.action == Fault::Action::kEndedSession) {
        then = "stopped with the session (" + end + ")";
      } else {
        then = "kept running to the end of the session (" + end + ")";
      }
    }
    if (later > 0) {
      said.push_back(name + ": " + std::to_string(later) +
                     " later safe-state event(s), not attributed to this fault");
    }
    said.push_back(name + ": " + then);
    others[name] = {{"running_at_fault", running},
                    {"then", then},
                    {"safe_state_events", events},
                    {"later_safe_state_events", later}};
  }
  j["others"] = others;
  j["consequences"] = said;
  return j;
}

// With the potentiometer sensor (40) the along-track error e1 is not observable (e1 = -r_s sin e3):
// the summary's convergence (e1, e2, e3 within tolerance) never comes. This is the same rule on
// what the controller can see, e2 and e3: the first time from which both stay within
// tolerance up to the first joint of the path (metrics::Summarize's rule without e1).
nlohmann::json ObservableConvergence(const std::vector<metrics::SampleRow>& rows,
                                     const metrics::SummaryOptions& o) {
  const auto within = [&o](const metrics::SampleRow& r) {
    return std::abs(r.e2) < o.tolerance_e12_m && std::abs(r.e3) < o.tolerance_e3_rad;
  };
  const double first_joint =
      o.joint_times_s.empty() ? std::numeric_limits<double>::infinity() : o.joint_times_s.front();
  std::size_t horizon = 0;
  while (horizon < rows.size() && rows[horizon].t < first_joint) ++horizon;
  nlohmann::json time = nullptr;
  if (horizon > 0 && within(rows[horizon - 1])) {
    std::size_t i = horizon - 1;
    while (i > 0 && within(rows[i - 1])) --i;
    time = rows[i].t;
  }
  return {{"time_s", time},
          {"errors", {"e2", "e3"}},
          {"e2_mm", o.tolerance_e12_m * 1e3},
          {"e3_deg", o.tolerance_e3_rad * 180.0 / 3.14159265358979323846},
          {"held_until_s", std::min(first_joint, rows.empty() ? 0.0 : rows.back().t)},
          {"note",
           "potentiometer sensor (40): e1 is not observable, so convergence_time_s (e1, e2, e3) "
           "stays null; this is the convergence of e2 and e3, what the controller sees"}};
}

Report MakeReport(const ReportInputs& in) {
  const Plan& plan = in.plan;
  const Session& session = plan.session;
  const scoring::JoinResult& join = in.join;
  Report r;
  r.exit_code = in.end == End::kInterrupted     ? app::ToInt(app::ExitCode::kInterrupted)
                : in.end == End::kPlantFinished ? app::ToInt(app::ExitCode::kOk)
                                                : app::ToInt(app::ExitCode::kError);
  const auto fail = [&r](const std::string& why) {
    r.lines.push_back(why);
    if (r.exit_code == app::ToInt(app::ExitCode::kOk)) {
      r.exit_code = app::ToInt(app::ExitCode::kError);
    }
  };
  const auto note = [&](const std::string& line) {
    if (!in.quiet) r.lines.push_back(line);
  };

  nlohmann::json& j = r.summary;
  if (!join.rows.empty()) {
    j = metrics::ToJson(metrics::Summarize(join.rows, in.summary_options), in.summary_options);
    if (in.potentiometer_sensor) {
      j["convergence_observable"] = ObservableConvergence(join.rows, in.summary_options);
    }
  } else if (plan.truth == TruthSource::kNone) {
    // A real robot: nothing measures its true state, so there is no table to score.
    j = nlohmann::json::object();
    note("note: plant kind " + session.plant.kind +
         ": a real robot publishes no wmr/ground_truth; no samples.csv, and summary.json holds "
         "the processes, their stats and health only");
  } else {
    j = nlohmann::json::object();
    fail("no ground-truth sample of robot " + std::to_string(session.robot_id) +
         " was received on wmr/ground_truth (domain " + std::to_string(session.domain_id) + ")");
  }
  j["session"] = {{"name", session.name},
                  {"file", in.session_file.string()},
                  {"scenario", session.scenario.string()},
                  {"scenario_name", in.scenario_name},
                  {"pacing", std::string(ToString(session.pacing))},
                  {"domain", session.domain_id},
                  {"robot_id", session.robot_id},
                  {"profiles", plan.profiles_file.string()},
                  {"security", plan.session.dds_security.empty()
                                   ? nlohmann::json(nullptr)
                                   : nlohmann::json(plan.session.dds_security.string())}};
  const double last_t = join.rows.empty() ? 0.0 : join.rows.back().t;
  if (session.recorder_enabled) {
    j["recording"] = (plan.out_dir / (session.name + ".mcap")).string();
  }
  j["ground_truth_source"] = std::string{ToString(plan.truth)};
  if (plan.truth == TruthSource::kEmulator) {
    j["ground_truth_note"] =
        "wmr/ground_truth is the emulated robot's true state, published by wmr-board-sim "
        "--publish-truth for scoring only; a real robot has none. The controller saw only the "
        "board's SENSOR_REPORT (Eq. (40) from 10-bit potentiometers) through the bridge.";
  } else if (plan.truth == TruthSource::kNone) {
    j["ground_truth_note"] = "a real robot: no wmr/ground_truth, so no samples.csv";
  }
  j["runner"] = {{"kind", "dds-session"},
                 {"wall_time_s", in.wall_s},
                 {"cpu_s", in.cpu_s},
                 {"speed_vs_real_time", in.wall_s > 0 ? last_t / in.wall_s : 0.0},
                 {"end", std::string(ToString(in.end))}};

  j["processes"] = ProcessesJson(in);
  j["health"] = HealthJson(in.health);
  j["dds"] = DdsJson(in, j["processes"]);
  j["faults"] = nlohmann::json::array();
  for (std::size_t k = 0; k < in.faults.size(); ++k) {
    j["faults"].push_back(FaultJson(in, k));
    std::string line = "fault " + std::to_string(k + 1) + " of " + std::to_string(in.faults.size());
    for (const auto& c : j["faults"].back()["consequences"])
      line += "\n    " + c.get<std::string>();
    note(line);
  }

  if (in.end == End::kPlantFinished && plan.truth != TruthSource::kNone &&
      join.ground_truth_missing > 0) {
    std::string seqs;
    for (auto s : join.missing_seqs) seqs += (seqs.empty() ? "" : ", ") + std::to_string(s);
    const std::string what =
        std::to_string(join.ground_truth_missing) + " of " + std::to_string(plan.last_seq + 1) +
        " ground-truth samples missing (seq " + seqs +
        (join.ground_truth_missing > join.missing_seqs.size() ? ", ..." : "") + ")";
    if (session.pacing == Pacing::kLockstep) {
      fail("lockstep run incomplete: " + what);
    } else {
      note("note: " + what + " (realtime: counted, not an error)");
    }
  }
  return r;
}

std::vector<Fault> RobotFaults(const std::vector<Fault>& faults,
                               const std::vector<std::size_t>& indices,
                               const std::vector<nlohmann::json>& fault_stats,
                               std::vector<nlohmann::json>* robot_fault_stats) {
  const auto local = [&indices](std::size_t i) -> std::optional<std::size_t> {
    const auto it = std::find(indices.begin(), indices.end(), i);
    if (it == indices.end()) return std::nullopt;
    return static_cast<std::size_t>(it - indices.begin());
  };
  std::vector<Fault> out;
  for (std::size_t k = 0; k < faults.size(); ++k) {
    const auto process = local(faults[k].process);
    if (!process) continue;
    Fault f = faults[k];
    f.process = *process;
    f.running.clear();
    for (std::size_t r : faults[k].running) {
      if (const auto l = local(r)) f.running.push_back(*l);
    }
    out.push_back(std::move(f));
    if (robot_fault_stats != nullptr) {
      robot_fault_stats->push_back(k < fault_stats.size() ? fault_stats[k] : nullptr);
    }
  }
  return out;
}

nlohmann::json FleetRow(const RobotReport& robot) {
  const nlohmann::json& s = robot.report.summary;
  const nlohmann::json dds = s.value("dds", nlohmann::json::object());
  const auto count = [&dds](const char* key) {
    return dds.contains(key) ? dds[key] : nlohmann::json(nullptr);
  };
  return {{"robot_id", robot.robot_id},
          {"scenario_name", robot.scenario_name},
          {"dir", robot.dir.string()},
          {"ok", robot.report.exit_code == app::ToInt(app::ExitCode::kOk)},
          {"samples", s.value("samples", nlohmann::json(0))},
          {"convergence_time_s", s.value("convergence_time_s", nlohmann::json(nullptr))},
          {"max_abs_error_after_convergence",
           s.value("max_abs_error_after_convergence", nlohmann::json(nullptr))},
          {"late_commands", count("late_commands")},
          {"safe_state_entries", count("safe_state_entries")},
          {"deadline_misses", count("deadline_misses")},
          {"ground_truth_missing", count("ground_truth_missing")}};
}

std::string FleetCsv(const nlohmann::json& fleet) {
  std::string out =
      "robot_id,scenario_name,ok,samples,convergence_time_s,e1_after_convergence_mm,"
      "e2_after_convergence_mm,e3_after_convergence_deg,late_commands,safe_state_entries,"
      "deadline_misses,ground_truth_missing\n";
  const auto cell = [](const nlohmann::json& v) -> std::string {
    if (v.is_null()) return "";
    if (v.is_string()) return v.get<std::string>();
    if (v.is_number_float()) return FormatDouble(v.get<double>());
    return v.dump();
  };
  for (const auto& row : fleet) {
    const nlohmann::json& after = row["max_abs_error_after_convergence"];
    const auto error = [&](const char* key) {
      return after.is_object() && after.contains(key) ? cell(after[key]) : std::string{};
    };
    out += cell(row["robot_id"]) + "," + cell(row["scenario_name"]) + "," + cell(row["ok"]) + "," +
           cell(row["samples"]) + "," + cell(row["convergence_time_s"]) + "," + error("e1_mm") +
           "," + error("e2_mm") + "," + error("e3_deg") + "," + cell(row["late_commands"]) + "," +
           cell(row["safe_state_entries"]) + "," + cell(row["deadline_misses"]) + "," +
           cell(row["ground_truth_missing"]) + "\n";
  }
  return out;
}

Report MakeFleetReport(const ReportInputs& in, const std::vector<RobotReport>& robots) {
  const Plan& plan = in.plan;
  const Session& session = plan.session;
  Report r;
  r.exit_code = app::ToInt(app::ExitCode::kOk);
  for (const RobotReport& robot : robots) {
    const int rc = robot.report.exit_code;
    // The worst: interrupted over failed over ok.
    if (rc == app::ToInt(app::ExitCode::kInterrupted) ||
        (rc != app::ToInt(app::ExitCode::kOk) && r.exit_code == app::ToInt(app::ExitCode::kOk))) {
      r.exit_code = rc;
    }
    for (const std::string& line : robot.report.lines) {
      r.lines.push_back(RobotName(robot.robot_id) + ": " + line);
    }
  }
  nlohmann::json& j = r.summary;
  j = nlohmann::json::object();
  nlohmann::json ids = nlohmann::json::array();
  for (const RobotReport& robot : robots) ids.push_back(robot.robot_id);
  j["session"] = {
      {"name", session.name},
      {"file", in.session_file.string()},
      {"pacing", std::string(ToString(session.pacing))},
      {"domain", session.domain_id},
      {"robots", ids},
      {"fleet_mode", std::string(ToString(session.fleet_mode))},
      {"profiles", plan.profiles_file.string()},
      {"security", session.dds_security.empty() ? nlohmann::json(nullptr)
                                                : nlohmann::json(session.dds_security.string())}};
  if (session.recorder_enabled) {
    j["recording"] = (plan.out_dir / (session.name + ".mcap")).string();
  }
  double robot_time_s = 0;
  for (const RobotReport& robot : robots) {
    robot_time_s += robot.report.summary.value("duration_s", 0.0);
  }
  j["runner"] = {{"kind", "dds-session"},
                 {"wall_time_s", in.wall_s},
                 {"cpu_s", in.cpu_s},
                 {"robot_time_s", robot_time_s},
                 {"end", std::string(ToString(in.end))}};
  j["fleet"] = nlohmann::json::array();
  for (const RobotReport& robot : robots) j["fleet"].push_back(FleetRow(robot));
  nlohmann::json dds = nlohmann::json::object();
  for (const char* key : {"ground_truth_expected", "ground_truth_received", "ground_truth_missing",
                          "late_commands", "safe_state_entries", "deadline_misses"}) {
    std::uint64_t sum = 0;
    for (const RobotReport& robot : robots) {
      const nlohmann::json& d = robot.report.summary.value("dds", nlohmann::json::object());
      if (d.contains(key) && d[key].is_number()) sum += d[key].get<std::uint64_t>();
    }
    dds[key] = sum;
  }
  j["dds"] = dds;
  j["processes"] = ProcessesJson(in);
  j["faults"] = nlohmann::json::array();
  for (std::size_t k = 0; k < in.faults.size(); ++k) j["faults"].push_back(FaultJson(in, k));
  return r;
}

std::string FinalLine(const Plan& plan, const scoring::JoinResult& join, double wall_s, bool ok) {
  const double last_t = join.rows.empty() ? 0.0 : join.rows.back().t;
  return plan.session.name + ": " + (ok ? "done" : "FAILED") + ": " +
         std::to_string(join.rows.size()) + " samples (" + FormatDouble(last_t) +
         " s of robot time) in " +
         FormatDouble(static_cast<double>(static_cast<long long>(wall_s * 10)) / 10) +
         " s; wrote " + plan.out_dir.string();
}

}  // namespace wmr::launcher
