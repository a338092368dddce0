// Writes the seed corpus of the recording fuzz target (fuzz/README.md) with the project's own
// MCAP writer and CDR serialization, as wmr-record writes a session:
//
//   build/recorder/wmr_recording_fuzz_seeds recorder/fuzz/corpus
//
// OUT/valid/: small recordings the tools must accept (closed, each compression; one with every
// CRC set to 0, which the spec reads as "not computed", so that mutations of a payload reach the
// decoders; one whose writer was killed). OUT/damaged/: cut, flipped and impossible variants
// (a record length of 2^63, a chunk claiming 2^40 bytes). Deterministic: the same bytes each run.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "wmr/mcap/byte_sink.h"
#include "wmr/mcap/writer.h"
#include "wmr/msg/topics.hpp"
#include "wmr/recorder/messages.hpp"

namespace {

namespace fs = std::filesystem;
namespace mcap = wmr::mcap;
namespace msg = wmr::msg;
using Bytes = std::vector<std::byte>;

constexpr std::uint64_t kStart = 1'700'000'000'000'000'000ULL;
constexpr std::uint64_t kPeriod = 10'000'000;  // 10 ms
// The schema text is cut short: the reader does not parse it, and small seeds fuzz faster.
constexpr std::string_view kSchema = "// idl/wmr.idl (shortened for the fuzz seeds)";

struct Ids {
  std::uint16_t sensor, command, truth, state, health;
};

template <class T>
std::uint16_t AddTopic(mcap::McapWriter& w, std::string_view topic) {
  const std::string type = wmr::recorder::TypeName<T>();
  const std::uint16_t schema = w.AddSchema(type, "omgidl", kSchema);
  return w.AddChannel(topic, "cdr", schema, {{"type", type}, {"qos_variant", "lockstep"}});
}

template <class T>
void Put(mcap::McapWriter& w, std::uint16_t channel, std::uint32_t seq, const T& sample) {
  const Bytes data = wmr::recorder::SerializeCdr(sample);
  const std::uint64_t t = kStart + seq * kPeriod;
  w.Write({.channel_id = channel, .sequence = seq, .log_time = t, .publish_time = t, .data = data});
}

// Cycle k of robot 1: a sensor sample, its command, the plant's truth, the controller's state.
void WriteCycle(mcap::McapWriter& w, const Ids& ids, std::uint32_t k) {
  msg::SensorSample s;
  s.robot_id(1);
  s.seq(k);
  s.t_s(0.01 * k);
  s.e1_m(0.001 * k);
  s.e2_m(-0.002);
  s.e3_rad(0.01);
  s.pot_linear_raw(512);
  s.pot_angle_raw(500 + k);
  s.l_m(0.2);
  Put(w, ids.sensor, k, s);
  msg::Command c;
  c.robot_id(1);
  c.seq(k);
  c.mode(k % 2 == 0 ? msg::TORQUE : msg::WHEEL_SPEED);
  c.tau_rw_nm(0.1);
  c.tau_lw_nm(-0.1);
  c.ldot_m_s(0.001);
  Put(w, ids.command, k, c);
  msg::GroundTruth g;
  g.robot_id(1);
  g.seq(k);
  g.t_s(0.01 * k);
  g.x_m(0.28 + 0.0001 * k);
  g.y_m(0.4);
  g.l_m(0.2);
  g.e1_m(0.001);
  g.v_weld_m_s(0.0075);
  g.command_seq(k == 0 ? 0 : k - 1);
  Put(w, ids.truth, k, g);
  msg::ControllerState cs;
  cs.robot_id(1);
  cs.seq(k);
  cs.t_s(0.01 * k);
  cs.s1(0.5 - 0.1 * k);
  cs.s2(-0.25);
  cs.saturated(k % 4);
  Put(w, ids.state, k, cs);
}

// Four cycles in two chunks and one health sample; `crash`: the bytes on disk after the second
// chunk's flush, before Close (a recorder killed there).
Bytes Recording(mcap::Compression compression, bool crash) {
  mcap::MemorySink sink;
  Bytes crashed;
  {
    mcap::WriterOptions options;
    options.compression = compression;
    mcap::McapWriter w(sink, options);
    const Ids ids{AddTopic<msg::SensorSample>(w, msg::kSensorTopic),
                  AddTopic<msg::Command>(w, msg::kCommandTopic),
                  AddTopic<msg::GroundTruth>(w, msg::kGroundTruthTopic),
                  AddTopic<msg::ControllerState>(w, msg::kControllerStateTopic),
                  AddTopic<msg::Health>(w, msg::kHealthTopic)};
    w.WriteMetadata("wmr.recorder.session", {{"session", "fuzz-seed"}, {"file_index", "0"}});
    for (std::uint32_t k = 0; k < 2; ++k) WriteCycle(w, ids, k);
    w.CloseChunk();
    for (std::uint32_t k = 2; k < 4; ++k) WriteCycle(w, ids, k);
    msg::Health h;
    h.robot_id(1);
    h.process("plant_server");
    h.state(msg::RUNNING);
    h.cycles(4);
    h.message("a \"quoted\", message");
    Put(w, ids.health, 3, h);
    w.CloseChunk();
    crashed = sink.bytes();
    w.Close();
  }
  return crash ? crashed : sink.bytes();
}

std::uint64_t Le64(const Bytes& b, std::size_t at) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < 8; ++i) v |= std::to_integer<std::uint64_t>(b[at + i]) << (8 * i);
  return v;
}

