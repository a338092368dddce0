#include "wmr/control/parameter_change.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <stdexcept>

#include "wmr/config/yaml_reader.hpp"
#include "wmr/control/controller_config.hpp"

namespace wmr::control {
namespace {

constexpr std::string_view kPrefix = "controller.";

std::string_view Trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

std::string Lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

ParameterProblem FromConfig(config::ConfigProblem p) {
  switch (p) {
    case config::ConfigProblem::kUnknownKey:
      return ParameterProblem::kUnknownName;
    case config::ConfigProblem::kWrongType:
      return ParameterProblem::kWrongType;
    case config::ConfigProblem::kNotFinite:
      return ParameterProblem::kNotFinite;
    case config::ConfigProblem::kOutOfRange:
      return ParameterProblem::kOutOfRange;
    case config::ConfigProblem::kOther:
      break;
  }
  return ParameterProblem::kInvalid;
}

// "controller.gains.k1=2,controller.switching=sgn": what an applied answer says it changed.
std::string Describe(const ParameterChange& change) {
  std::string out;
  for (const ParameterAssignment& a : change.assignments) {
    out += (out.empty() ? "" : ",") + a.name + "=" + a.value;
  }
  return out;
}

// How messages name a change: "request 12" (from the topic) or "scheduled change" (id 0).
std::string SourceOf(const ParameterChange& change) {
  return change.request_id != 0 ? "request " + std::to_string(change.request_id)
                                : std::string("scheduled change");
}

ParameterVerdict Refuse(ParameterProblem problem, std::string name, std::string message) {
  return {problem, std::move(name), std::move(message)};
}

// Copies the field `name` (a live name) from `from` into `to`.
void CopyField(const std::string& name, const ControllerParams& from, ControllerParams& to) {
  const std::string_view key = std::string_view(name).substr(kPrefix.size());
  if (key == "boundary_layer") {
    to.boundary_layer = from.boundary_layer;
  } else if (key == "switching") {
    to.switching = from.switching;
  } else {
    const std::string_view gain = key.substr(std::string_view("gains.").size());
    struct Field {
      std::string_view name;
      double Gains::*member;
    };
    static constexpr Field kFields[] = {
        {"k1", &Gains::k1}, {"k2", &Gains::k2},   {"k3", &Gains::k3},
        {"k4", &Gains::k4}, {"k22", &Gains::k22}, {"p1", &Gains::p1},
        {"p2", &Gains::p2}, {"q1", &Gains::q1},   {"q2", &Gains::q2}};
    for (const Field& f : kFields) {
      if (f.name == gain) to.gains.*f.member = from.gains.*f.member;
    }
  }
}

}  // namespace

const char* ProblemName(ParameterProblem problem) {
  switch (problem) {
    case ParameterProblem::kNone:
      return "none";
    case ParameterProblem::kUnknownName:
      return "unknown name";
    case ParameterProblem::kOutOfRange:
      return "out of range";
    case ParameterProblem::kNotFinite:
      return "not finite";
    case ParameterProblem::kWrongType:
      return "wrong type";
    case ParameterProblem::kMalformed:
      return "malformed";
    case ParameterProblem::kTooLate:
      return "too late";
    case ParameterProblem::kInvalid:
      return "invalid";
    case ParameterProblem::kNotSupported:
      return "not supported";
    case ParameterProblem::kNoAnswer:
      return "no answer";
  }
  return "?";
}

const std::vector<std::string>& LiveParameterNames() {
  static const std::vector<std::string> kNames = {
      "controller.gains.k1",       "controller.gains.k2",  "controller.gains.k3",
      "controller.gains.k4",       "controller.gains.k22", "controller.gains.p1",
      "controller.gains.p2",       "controller.gains.q1",  "controller.gains.q2",
      "controller.boundary_layer", "controller.switching"};
  return kNames;
}

ParameterVerdict ParseAssignment(std::string_view text, ParameterAssignment& out) {
  const std::size_t eq = text.find('=');
  if (eq == std::string_view::npos) {
    return Refuse(ParameterProblem::kMalformed, "",
                  "'" + std::string(text) + "': expected name=value");
  }
  const std::string_view name = Trim(text.substr(0, eq));
  const std::string_view value = Trim(text.substr(eq + 1));
  if (name.empty()) {
    return Refuse(ParameterProblem::kMalformed, "", "'" + std::string(text) + "': no name");
  }
  if (value.empty()) {
    return Refuse(ParameterProblem::kMalformed, std::string(name),
                  "'" + std::string(text) + "': no value");
  }
  out.name = std::string(name);
  const std::string lower = Lower(value);
  if (lower == "nan" || lower == "+nan" || lower == "-nan") {
    out.value = ".nan";
  } else if (lower == "inf" || lower == "+inf" || lower == "infinity" || lower == "+infinity") {
    out.value = ".inf";
  } else if (lower == "-inf" || lower == "-infinity") {
    out.value = "-.inf";
  } else {
    out.value = std::string(value);
  }
  return {};
}

ParameterVerdict ApplyAssignments(const ControllerParams& current,
                                  const std::vector<ParameterAssignment>& assignments,
                                  const std::string& source, ControllerParams& out) {
  if (assignments.empty()) {
    return Refuse(ParameterProblem::kMalformed, "", source + ": no assignment");
  }
  if (assignments.size() > kMaxAssignmentsPerChange) {
    return Refuse(ParameterProblem::kMalformed, "",
                  source + ": " + std::to_string(assignments.size()) + " assignments (at most " +
                      std::to_string(kMaxAssignmentsPerChange) + ")");
  }
  const auto& live = LiveParameterNames();
  // The controller: map a scenario would hold: its law (required by the reader) and the assigned
  // keys only, so nothing in force goes through a text round trip.
  YAML::Node root(YAML::NodeType::Map);
  root["law"] = LawName(current.law);
  for (const ParameterAssignment& a : assignments) {
    if (std::find(live.begin(), live.end(), a.name) == live.end()) {
      std::string list;
      for (const auto& n : live) list += (list.empty() ? "" : ", ") + n;
      return Refuse(ParameterProblem::kUnknownName, a.name,
                    source + ": " + a.name + " is not a live parameter (live: " + list + ")");
    }
    YAML::Node value;
    try {
      value = YAML::Load(a.value);
    } catch (const YAML::Exception& e) {
      return Refuse(ParameterProblem::kMalformed, a.name,
                    source + ": " + a.name + " = '" + a.value + "': not valid YAML: " + e.what());
    }
    const std::string key = a.name.substr(kPrefix.size());
    const std::size_t dot = key.find('.');
    if (dot == std::string::npos) {
      root[key] = value;
    } else {
      root[key.substr(0, dot)][key.substr(dot + 1)] = value;
    }
  }
  ControllerParams read;
  try {
    config::MapReader map(root, source, std::string(kPrefix));
    read = ReadControllerParams(map, current.nu_r_m_s, current.control_period_s);
  } catch (const config::ConfigError& e) {
    // The reader names the key in its message; find which one for the answer.
    std::string name;
    for (const ParameterAssignment& a : assignments) {
      if (std::string_view(e.what()).find(a.name + ":") != std::string_view::npos) name = a.name;
    }
    return Refuse(FromConfig(e.problem()), name, e.what());
  }
  ControllerParams next = current;
  for (const ParameterAssignment& a : assignments) CopyField(a.name, read, next);
  try {
    // The same check a scenario's controller gets, on what would be in force.
    SlidingModeController check(next, model::RobotModel{model::RobotParams{}});
  } catch (const std::invalid_argument& e) {
    return Refuse(ParameterProblem::kInvalid, "", source + ": " + e.what());
  }
  out = next;
  return {};
}

ParameterChange ParseScheduledChange(std::string_view text) {
  const std::string whole(text);
  const std::size_t colon = text.find(':');
  if (colon == std::string_view::npos) {
    throw config::ConfigError("change '" + whole + "': expected SEQ:name=value[,name=value...]",
                              config::ConfigProblem::kWrongType);
  }
  const std::string_view seq_text = Trim(text.substr(0, colon));
  ParameterChange change;
  std::uint64_t seq = 0;
  const auto [end, ec] = std::from_chars(seq_text.data(), seq_text.data() + seq_text.size(), seq);
  if (seq_text.empty() || ec != std::errc{} || end != seq_text.data() + seq_text.size()) {
    throw config::ConfigError("change '" + whole + "': '" + std::string(seq_text) +
                                  "' is not a seq (a whole number >= 0)",
                              config::ConfigProblem::kWrongType);
  }
  change.at_seq = seq;
  std::string_view rest = text.substr(colon + 1);
  while (true) {
    const std::size_t comma = rest.find(',');
    ParameterAssignment a;
    const ParameterVerdict v = ParseAssignment(rest.substr(0, comma), a);
    if (!v.ok()) throw config::ConfigError("change '" + whole + "': " + v.message);
    change.assignments.push_back(std::move(a));
    if (comma == std::string_view::npos) break;
    rest = rest.substr(comma + 1);
  }
  return change;
}

std::vector<ParameterChange> CheckedScheduledChanges(const std::vector<std::string>& texts,
                                                     const ControllerParams& initial) {
  std::vector<ParameterChange> out;
  ParameterSchedule check(initial);
  for (const std::string& text : texts) {
    ParameterChange c = ParseScheduledChange(text);
    const ChangeOutcome o = check.Submit(c, std::nullopt);
    if (o.state == ChangeState::kRejected) {
      throw config::ConfigError("change '" + text + "': " + ProblemName(o.verdict.problem) + ": " +
                                o.verdict.message);
    }
    out.push_back(std::move(c));
  }
  return out;
}

std::string FormatScheduledChange(const ParameterChange& change) {
  std::string out = std::to_string(change.at_seq.value_or(0)) + ":";
  for (std::size_t i = 0; i < change.assignments.size(); ++i) {
    out += (i == 0 ? "" : ",") + change.assignments[i].name + "=" + change.assignments[i].value;
  }
  return out;
}

ChangeOutcome ParameterSchedule::Submit(const ParameterChange& change,
                                        std::optional<std::uint64_t> last_updated) {
  ChangeOutcome outcome;
  outcome.request_id = change.request_id;
  const std::string source = SourceOf(change);
  if (change.at_seq && last_updated && *change.at_seq <= *last_updated) {
    outcome.verdict = Refuse(ParameterProblem::kTooLate, "",
                             source + ": seq " + std::to_string(*change.at_seq) +
                                 " has been updated already (the last was " +
                                 std::to_string(*last_updated) + ")");
    return outcome;
  }
  ControllerParams checked;
  outcome.verdict = ApplyAssignments(params_, change.assignments, source, checked);
  if (!outcome.verdict.ok()) return outcome;
  outcome.state = ChangeState::kScheduled;
  outcome.verdict.message = Describe(change);
  outcome.seq = change.at_seq.value_or(last_updated ? *last_updated + 1 : 0);
  held_.push_back(change);
  return outcome;
}

bool ParameterSchedule::DueBefore(std::uint64_t seq, std::vector<ChangeOutcome>& outcomes) {
  if (held_.empty()) return false;
  std::vector<ParameterChange> due;
  std::vector<ParameterChange> later;
  for (ParameterChange& c : held_) {
    (!c.at_seq || *c.at_seq <= seq ? due : later).push_back(std::move(c));
  }
  held_ = std::move(later);
  // An immediate change counts as due at `seq` itself; stable: submission order among equals.
  std::stable_sort(due.begin(), due.end(),
                   [seq](const ParameterChange& a, const ParameterChange& b) {
                     return a.at_seq.value_or(seq) < b.at_seq.value_or(seq);
                   });
  bool changed = false;
  for (const ParameterChange& c : due) {
    ChangeOutcome outcome;
    outcome.request_id = c.request_id;
    outcome.verdict = ApplyAssignments(params_, c.assignments, SourceOf(c), params_);
    if (outcome.verdict.ok()) {
      outcome.verdict.message = Describe(c);
      outcome.state = ChangeState::kApplied;
      outcome.seq = seq;
      changed = true;
    }
    outcomes.push_back(std::move(outcome));
  }
  return changed;
}

}  // namespace wmr::control
