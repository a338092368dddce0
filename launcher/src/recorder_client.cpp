#include "wmr/launcher/recorder_client.hpp"

#include <ostream>
#include <random>

#include "wmr/app/exit_code.hpp"
#include "wmr/dds/node.hpp"
#include "wmr/dds/participant_factory.hpp"
#include "wmr/dds/stamp.hpp"

namespace wmr::launcher {
namespace {

using std::chrono::milliseconds;

std::optional<msg::RecorderCommand> CommandOf(const std::string& name) {
  if (name == "pause") return msg::RECORDER_PAUSE;
  if (name == "resume") return msg::RECORDER_RESUME;
  if (name == "split") return msg::RECORDER_SPLIT;
  if (name == "snapshot") return msg::RECORDER_SNAPSHOT;
  if (name == "status") return msg::RECORDER_STATUS;
  return std::nullopt;
}

void Print(const msg::RecorderStatus& s, std::ostream& out) {
  out << "recorder " << s.recorder().to_string() << ": "
      << (s.snapshot_mode() ? "snapshot mode" : "continuous") << ", "
      << (s.paused() ? "paused" : "recording") << "\n"
      << "  file          " << (s.file().size() == 0 ? "(none)" : s.file().to_string()) << "\n"
      << "  files closed  " << s.files_closed() << "\n"
      << "  written       " << s.written() << "\n";
  if (s.snapshot_mode()) out << "  buffered      " << s.buffered() << "\n";
  out << "  request " << s.last_request_id() << ": " << (s.last_request_ok() ? "done" : "REFUSED")
      << ": " << s.message().to_string() << "\n";
}

}  // namespace

int SendRecorderRequest(const RecorderRequestOptions& o, std::ostream& out, std::ostream& err) {
  const auto command = CommandOf(o.command);
  if (!command) {
    err << "wmr-hil recorder: unknown command \"" << o.command
        << "\" (pause, resume, split, snapshot, status)\n";
    return app::ToInt(app::ExitCode::kBadInput);
  }
  if (o.recorder.empty() || o.recorder.size() > 64 || o.recorder == "*") {
    err << "wmr-hil recorder: --name must name one recorder (1 to 64 characters, not \"*\")\n";
    return app::ToInt(app::ExitCode::kBadInput);
  }
  dds::ParticipantOptions po;
  po.domain_id = o.target.domain_id;
  po.profiles_file = o.target.dds_profiles;
  po.security_dir = o.target.dds_security;
  po.security_identity = "launcher";
  dds::ParticipantFactory factory(po, [](std::string_view) {});
  dds::Node node(factory);
  auto status_reader = node.CreateReader<msg::RecorderStatus>();
  auto request_writer = node.CreateWriter<msg::RecorderRequest>();
  // The request is VOLATILE: it reaches only the recorders matched when it is written.
  if (!request_writer.WaitForMatched(1, o.timeout)) {
    err << "wmr-hil recorder: no recorder on domain " << o.target.domain_id << " within "
        << o.timeout.count() << " ms (is wmr-record running, with this domain and "
        << "profile?)\n";
    return app::ToInt(app::ExitCode::kMissingPeer);
  }
  std::random_device rd;
  const std::uint64_t id = (static_cast<std::uint64_t>(rd()) << 32 | rd()) | 1;  // never 0
  msg::RecorderRequest r;
  r.recorder(o.recorder);
  r.request_id(id);
  r.stamp_ns(dds::MonotonicNowNs());
  r.action(*command);
  r.reason(o.reason.substr(0, 128));
  if (!request_writer.Write(r)) {
    err << "wmr-hil recorder: writing the request failed\n";
    return app::ToInt(app::ExitCode::kError);
  }
  const auto deadline = std::chrono::steady_clock::now() + o.timeout;
  msg::RecorderStatus s;
  while (std::chrono::steady_clock::now() < deadline) {
    status_reader.WaitForData(milliseconds(50));
    while (status_reader.Take(s)) {
      if (s.recorder().to_string() != o.recorder || s.last_request_id() != id) continue;
      Print(s, out);
      return app::ToInt(s.last_request_ok() ? app::ExitCode::kOk : app::ExitCode::kError);
    }
  }
  err << "wmr-hil recorder: no answer from recorder \"" << o.recorder << "\" within "
      << o.timeout.count() << " ms (another --name?)\n";
  return app::ToInt(app::ExitCode::kMissingPeer);
}

}  // namespace wmr::launcher
