#pragma once
// Reading a wmr-hil recording back (no participant): loading and checking the file, which type
// each channel holds, decoding its messages, the topic CSV and the sample table.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "wmr/mcap/reader.h"
#include "wmr/recorder/messages.hpp"
#include "wmr/scoring/sample_join.hpp"

namespace wmr::recorder {

// The input is not a readable recording: missing, not MCAP, corrupted, truncated (unless
// allowed), or a message that does not decode. what() says which, with the file name.
class RecordingError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class MessageType {
  kSensorSample,
  kCommand,
  kGroundTruth,
  kControllerState,
  kHealth,
  kParameterRequest,
  kParameterAnswer
};

// From the schema name (wmr::msg::SensorSample, ...); empty for a schema that is not ours.
std::optional<MessageType> MessageTypeFromName(std::string_view schema_name);

struct LoadedRecording {
  std::filesystem::path file;
  mcap::Recording recording;
  // The type of each channel, by channel id (channels of unknown types are absent).
  std::vector<std::pair<std::uint16_t, MessageType>> channel_types;

  const mcap::Channel* FindChannel(std::string_view topic) const;
  std::optional<MessageType> TypeOf(std::uint16_t channel_id) const;
};

// Loads and reads the whole file. A file without a footer (recorder killed) throws unless
// allow_incomplete; then the complete chunks are used. Throws RecordingError.
LoadedRecording LoadRecording(const std::filesystem::path& file, bool allow_incomplete);
// The same for a recording's bytes held in memory; `file` names it in messages.
LoadedRecording ReadRecording(std::span<const std::byte> bytes, const std::filesystem::path& file,
                              bool allow_incomplete);

// Decodes every message of `topic` as T, in file order. Throws RecordingError if a message does
// not decode or the channel's type is not T.
template <class T>
std::vector<T> DecodeTopic(const LoadedRecording& r, std::string_view topic);

// Writes the CSV of `topic` (header = the type's fields): the number of rows. Throws
// RecordingError for an unknown topic.
std::size_t WriteTopicCsv(const LoadedRecording& r, std::string_view topic, std::ostream& out);

// ground_truth joined with controller_state by seq, as the session launcher does
// (scoring::JoinSamples); samples of other robots are left out. last_seq: the plant's last cycle,
// default the highest ground-truth seq recorded.
scoring::JoinResult JoinRecordedSamples(const LoadedRecording& r, std::uint16_t robot_id,
                                        std::optional<std::uint64_t> last_seq = {});
// The robot ids of the wmr/ground_truth samples of a recording, ascending (a fleet's robots).
std::vector<std::uint16_t> RecordedRobots(const LoadedRecording& r);

// The messages a replay publishes, by ascending log time (file order among equal times): those of
// the channels `accepts` takes whose log time, relative to the earliest message of the recording
// (of any channel), lies in [start_ns, start_ns + window_ns); window_ns 0: up to the end.
std::vector<const mcap::Message*> SelectReplayWindow(
    const mcap::Recording& r, const std::function<bool(std::uint16_t channel_id)>& accepts,
    mcap::Timestamp start_ns, mcap::Timestamp window_ns);

// The applied parameter changes (wmr/parameter_answer, outcome APPLIED) of `robot_id`, in file
// order; none when the recording has no such channel (recorded before issue 15).
std::vector<msg::ParameterAnswer> AppliedParameterChanges(const LoadedRecording& r,
                                                          std::uint16_t robot_id);
// parameter_changes.csv: t_s,seq,request_id,process,change (one row per applied change).
void WriteParameterChangesCsv(const std::vector<msg::ParameterAnswer>& applied, std::ostream& out);

// The join's counts, the "dds" object of summary.json: ground_truth_received,
// ground_truth_missing, ground_truth_duplicates and controller_state_missing.
nlohmann::json JoinCountsJson(const scoring::JoinResult& join);

}  // namespace wmr::recorder
