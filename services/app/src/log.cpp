#include "wmr/app/log.hpp"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <stdexcept>

namespace wmr::app {
namespace {

std::mutex g_mutex;
std::string g_process = "wmr";
std::atomic<int> g_level{static_cast<int>(LogLevel::kInfo)};
const auto g_start = std::chrono::steady_clock::now();

const char* Name(LogLevel level) {
  switch (level) {
    case LogLevel::kDebug:
      return "DEBUG";
    case LogLevel::kInfo:
      return "INFO";
    case LogLevel::kWarn:
      return "WARN";
    case LogLevel::kError:
      return "ERROR";
  }
  return "?";
}

}  // namespace

LogLevel ParseLogLevel(std::string_view text) {
  if (text == "debug") return LogLevel::kDebug;
  if (text == "info") return LogLevel::kInfo;
  if (text == "warn") return LogLevel::kWarn;
  if (text == "error") return LogLevel::kError;
  throw std::invalid_argument("log level '" + std::string(text) +
                              "': must be one of debug, info, warn, error");
}

void InitLog(std::string process, LogLevel level) {
  std::lock_guard lock(g_mutex);
  g_process = std::move(process);
  g_level = static_cast<int>(level);
}

LogLevel CurrentLogLevel() { return static_cast<LogLevel>(g_level.load()); }

void Log(LogLevel level, const char* format, ...) {
  if (static_cast<int>(level) < g_level.load()) return;
  char message[1024];
  va_list args;
  va_start(args, format);
  std::vsnprintf(message, sizeof message, format, args);
  va_end(args);
  const double t =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - g_start).count();
  std::lock_guard lock(g_mutex);
  std::fprintf(stderr, "[%s] %s t=%.3f %s\n", g_process.c_str(), Name(level), t, message);
  std::fflush(stderr);
}

}  // namespace wmr::app
