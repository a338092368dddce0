// FileSink and LoadFile against the real file system (a temporary directory).

#include "wmr/mcap/file_io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <system_error>

#include "sample_recording.h"
#include "wmr/mcap/reader.h"
#include "wmr/mcap/writer.h"

namespace wmr::mcap {
namespace {

std::filesystem::path TempPath(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("wmr_mcap_" + std::to_string(::getpid()) + "_" + name);
}

TEST(FileSink, WrittenFileReadsBack) {
  const auto path = TempPath("roundtrip.mcap");
  {
    FileSink sink(path);
    WriterOptions options;
    options.chunk_size_bytes = 64 << 10;
    McapWriter writer(sink, options);
    const auto ch = writer.AddChannel("/wmr/big", "cdr", 0);
    // Payloads larger than the sink's buffer take its direct path.
    std::vector<std::byte> payload(300 << 10, std::byte{0x42});
    for (std::uint32_t i = 0; i < 4; ++i) {
      payload[0] = static_cast<std::byte>(i);
      writer.Write(MessageView{ch, i, 1000 + i, 1000 + i, payload});
    }
    writer.Close();
  }
  const auto bytes = LoadFile(path);
  const Recording r = McapReader().ReadAll(bytes);
  EXPECT_TRUE(r.report.complete) << r.report.problem;
  ASSERT_EQ(r.messages.size(), 4U);
  EXPECT_EQ(r.messages[3].data.size(), 300U << 10);
  EXPECT_EQ(r.messages[3].data[0], std::byte{3});
  std::filesystem::remove(path);
}

TEST(FileSink, FailuresAreSystemErrorsNamingThePath) {
  const auto missing = TempPath("no_such_dir") / "x.mcap";
  try {
    FileSink sink(missing);
    FAIL() << "opened " << missing;
  } catch (const std::system_error& e) {
    EXPECT_EQ(e.code(), std::errc::no_such_file_or_directory);
    EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos) << e.what();
  }
  EXPECT_THROW(LoadFile(missing), std::system_error);
}

}  // namespace
}  // namespace wmr::mcap
