// wmr-mcap-selftest OUT.mcap [none|zstd|lz4] [closed|crashed]
//
// Writes the deterministic sample recording to OUT.mcap through FileSink and prints, as one JSON
// object on stdout, what any correct MCAP reader must find in it (the fields of
// tests/mcap-js/verify.mjs). "crashed" keeps only what a recorder killed in the middle of its
// last chunk would leave. Times are decimal strings: uint64 nanoseconds do not fit a JSON double.

#include <cstdio>
#include <exception>
#include <iostream>
#include <string>

#include "sample_recording.h"
#include "wmr/mcap/file_io.h"

namespace {

std::string Quoted(const std::string& s) { return "\"" + s + "\""; }  // our names need no escapes

int Run(int argc, char** argv) {
  if (argc < 2 || argc > 4) {
    std::cerr << "usage: wmr-mcap-selftest OUT.mcap [none|zstd|lz4] [closed|crashed]\n";
    return 2;
  }
  const std::string compression = argc > 2 ? argv[2] : "zstd";
  const std::string ending = argc > 3 ? argv[3] : "closed";
  wmr::mcap::testing::SampleSpec spec;
  if (compression == "none") {
    spec.options.compression = wmr::mcap::Compression::kNone;
  } else if (compression == "zstd") {
    spec.options.compression = wmr::mcap::Compression::kZstd;
  } else if (compression == "lz4") {
    spec.options.compression = wmr::mcap::Compression::kLz4;
  } else {
    std::cerr << "wmr-mcap-selftest: unknown compression " << compression << "\n";
    return 2;
  }
  if (ending != "closed" && ending != "crashed") {
    std::cerr << "wmr-mcap-selftest: ending must be closed or crashed, got " << ending << "\n";
    return 2;
  }
  spec.options.chunk_size_bytes = 4096;
  spec.messages = 500;
  const auto sample = wmr::mcap::testing::WriteSample(spec);

  // Flush k follows chunk k and its message indexes; the last flush is Close().
  std::vector<std::uint64_t> chunk_ends(sample.flush_offsets.begin(),
                                        sample.flush_offsets.begin() + sample.chunks);
  std::size_t size = sample.bytes.size();
  if (ending == "crashed") {
    if (sample.chunks < 2) {
      std::cerr << "wmr-mcap-selftest: sample has fewer than 2 chunks\n";
      return 1;
    }
    size = sample.flush_offsets[sample.chunks - 2] + 20;  // 20 bytes into the last chunk
  }
  const auto expected = wmr::mcap::testing::ExpectedAfterCut(sample, chunk_ends, size);

  wmr::mcap::FileSink file(argv[1]);
  file.Write(std::span<const std::byte>(sample.bytes.data(), size));
  file.Flush();

  std::string json = "{\"complete\": ";
  json += ending == "closed" ? "true" : "false";
  json += ", \"schemas\": " + std::to_string(sample.schemas);
  json += ", \"channels\": " + std::to_string(sample.channels);
  json += ", \"messages\": " + std::to_string(expected.messages);
  json += ", \"messages_per_topic\": {";
  bool first = true;
  for (const auto& [topic, n] : expected.messages_per_topic) {
    json += (first ? "" : ", ") + Quoted(topic) + ": " + std::to_string(n);
    first = false;
  }
  json += "}, \"first_log_time\": " + Quoted(std::to_string(expected.first_log_time));
  json += ", \"last_log_time\": " + Quoted(std::to_string(expected.last_log_time));
  json += ", \"metadata_names\": [";
  first = true;
  for (const auto& name : expected.metadata_names) {
    json += (first ? "" : ", ") + Quoted(name);
    first = false;
  }
  json += "]}";
  std::cout << json << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "wmr-mcap-selftest: " << e.what() << "\n";
    return 1;
  }
}
