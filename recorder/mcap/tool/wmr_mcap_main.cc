// wmr-mcap: check, repair and describe an MCAP recording (recorder/mcap/README.md, "wmr-mcap").
//
//   wmr-mcap doctor FILE [--strict] [--max-findings N]
//   wmr-mcap recover FILE OUT [--compression zstd|lz4|none]
//   wmr-mcap info FILE [--json]
//
// A thin shell over wmr::mcap's Diagnose, Recover and Inspect: it loads the file, prints the
// report and maps it to the shared exit codes (services/app/include/wmr/app/exit_code.hpp).

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <system_error>

#include "wmr/app/exit_code.hpp"
#include "wmr/mcap/doctor.h"
#include "wmr/mcap/file_io.h"
#include "wmr/mcap/info.h"
#include "wmr/mcap/reader.h"
#include "wmr/mcap/recover.h"

namespace {

namespace fs = std::filesystem;
using wmr::app::ExitCode;
using wmr::app::ToInt;

unsigned long long U(std::uint64_t v) { return static_cast<unsigned long long>(v); }

// Nanoseconds since the epoch as seconds with all nine decimals.
std::string Seconds(std::uint64_t ns) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%llu.%09llu", U(ns / 1'000'000'000ULL), U(ns % 1'000'000'000ULL));
  return buf;
}

std::optional<std::vector<std::byte>> Load(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    std::fprintf(stderr, "wmr-mcap: %s: %s\n", path.c_str(),
                 fs::exists(path, ec) ? "not a regular file" : "no such file");
    return std::nullopt;
  }
  try {
    return wmr::mcap::LoadFile(path);
  } catch (const std::system_error& e) {
    std::fprintf(stderr, "wmr-mcap: %s\n", e.what());
    return std::nullopt;
  }
}

int Doctor(const std::string& file, bool strict, std::size_t max_findings) {
  const auto bytes = Load(file);
  if (!bytes) return ToInt(ExitCode::kBadInput);
  wmr::mcap::DoctorOptions options;
  options.max_findings = max_findings;
  const wmr::mcap::DoctorReport r = wmr::mcap::Diagnose(*bytes, options);
  for (const wmr::mcap::Finding& f : r.findings) {
    std::printf("%s at byte %llu (%s): %s\n",
                f.severity == wmr::mcap::Severity::kError ? "error  " : "warning", U(f.offset),
                f.record.c_str(), f.problem.c_str());
  }
  if (r.findings_dropped > 0) {
    std::printf("... and %llu more findings (--max-findings)\n", U(r.findings_dropped));
  }
  const std::size_t errors = r.errors() + r.findings_dropped;
  const std::size_t warnings = r.warnings();
  std::printf("%s: %llu bytes, %s, %llu records, %llu chunks, %llu messages: ", file.c_str(),
              U(r.file_bytes), r.complete ? "closed" : "not closed", U(r.records), U(r.chunks),
              U(r.messages));
  if (r.clean()) {
    std::printf("clean (every CRC, index, count and time range checked)\n");
    return ToInt(ExitCode::kOk);
  }
  std::printf("%zu error(s), %zu warning(s)\n", errors, warnings);
  if (errors > 0) {
    std::fprintf(stderr, "wmr-mcap doctor: %s has %zu problem(s)%s\n", file.c_str(), errors,
                 r.complete ? "" : "; wmr-mcap recover FILE OUT rebuilds what can be read");
    return ToInt(ExitCode::kError);
  }
  return strict ? ToInt(ExitCode::kError) : ToInt(ExitCode::kOk);
}

bool SameFile(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  if (fs::exists(b, ec) && fs::equivalent(a, b, ec)) return true;
  return fs::weakly_canonical(a, ec) == fs::weakly_canonical(b, ec);
}

