// The corpus of a fuzz target replayed as a unit test, with the compiler of the build (gcc in
// build/, under ASan+UBSan in build-asan/): every file goes through the same entry point
// libFuzzer calls (WMR_FUZZ_TARGET, fuzz_target.hpp).
//
//   wmr_<name>_fuzz_replay [gtest flags] --corpus DIR... --accept DIR...
//
// --corpus: committed seeds and reproducers; each must return or be rejected with the
// library's own error, never crash or throw anything else. --accept: inputs the library must
// accept (the shipped scenarios, sessions, recordings made by our own writer). The files of each
// folder are read in a fixed order, subfolders not (name them too); an empty or missing folder
// fails, so a moved corpus is noticed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz_target.hpp"

namespace {

namespace fs = std::filesystem;

std::vector<fs::path> g_corpus_dirs;
std::vector<fs::path> g_accept_dirs;

std::vector<fs::path> FilesUnder(const fs::path& dir) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->is_regular_file()) files.push_back(it->path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<std::uint8_t> ReadBytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// RunOne, with any escaping exception turned into a test failure naming it.
bool Run(const fs::path& file, wmr::fuzz::Outcome& outcome) {
  const std::vector<std::uint8_t> bytes = ReadBytes(file);
  try {
    outcome = wmr::fuzz::RunOne(bytes);
    return true;
  } catch (const std::exception& e) {
    ADD_FAILURE() << file << ": threw an exception that is not the library's error: " << e.what();
  } catch (...) {
    ADD_FAILURE() << file << ": threw a non-standard exception";
  }
  return false;
}

void ReplayAll(const std::vector<fs::path>& dirs, bool must_accept) {
  std::size_t accepted = 0;
  std::size_t rejected = 0;
  for (const fs::path& dir : dirs) {
    const std::vector<fs::path> files = FilesUnder(dir);
    EXPECT_FALSE(files.empty()) << dir << ": no inputs (moved or empty corpus?)";
    for (const fs::path& file : files) {
      wmr::fuzz::Outcome first;
      wmr::fuzz::Outcome again;
      if (!Run(file, first) || !Run(file, again)) continue;
      // No state survives from one input to the next: the same bytes, the same outcome.
      EXPECT_EQ(first, again) << file << ": a second run gave another outcome";
      if (first.accepted) {
        ++accepted;
      } else {
        ++rejected;
        if (must_accept) ADD_FAILURE() << file << ": rejected: " << first.rejection;
      }
    }
  }
  if (dirs.empty()) return;
  std::printf("replayed %zu inputs%s: %zu accepted, %zu rejected with the library's error\n",
              accepted + rejected, must_accept ? " that must be accepted" : "", accepted, rejected);
}

// --corpus: return or the library's error; --accept: accepted, too. Both lists in one test, so
// a target with only one kind of folder shows no skipped test.
TEST(FuzzCorpus, EveryInputReturnsOrIsRejectedWithTheLibrarysError) {
  ReplayAll(g_corpus_dirs, false);
  ReplayAll(g_accept_dirs, true);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if ((arg == "--corpus" || arg == "--accept") && i + 1 < argc) {
      (arg == "--corpus" ? g_corpus_dirs : g_accept_dirs).emplace_back(argv[++i]);
    } else {
      std::fprintf(stderr, "usage: %s [gtest flags] --corpus DIR... --accept DIR...\n", argv[0]);
      return 2;
    }
  }
  if (g_corpus_dirs.empty() && g_accept_dirs.empty()) {
    std::fprintf(stderr, "%s: no --corpus or --accept folder given\n", argv[0]);
    return 2;
  }
  return RUN_ALL_TESTS();
}
