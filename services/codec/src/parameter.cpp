#include "wmr/codec/parameter.hpp"

#include <stdexcept>
#include <string>

namespace wmr::codec {
namespace {

template <std::size_t N>
eprosima::fastrtps::fixed_string<N> Checked(const std::string& text, const char* what) {
  if (text.size() > N) {
    throw std::invalid_argument(std::string(what) + " '" + text + "' is longer than " +
                                std::to_string(N) + " characters");
  }
  return eprosima::fastrtps::fixed_string<N>(text);
}

template <std::size_t N>
eprosima::fastrtps::fixed_string<N> Cut(const std::string& text) {
  return eprosima::fastrtps::fixed_string<N>(text.substr(0, N));
}

}  // namespace

msg::ParameterRequest ToParameterRequestMsg(const control::ParameterChange& change,
                                            std::uint16_t robot_id, std::string_view process,
                                            std::int64_t stamp_ns) {
  if (change.assignments.size() > control::kMaxAssignmentsPerChange) {
    throw std::invalid_argument(std::to_string(change.assignments.size()) +
                                " assignments in one change (at most " +
                                std::to_string(control::kMaxAssignmentsPerChange) + ")");
  }
  msg::ParameterRequest r;
  r.robot_id(robot_id);
  r.process(Checked<64>(std::string(process), "process name"));
  r.request_id(change.request_id);
  r.stamp_ns(stamp_ns);
  r.has_apply_seq(change.at_seq.has_value());
  r.apply_seq(change.at_seq.value_or(0));
  for (const control::ParameterAssignment& a : change.assignments) {
    msg::ParameterAssignment m;
    m.name(Checked<kMaxParameterTextChars>(a.name, "name"));
    m.value(Checked<kMaxParameterTextChars>(a.value, "value"));
    r.values().push_back(m);
  }
  return r;
}

control::ParameterChange ToParameterChange(const msg::ParameterRequest& r) {
  control::ParameterChange c;
  c.request_id = r.request_id();
  if (r.has_apply_seq()) c.at_seq = r.apply_seq();
  for (const msg::ParameterAssignment& a : r.values()) {
    c.assignments.push_back({a.name().to_string(), a.value().to_string()});
  }
  return c;
}

msg::ParameterAnswer ToParameterAnswerMsg(const control::ChangeOutcome& o, std::uint16_t robot_id,
                                          std::string_view process, double t_s,
                                          std::int64_t stamp_ns) {
  msg::ParameterAnswer a;
  a.robot_id(robot_id);
  a.process(Cut<64>(std::string(process)));
  a.request_id(o.request_id);
  a.stamp_ns(stamp_ns);
  a.outcome(o.state == control::ChangeState::kApplied     ? msg::PARAMETER_APPLIED
            : o.state == control::ChangeState::kScheduled ? msg::PARAMETER_SCHEDULED
                                                          : msg::PARAMETER_REJECTED);
  a.reason(static_cast<msg::ParameterReason>(o.verdict.problem));
  a.applied_seq(o.state == control::ChangeState::kRejected ? 0 : o.seq);
  a.applied_t_s(o.state == control::ChangeState::kApplied ? t_s : 0.0);
  a.name(Cut<64>(o.verdict.name));
  a.message(Cut<256>(o.verdict.message));
  return a;
}

const char* OutcomeName(msg::ParameterOutcome outcome) {
  switch (outcome) {
    case msg::PARAMETER_SCHEDULED:
      return "scheduled";
    case msg::PARAMETER_APPLIED:
      return "applied";
    case msg::PARAMETER_REJECTED:
      return "rejected";
  }
  return "?";
}

const char* ReasonName(msg::ParameterReason reason) {
  return control::ProblemName(static_cast<control::ParameterProblem>(reason));
}

}  // namespace wmr::codec