int Recover(const std::string& file, const std::string& out, const std::string& compression) {
  std::optional<wmr::mcap::Compression> chosen;
  if (compression == "zstd") {
    chosen = wmr::mcap::Compression::kZstd;
  } else if (compression == "lz4") {
    chosen = wmr::mcap::Compression::kLz4;
  } else if (compression == "none") {
    chosen = wmr::mcap::Compression::kNone;
  } else if (!compression.empty()) {
    std::fprintf(stderr, "wmr-mcap recover: --compression must be zstd, lz4 or none, got '%s'\n",
                 compression.c_str());
    return ToInt(ExitCode::kBadInput);
  }
  if (SameFile(file, out)) {
    std::fprintf(stderr,
                 "wmr-mcap recover: OUT (%s) is the input file itself: refusing to overwrite it\n",
                 out.c_str());
    return ToInt(ExitCode::kBadInput);
  }
  const auto bytes = Load(file);
  if (!bytes) return ToInt(ExitCode::kBadInput);

  // Written beside OUT and renamed at the end, so that a failure leaves no half file named OUT.
  const fs::path temporary = fs::path(out).string() + ".wmr-mcap-partial";
  wmr::mcap::RecoveryReport r;
  try {
    wmr::mcap::FileSink sink(temporary);
    wmr::mcap::RecoverOptions options;
    options.compression = chosen;
    r = wmr::mcap::Recover(*bytes, sink, options);
    sink.Flush();
  } catch (const wmr::mcap::McapError& e) {
    std::error_code ec;
    fs::remove(temporary, ec);
    std::fprintf(stderr, "wmr-mcap recover: %s: %s\n", file.c_str(), e.what());
    return ToInt(ExitCode::kBadInput);
  } catch (const std::exception& e) {
    std::error_code ec;
    fs::remove(temporary, ec);
    std::fprintf(stderr, "wmr-mcap recover: writing %s: %s\n", out.c_str(), e.what());
    return ToInt(ExitCode::kError);
  }
  std::error_code ec;
  fs::rename(temporary, out, ec);
  if (ec) {
    std::fprintf(stderr, "wmr-mcap recover: renaming %s to %s: %s\n", temporary.c_str(),
                 out.c_str(), ec.message().c_str());
    return ToInt(ExitCode::kError);
  }
  std::printf("kept: %llu messages", U(r.messages_kept));
  const char* sep = " (";
  for (const auto& [topic, n] : r.messages_per_topic) {
    std::printf("%s%s %llu", sep, topic.c_str(), U(n));
    sep = ", ";
  }
  std::printf(
      "%s; chunks: %llu whole, %llu cut (prefix kept), %llu lost; %llu schemas, "
      "%llu channels, %llu metadata%s\n",
      r.messages_per_topic.empty() ? "" : ")", U(r.chunks_whole), U(r.chunks_partial),
      U(r.chunks_lost), U(r.schemas), U(r.channels), U(r.metadata),
      r.ids_renumbered ? "; schema/channel ids renumbered 1..n" : "");
  if (r.losses.empty()) {
    std::printf("lost: nothing%s\n", r.input_complete ? " (the input was complete and sound)" : "");
  } else {
    std::printf("lost:\n");
    for (const auto& loss : r.losses) {
      std::printf("  %s at byte %llu: %s\n", loss.record.c_str(), U(loss.offset),
                  loss.what.c_str());
    }
  }
  for (const auto& note : r.notes) {
    std::printf("repaired: %s at byte %llu: %s\n", note.record.c_str(), U(note.offset),
                note.what.c_str());
  }
  std::printf("wrote %s: %llu bytes (input %llu bytes), a complete MCAP file\n", out.c_str(),
              U(r.output_bytes), U(r.input_bytes));
  return ToInt(ExitCode::kOk);
}

