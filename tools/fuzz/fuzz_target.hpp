#pragma once
// The contract every fuzz target of wmr-hil checks (tools/fuzz/README.md): for any bytes, the
// entry point returns, or throws the library's own error type for input it rejects. Anything
// else (another exception, a crash, a sanitizer report, a hang, a leak, a broken FUZZ_CHECK)
// is a bug in the library.
//
//   WMR_FUZZ_TARGET(wmr::config::ConfigError) {   // `bytes`: std::span<const std::uint8_t>
//     wmr::scenario::LoadScenarioFromString(AsText(bytes), ...);
//   }
//
// defines LLVMFuzzerTestOneInput (what libFuzzer calls) and wmr::fuzz::RunOne (what the corpus
// replay test, tools/fuzz/replay_test.cpp, calls), both over the same body.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <string>
#include <string_view>

namespace wmr::fuzz {

// What one input did: accepted (the body returned), or rejected with the library's message.
struct Outcome {
  bool accepted{false};
  std::string rejection;  // what() of the library's error; empty when accepted
  bool operator==(const Outcome&) const = default;
};

// Runs the target's body on `bytes`. Only the library's own error type is caught.
Outcome RunOne(std::span<const std::uint8_t> bytes);

// The rejection type of a library that never throws on bad input (a decoder that counts).
struct NeverThrows {
  const char* what() const noexcept { return ""; }
};

inline std::string_view AsText(std::span<const std::uint8_t> bytes) {
  return {reinterpret_cast<const char*>(bytes.data()), bytes.size()};
}

}  // namespace wmr::fuzz

// A property of the library that must hold for every input (not only "no crash"): aborts, so
// libFuzzer saves the input and the replay test fails.
#define FUZZ_CHECK(cond)                                                            \
  do {                                                                              \
    if (!(cond)) {                                                                  \
      std::fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond); \
      std::abort();                                                                 \
    }                                                                               \
  } while (0)

#define WMR_FUZZ_TARGET(Rejection)                                                    \
  static void WmrFuzzBody(std::span<const std::uint8_t> bytes);                       \
  wmr::fuzz::Outcome wmr::fuzz::RunOne(std::span<const std::uint8_t> bytes) {         \
    try {                                                                             \
      WmrFuzzBody(bytes);                                                             \
    } catch (const Rejection& e) {                                                    \
      return {false, e.what()};                                                       \
    }                                                                                 \
    return {true, {}};                                                                \
  }                                                                                   \
  extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) { \
    wmr::fuzz::RunOne({data, size});                                                  \
    return 0;                                                                         \
  }                                                                                   \
  static void WmrFuzzBody(std::span<const std::uint8_t> bytes)
