#include "wmr/recorder/recording.hpp"

#include <algorithm>
#include <charconv>
#include <ostream>
#include <system_error>

#include "wmr/mcap/file_io.h"

namespace wmr::recorder {
namespace {

template <class T>
MessageType TypeTag();
template <>
MessageType TypeTag<msg::SensorSample>() {
  return MessageType::kSensorSample;
}
template <>
MessageType TypeTag<msg::Command>() {
  return MessageType::kCommand;
}
template <>
MessageType TypeTag<msg::GroundTruth>() {
  return MessageType::kGroundTruth;
}
template <>
MessageType TypeTag<msg::ControllerState>() {
  return MessageType::kControllerState;
}
template <>
MessageType TypeTag<msg::Health>() {
  return MessageType::kHealth;
}
template <>
MessageType TypeTag<msg::ParameterRequest>() {
  return MessageType::kParameterRequest;
}
template <>
MessageType TypeTag<msg::ParameterAnswer>() {
  return MessageType::kParameterAnswer;
}

template <class T>
std::size_t WriteCsvOf(const LoadedRecording& r, std::string_view topic, std::ostream& out) {
  const std::vector<T> samples = DecodeTopic<T>(r, topic);
  out << CsvHeaderOf<T>() << '\n';
  for (const T& s : samples) out << CsvRowOf(s) << '\n';
  return samples.size();
}

}  // namespace

std::optional<MessageType> MessageTypeFromName(std::string_view name) {
  if (name == TypeName<msg::SensorSample>()) return MessageType::kSensorSample;
  if (name == TypeName<msg::Command>()) return MessageType::kCommand;
  if (name == TypeName<msg::GroundTruth>()) return MessageType::kGroundTruth;
  if (name == TypeName<msg::ControllerState>()) return MessageType::kControllerState;
  if (name == TypeName<msg::Health>()) return MessageType::kHealth;
  if (name == TypeName<msg::ParameterRequest>()) return MessageType::kParameterRequest;
  if (name == TypeName<msg::ParameterAnswer>()) return MessageType::kParameterAnswer;
  return std::nullopt;
}

const mcap::Channel* LoadedRecording::FindChannel(std::string_view topic) const {
  for (const auto& c : recording.channels) {
    if (c.topic == topic) return &c;
  }
  return nullptr;
}

std::optional<MessageType> LoadedRecording::TypeOf(std::uint16_t channel_id) const {
  for (const auto& [id, type] : channel_types) {
    if (id == channel_id) return type;
  }
  return std::nullopt;
}

LoadedRecording LoadRecording(const std::filesystem::path& file, bool allow_incomplete) {
  const std::string name = file.string();
  std::vector<std::byte> bytes;
  try {
    bytes = mcap::LoadFile(file);
  } catch (const std::system_error& e) {
    throw RecordingError(name + ": cannot read: " + e.what());
  }
  return ReadRecording(bytes, file, allow_incomplete);
}

LoadedRecording ReadRecording(std::span<const std::byte> bytes, const std::filesystem::path& file,
                              bool allow_incomplete) {
  const std::string name = file.string();
  mcap::ReadResult result = mcap::McapReader().TryReadAll(bytes);
  if (!result.recording) {
    throw RecordingError(name + ": not a readable MCAP file: " + result.error);
  }
  LoadedRecording out;
  out.file = file;
  out.recording = std::move(*result.recording);
  const mcap::ReadReport& report = out.recording.report;
  if (!report.complete && !allow_incomplete) {
    throw RecordingError(name + ": incomplete recording (" + report.problem + "; " +
                         std::to_string(report.complete_chunks) + " complete chunks, " +
                         std::to_string(report.messages) +
                         " messages readable): the recorder was killed or the file was cut; "
                         "--allow-incomplete uses what is there");
  }
  for (const auto& c : out.recording.channels) {
    const auto schema = std::find_if(out.recording.schemas.begin(), out.recording.schemas.end(),
                                     [&](const mcap::Schema& s) { return s.id == c.schema_id; });
    if (schema == out.recording.schemas.end() || c.message_encoding != "cdr") continue;
    if (const auto type = MessageTypeFromName(schema->name)) {
      out.channel_types.emplace_back(c.id, *type);
    }
  }
  return out;
}

template <class T>
std::vector<T> DecodeTopic(const LoadedRecording& r, std::string_view topic) {
  std::vector<std::uint16_t> ids;
  for (const auto& c : r.recording.channels) {
    if (c.topic != topic) continue;
    if (r.TypeOf(c.id) != TypeTag<T>()) {
      throw RecordingError(r.file.string() + ": channel " + std::to_string(c.id) + " (" + c.topic +
                           ") does not hold " + TypeName<T>());
    }
    ids.push_back(c.id);
  }
  std::vector<T> out;
  for (const auto& m : r.recording.messages) {
    if (std::find(ids.begin(), ids.end(), m.channel_id) == ids.end()) continue;
    T sample;
    if (!DeserializeCdr(m.data, sample)) {
      throw RecordingError(r.file.string() + ": a message on " + std::string(topic) +
                           " (log time " + std::to_string(m.log_time) + ") is not a valid " +
                           TypeName<T>());
    }
    out.push_back(std::move(sample));
  }
  return out;
}

template std::vector<msg::SensorSample> DecodeTopic(const LoadedRecording&, std::string_view);
template std::vector<msg::Command> DecodeTopic(const LoadedRecording&, std::string_view);
template std::vector<msg::GroundTruth> DecodeTopic(const LoadedRecording&, std::string_view);
template std::vector<msg::ControllerState> DecodeTopic(const LoadedRecording&, std::string_view);
template std::vector<msg::Health> DecodeTopic(const LoadedRecording&, std::string_view);
template std::vector<msg::ParameterRequest> DecodeTopic(const LoadedRecording&, std::string_view);
template std::vector<msg::ParameterAnswer> DecodeTopic(const LoadedRecording&, std::string_view);

std::size_t WriteTopicCsv(const LoadedRecording& r, std::string_view topic, std::ostream& out) {
  const mcap::Channel* channel = r.FindChannel(topic);
  if (channel == nullptr) {
    std::string topics;
    for (const auto& c : r.recording.channels) topics += (topics.empty() ? "" : ", ") + c.topic;
    throw RecordingError(r.file.string() + ": no channel for topic " + std::string(topic) +
                         " (it has: " + (topics.empty() ? "none" : topics) + ")");
  }
  const auto type = r.TypeOf(channel->id);
  if (!type) {
    throw RecordingError(r.file.string() + ": topic " + std::string(topic) +
                         " has a type this tool does not know");
  }
  switch (*type) {
    case MessageType::kSensorSample:
      return WriteCsvOf<msg::SensorSample>(r, topic, out);
    case MessageType::kCommand:
      return WriteCsvOf<msg::Command>(r, topic, out);
    case MessageType::kGroundTruth:
      return WriteCsvOf<msg::GroundTruth>(r, topic, out);
    case MessageType::kControllerState:
      return WriteCsvOf<msg::ControllerState>(r, topic, out);
    case MessageType::kHealth:
      return WriteCsvOf<msg::Health>(r, topic, out);
    case MessageType::kParameterRequest:
      return WriteCsvOf<msg::ParameterRequest>(r, topic, out);
    case MessageType::kParameterAnswer:
      return WriteCsvOf<msg::ParameterAnswer>(r, topic, out);
  }
  return 0;
}

scoring::JoinResult JoinRecordedSamples(const LoadedRecording& r, std::uint16_t robot_id,
                                        std::optional<std::uint64_t> last_seq) {
  std::vector<msg::GroundTruth> truth;
  if (r.FindChannel(msg::kGroundTruthTopic) != nullptr) {
    truth = DecodeTopic<msg::GroundTruth>(r, msg::kGroundTruthTopic);
  }
  std::vector<msg::ControllerState> states;
  if (r.FindChannel(msg::kControllerStateTopic) != nullptr) {
    states = DecodeTopic<msg::ControllerState>(r, msg::kControllerStateTopic);
  }
  std::erase_if(truth, [&](const msg::GroundTruth& g) { return g.robot_id() != robot_id; });
  std::erase_if(states, [&](const msg::ControllerState& s) { return s.robot_id() != robot_id; });
  if (truth.empty()) {
    throw RecordingError(r.file.string() + ": no wmr/ground_truth sample of robot " +
                         std::to_string(robot_id));
  }
  std::uint64_t last = 0;
  for (const auto& g : truth) last = std::max<std::uint64_t>(last, g.seq());
  return scoring::JoinSamples(truth, states, last_seq.value_or(last));
}

std::vector<std::uint16_t> RecordedRobots(const LoadedRecording& r) {
  std::vector<std::uint16_t> ids;
  if (r.FindChannel(msg::kGroundTruthTopic) == nullptr) return ids;
  for (const auto& g : DecodeTopic<msg::GroundTruth>(r, msg::kGroundTruthTopic)) {
    if (std::find(ids.begin(), ids.end(), g.robot_id()) == ids.end()) ids.push_back(g.robot_id());
  }
  std::sort(ids.begin(), ids.end());
  return ids;
}

std::vector<const mcap::Message*> SelectReplayWindow(
    const mcap::Recording& r, const std::function<bool(std::uint16_t channel_id)>& accepts,
    mcap::Timestamp start_ns, mcap::Timestamp window_ns) {
  const auto& all = r.messages;
  std::vector<const mcap::Message*> selected;
  if (all.empty()) return selected;
  mcap::Timestamp first = all.front().log_time;
  for (const auto& m : all) first = std::min(first, m.log_time);
  for (const auto& m : all) {
    if (!accepts(m.channel_id)) continue;
    const mcap::Timestamp rel = m.log_time - first;
    if (rel < start_ns || (window_ns > 0 && rel >= start_ns + window_ns)) continue;
    selected.push_back(&m);
  }
  std::stable_sort(selected.begin(), selected.end(),
                   [](const auto* a, const auto* b) { return a->log_time < b->log_time; });
  return selected;
}

std::vector<msg::ParameterAnswer> AppliedParameterChanges(const LoadedRecording& r,
                                                          std::uint16_t robot_id) {
  std::vector<msg::ParameterAnswer> out;
  if (r.FindChannel(msg::kParameterAnswerTopic) == nullptr) return out;
  for (msg::ParameterAnswer& a : DecodeTopic<msg::ParameterAnswer>(r, msg::kParameterAnswerTopic)) {
    if (a.robot_id() == robot_id && a.outcome() == msg::PARAMETER_APPLIED) {
      out.push_back(std::move(a));
    }
  }
  return out;
}

void WriteParameterChangesCsv(const std::vector<msg::ParameterAnswer>& applied, std::ostream& out) {
  out << "t_s,seq,request_id,process,change\n";
  for (const msg::ParameterAnswer& a : applied) {
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, a.applied_t_s());
    std::string change;  // quoted: it holds commas; a quote is doubled
    for (const char c : a.message().to_string())
      change += c == '"' ? std::string("\"\"") : std::string(1, c);
    out << std::string_view(buf, static_cast<std::size_t>(r.ptr - buf)) << ',' << a.applied_seq()
        << ',' << a.request_id() << ',' << a.process().to_string() << ",\"" << change << "\"\n";
  }
}

nlohmann::json JoinCountsJson(const scoring::JoinResult& join) {
  return {{"ground_truth_received", join.ground_truth_received},
          {"ground_truth_missing", join.ground_truth_missing},
          {"ground_truth_duplicates", join.ground_truth_duplicates},
          {"controller_state_missing", join.controller_state_missing}};
}

}  // namespace wmr::recorder
