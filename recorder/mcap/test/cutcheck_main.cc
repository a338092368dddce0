// wmr-mcap-cutcheck OUT_DIR
//
// Writes, for each compression, the sample recording cut at every byte of its last chunk (and in
// its header and summary; cut_cases.h) recovered by wmr::mcap::Recover in process, as
// OUT_DIR/<compression>-cut-<offset>.mcap, and OUT_DIR/expected.json: for each file, what must be
// in it, computed from the sample as written and the cut offset (not from Recover's output).
// tests/mcap-js/verify_many.mjs then reads every file with @mcap/core in one node process.

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "cut_cases.h"
#include "wmr/mcap/byte_sink.h"
#include "wmr/mcap/file_io.h"
#include "wmr/mcap/recover.h"

namespace {

std::string Quoted(const std::string& s) { return "\"" + s + "\""; }  // our names need no escapes

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: wmr-mcap-cutcheck OUT_DIR\n");
    return 2;
  }
  using wmr::mcap::Compression;
  const std::filesystem::path dir = argv[1];
  std::filesystem::create_directories(dir);
  std::ofstream json(dir / "expected.json");
  json << "[\n";
  bool first = true;
  std::size_t files = 0;
  for (const Compression compression :
       {Compression::kNone, Compression::kZstd, Compression::kLz4}) {
    const auto set = wmr::mcap::testing::MakeCutCases(compression);
    for (const auto& c : set.cases) {
      wmr::mcap::MemorySink sink;
      wmr::mcap::Recover(std::span<const std::byte>(set.sample.bytes.data(), c.cut), sink);
      const auto file = dir / (c.name + ".mcap");
      {
        wmr::mcap::FileSink out(file);
        out.Write(sink.bytes());
      }
      // @mcap/core's indexed reader delivers in log-time order, file order among equal times.
      std::vector<wmr::mcap::Message> by_time = c.survivors;
      std::stable_sort(by_time.begin(), by_time.end(),
                       [](const auto& a, const auto& b) { return a.log_time < b.log_time; });
      std::map<std::string, std::uint64_t> per_topic;
      std::uint64_t first_time = 0, last_time = 0;
      for (std::size_t i = 0; i < c.survivors.size(); ++i) {
        const auto& m = c.survivors[i];
        ++per_topic[set.sample.topics[m.channel_id - 1]];
        first_time = i == 0 ? m.log_time : std::min(first_time, m.log_time);
        last_time = std::max(last_time, m.log_time);
      }
      json << (first ? "" : ",\n") << "{\"file\":" << Quoted(file.filename().string())
           << ",\"messages\":" << c.survivors.size() << ",\"messages_per_topic\":{";
      const char* sep = "";
      for (const auto& [topic, n] : per_topic) {
        json << sep << Quoted(topic) << ":" << n;
        sep = ",";
      }
      json << "},\"first_log_time\":" << Quoted(std::to_string(first_time))
           << ",\"last_log_time\":" << Quoted(std::to_string(last_time))
           << ",\"payload_crc\":" << wmr::mcap::testing::PayloadCrc(by_time)
           << ",\"metadata_names\":[";
      sep = "";
      for (const auto& name : c.metadata_names) {
        json << sep << Quoted(name);
        sep = ",";
      }
      json << "]}";
      first = false;
      ++files;
    }
  }
  json << "\n]\n";
  json.close();
  if (!json) {
    std::fprintf(stderr, "wmr-mcap-cutcheck: cannot write %s\n", (dir / "expected.json").c_str());
    return 1;
  }
  std::printf("wmr-mcap-cutcheck: %zu recovered files in %s\n", files, dir.c_str());
  return 0;
}