int Info(const std::string& file, bool json) {
  const auto bytes = Load(file);
  if (!bytes) return ToInt(ExitCode::kBadInput);
  wmr::mcap::FileInfo info;
  try {
    info = wmr::mcap::Inspect(*bytes);
  } catch (const wmr::mcap::McapError& e) {
    std::fprintf(stderr, "wmr-mcap info: %s: %s\n", file.c_str(), e.what());
    return ToInt(ExitCode::kBadInput);
  }
  const double duration_s = static_cast<double>(info.end_time - info.start_time) * 1e-9;
  if (json) {
    nlohmann::ordered_json j;
    j["file"] = file;
    j["file_bytes"] = info.file_bytes;
    j["complete"] = info.complete;
    j["schemas"] = info.schemas;
    j["channels"] = info.topics.size();
    j["messages"] = info.messages;
    nlohmann::ordered_json per_topic = nlohmann::ordered_json::object();
    std::map<std::string, std::uint64_t> sorted;
    for (const auto& t : info.topics) sorted[t.topic] += t.messages;
    for (const auto& [topic, n] : sorted) {
      if (n > 0) per_topic[topic] = n;
    }
    j["messages_per_topic"] = per_topic;
    j["first_log_time"] = std::to_string(info.start_time);
    j["last_log_time"] = std::to_string(info.end_time);
    j["metadata_names"] = info.metadata_names;
    j["duration_s"] = duration_s;
    j["chunks"] = info.chunks;
    j["partial_chunks"] = info.partial_chunks;
    nlohmann::ordered_json compression = nlohmann::ordered_json::object();
    for (const auto& [name, c] : info.compression) {
      compression[name.empty() ? "none" : name] = {{"chunks", c.chunks},
                                                   {"compressed_bytes", c.compressed_bytes},
                                                   {"uncompressed_bytes", c.uncompressed_bytes}};
    }
    j["compression"] = compression;
    nlohmann::ordered_json topics = nlohmann::ordered_json::array();
    for (const auto& t : info.topics) {
      topics.push_back({{"channel_id", t.channel_id},
                        {"topic", t.topic},
                        {"schema", t.schema_name},
                        {"schema_encoding", t.schema_encoding},
                        {"message_encoding", t.message_encoding},
                        {"messages", t.messages},
                        {"first_log_time", std::to_string(t.first_log_time)},
                        {"last_log_time", std::to_string(t.last_log_time)},
                        {"rate_hz", t.rate_hz}});
    }
    j["topics"] = topics;
    j["problems"] = info.problems;
    std::printf("%s\n", j.dump().c_str());
    return ToInt(ExitCode::kOk);
  }
  std::printf("file:        %s, %llu bytes, %s\n", file.c_str(), U(info.file_bytes),
              info.complete ? "complete" : "INCOMPLETE (wmr-mcap doctor says why)");
  std::printf("header:      profile \"%s\", library \"%s\"\n", info.header.profile.c_str(),
              info.header.library.c_str());
  std::printf("messages:    %llu", U(info.messages));
  if (info.messages > 0) {
    std::printf(", %s .. %s s, duration %.3f s", Seconds(info.start_time).c_str(),
                Seconds(info.end_time).c_str(), duration_s);
  }
  std::printf("\nchunks:      %llu", U(info.chunks));
  if (info.partial_chunks > 0) std::printf(" (%llu cut)", U(info.partial_chunks));
  for (const auto& [name, c] : info.compression) {
    std::printf("; %s: %llu, %llu -> %llu bytes", name.empty() ? "none" : name.c_str(), U(c.chunks),
                U(c.uncompressed_bytes), U(c.compressed_bytes));
  }
  if (info.messages_outside_chunks > 0) {
    std::printf("; %llu messages outside chunks", U(info.messages_outside_chunks));
  }
  std::printf("\nschemas:     %llu, channels %zu, metadata %llu", U(info.schemas),
              info.topics.size(), U(info.metadata));
  for (std::size_t i = 0; i < info.metadata_names.size(); ++i) {
    std::printf("%s%s", i == 0 ? " (" : ", ", info.metadata_names[i].c_str());
  }
  std::printf("%s\n", info.metadata_names.empty() ? "" : ")");
  std::printf("topics:\n  %4s  %-24s %-28s %-12s %10s %22s %22s %10s\n", "id", "topic", "schema",
              "encoding", "messages", "first (s)", "last (s)", "rate (Hz)");
  for (const auto& t : info.topics) {
    const std::string encoding =
        t.message_encoding + (t.schema_encoding.empty() ? "" : "/" + t.schema_encoding);
    std::printf("  %4u  %-24s %-28s %-12s %10llu %22s %22s %10.2f\n", t.channel_id, t.topic.c_str(),
                t.schema_name.empty() ? "-" : t.schema_name.c_str(), encoding.c_str(),
                U(t.messages), t.messages ? Seconds(t.first_log_time).c_str() : "-",
                t.messages ? Seconds(t.last_log_time).c_str() : "-", t.rate_hz);
  }
  for (const auto& p : info.problems) std::printf("problem:     %s\n", p.c_str());
  return ToInt(ExitCode::kOk);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "wmr-mcap: check (doctor), repair (recover) and describe (info) an MCAP recording.\n"
      "Exit codes: 0 ok (doctor: clean), 1 doctor found a problem or writing failed, 2 bad "
      "arguments or an input that cannot be read (missing, not MCAP, recover's OUT == FILE)."};
  app.require_subcommand(1);
  std::string file;
  std::string out;
  std::string compression;
  bool strict = false;
  bool json = false;
  std::size_t max_findings = 1000;

  CLI::App* doctor = app.add_subcommand("doctor", "check every record, CRC, index and time order");
  doctor->add_option("FILE", file, "MCAP file")->required();
  doctor->add_flag("--strict", strict, "warnings fail too (exit 1)");
  doctor->add_option("--max-findings", max_findings, "print at most this many findings");

  CLI::App* recover = app.add_subcommand(
      "recover", "write a complete MCAP file from what can be read of a cut or damaged one");
  recover->add_option("FILE", file, "MCAP file to read (never written)")->required();
  recover->add_option("OUT", out, "MCAP file to write (not FILE)")->required();
  recover->add_option("--compression", compression,
                      "zstd, lz4 or none (default: as the input's first chunk)");

  CLI::App* info = app.add_subcommand("info", "topics, counts, times, chunks of a recording");
  info->add_option("FILE", file, "MCAP file")->required();
  info->add_flag("--json", json, "one JSON object (counts as tests/mcap-js/verify.mjs prints)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? ToInt(ExitCode::kOk) : ToInt(ExitCode::kBadInput);
  }
  try {
    if (doctor->parsed()) return Doctor(file, strict, max_findings);
    if (recover->parsed()) return Recover(file, out, compression);
    return Info(file, json);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wmr-mcap: %s\n", e.what());
    return ToInt(ExitCode::kError);
  }
}