void PutLe(Bytes& b, std::size_t at, std::uint64_t v, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) b[at + i] = static_cast<std::byte>((v >> (8 * i)) & 0xFF);
}

// File offsets of the top-level records with `opcode` (between the magics).
std::vector<std::size_t> RecordsOf(const Bytes& b, std::uint8_t opcode) {
  std::vector<std::size_t> out;
  std::size_t pos = 8;
  while (pos + 9 <= b.size() - 8) {
    if (std::to_integer<std::uint8_t>(b[pos]) == opcode) out.push_back(pos);
    pos += 9 + Le64(b, pos + 1);
  }
  return out;
}

// Every CRC of the file set to 0: chunks (uncompressed_crc after three u64), Data End, Footer.
Bytes WithoutCrcs(Bytes b) {
  for (const std::size_t at : RecordsOf(b, 0x06)) PutLe(b, at + 9 + 24, 0, 4);
  for (const std::size_t at : RecordsOf(b, 0x0F)) PutLe(b, at + 9, 0, 4);
  for (const std::size_t at : RecordsOf(b, 0x02)) PutLe(b, at + 9 + 16, 0, 4);
  return b;
}

void Save(const fs::path& file, const Bytes& b) {
  fs::create_directories(file.parent_path());
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
  if (!out) throw std::runtime_error("cannot write " + file.string());
  std::printf("%8zu bytes  %s\n", b.size(), file.string().c_str());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR\n", argv[0]);
    return 2;
  }
  const fs::path out(argv[1]);
  const Bytes none = Recording(mcap::Compression::kNone, false);
  const Bytes no_crc = WithoutCrcs(none);
  Save(out / "valid/none-closed.mcap", none);
  Save(out / "valid/zstd-closed.mcap", Recording(mcap::Compression::kZstd, false));
  Save(out / "valid/lz4-closed.mcap", Recording(mcap::Compression::kLz4, false));
  Save(out / "valid/none-closed-no-crc.mcap", no_crc);
  Save(out / "valid/zstd-killed.mcap", Recording(mcap::Compression::kZstd, true));

  const std::vector<std::size_t> chunks = RecordsOf(none, 0x06);
  const std::size_t first_chunk = chunks.at(0);
  Save(out / "damaged/cut-in-header.mcap", Bytes(none.begin(), none.begin() + 12));
  Save(out / "damaged/cut-in-chunk.mcap", Bytes(none.begin(), none.begin() + first_chunk + 40));
  Save(out / "damaged/cut-before-footer.mcap", Bytes(none.begin(), none.end() - 30));
  Bytes flipped = none;
  flipped[first_chunk + 9 + 60] ^= std::byte{0x20};
  Save(out / "damaged/flipped-in-chunk.mcap", flipped);
  Bytes huge_length = no_crc;
  PutLe(huge_length, first_chunk + 1, std::uint64_t{1} << 63, 8);
  Save(out / "damaged/record-length-2e63.mcap", huge_length);
  Bytes huge_chunk = no_crc;
  PutLe(huge_chunk, first_chunk + 9 + 16, std::uint64_t{1} << 40, 8);
  Save(out / "damaged/chunk-claims-2e40-bytes.mcap", huge_chunk);
  Save(out / "damaged/not-mcap.mcap", Bytes(16, std::byte{'x'}));
  return 0;
}
