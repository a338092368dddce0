#include "wmr/launcher/set.hpp"

#include <cstdio>
#include <iostream>
#include <random>
#include <sstream>

#include "wmr/app/exit_code.hpp"
#include "wmr/codec/parameter.hpp"
#include "wmr/dds/node.hpp"
#include "wmr/dds/stamp.hpp"
#include "wmr/launcher/session.hpp"
#include "wmr/launcher/tool_target.hpp"

namespace wmr::launcher {
namespace {

using Clock = std::chrono::steady_clock;

int Fail(app::ExitCode code, const std::string& line) {
  std::cerr << "wmr-hil set: " << line << "\n";
  return app::ToInt(code);
}

// A request id no other requester of this host picks by chance: 64 random bits, never 0 (the
// answers to a controller's own scheduled changes carry 0).
std::uint64_t NewRequestId() {
  std::random_device rd;
  std::uint64_t id = 0;
  while (id == 0) id = (static_cast<std::uint64_t>(rd()) << 32) ^ rd();
  return id;
}

}  // namespace

std::string DescribeAnswer(const msg::ParameterAnswer& a) {
  std::ostringstream out;
  out << codec::OutcomeName(a.outcome());
  switch (a.outcome()) {
    case msg::PARAMETER_APPLIED:
      out << " at seq " << a.applied_seq() << " (t = " << FormatDouble(a.applied_t_s()) << " s)";
      break;
    case msg::PARAMETER_SCHEDULED:
      out << " for seq " << a.applied_seq();
      break;
    case msg::PARAMETER_REJECTED:
      out << " (" << codec::ReasonName(a.reason()) << "): " << a.message().to_string();
      break;
  }
  out << " [" << a.process().to_string() << ", robot " << a.robot_id() << ", request "
      << a.request_id() << "]";
  return out.str();
}

int RunSet(const SetOptions& o) {
  control::ParameterChange change;
  for (const std::string& text : o.assignments) {
    control::ParameterAssignment a;
    const control::ParameterVerdict v = control::ParseAssignment(text, a);
    if (!v.ok()) return Fail(app::ExitCode::kBadInput, v.message);
    change.assignments.push_back(a);
  }
  if (change.assignments.empty()) return Fail(app::ExitCode::kBadInput, "no name=value given");
  change.at_seq = o.at_seq;
  change.request_id = NewRequestId();

  ToolTarget target;
  try {
    target = ResolveToolTarget(o.target);
  } catch (const std::exception& e) {
    return Fail(app::ExitCode::kBadInput, e.what());
  }
  dds::ParticipantOptions po;
  std::uint16_t robot_id = target.robot_id;
  const std::uint32_t domain = target.domain_id;
  int readers = target.recorder_enabled ? 2 : 1;
  po.profiles_file = target.dds_profiles;
  po.security_dir = target.dds_security;
  po.security_identity = "launcher";
  if (o.robot_id) robot_id = *o.robot_id;
  const std::string process = o.process.value_or(target.parameter_process);
  if (o.readers) readers = *o.readers;
  if (!o.profiles.empty()) po.profiles_file = o.profiles;
  po.domain_id = domain;

  msg::ParameterRequest request;
  try {
    request = codec::ToParameterRequestMsg(change, robot_id, process, dds::MonotonicNowNs());
  } catch (const std::invalid_argument& e) {
    return Fail(app::ExitCode::kBadInput, e.what());
  }
  dds::ParticipantFactory factory(po);
  dds::Node node(factory);
  auto answers = node.CreateReader<msg::ParameterAnswer>();
  auto requests = node.CreateWriter<msg::ParameterRequest>();
  const auto timeout = std::chrono::milliseconds(static_cast<long>(o.timeout_s * 1e3));
  // A controller is there when its answer writer matched ours, and every expected reader of
  // the request (the controller's, the recorder's) has matched: this process exits once it has
  // its answer, and its TRANSIENT_LOCAL history goes with it.
  if (!dds::WaitUntil(
          [&] { return answers.status().matched() >= 1 && requests.status().matched() >= readers; },
          timeout)) {
    return Fail(app::ExitCode::kMissingPeer,
                "no " + process + " on domain " + std::to_string(domain) + " after " +
                    FormatDouble(o.timeout_s) + " s (wmr/parameter_answer writers " +
                    std::to_string(answers.status().matched()) + " of 1, wmr/parameter_request " +
                    "readers " + std::to_string(requests.status().matched()) + " of " +
                    std::to_string(readers) + ")");
  }
  if (!requests.Write(request)) {
    return Fail(app::ExitCode::kError, "could not write wmr/parameter_request");
  }
  const Clock::time_point deadline = Clock::now() + timeout;
  bool scheduled = false;
  while (Clock::now() < deadline) {
    answers.WaitForData(std::chrono::milliseconds(100));
    msg::ParameterAnswer a;
    while (answers.Take(a)) {
      if (a.request_id() != change.request_id || a.robot_id() != robot_id ||
          a.process().to_string() != process) {
        continue;
      }
      std::cout << DescribeAnswer(a) << "\n" << std::flush;
      if (a.outcome() == msg::PARAMETER_APPLIED) return app::ToInt(app::ExitCode::kOk);
      if (a.outcome() == msg::PARAMETER_REJECTED) return app::ToInt(app::ExitCode::kBadInput);
      scheduled = true;
    }
  }
  return Fail(app::ExitCode::kMissingPeer,
              std::string(scheduled ? "scheduled but not applied" : "no answer") + " within " +
                  FormatDouble(o.timeout_s) + " s (request " + std::to_string(change.request_id) +
                  " to " + process + ", robot " + std::to_string(robot_id) + ", domain " +
                  std::to_string(domain) + ")");
}

}  // namespace wmr::launcher
