#pragma once
// A small thread-safe logger for the process shells: one line per message on stderr,
// "[process] LEVEL t=<seconds since start> message". Not for the 10 ms loop's hot path at
// debug level; warnings from the loop are throttled by their callers.

#include <cstdarg>
#include <string>
#include <string_view>

namespace wmr::app {

enum class LogLevel { kDebug = 0, kInfo = 1, kWarn = 2, kError = 3 };

/// Parses "debug", "info", "warn", "error"; throws std::invalid_argument otherwise.
LogLevel ParseLogLevel(std::string_view text);

/// Sets the process name shown on each line and the minimum level. Call once from main().
void InitLog(std::string process, LogLevel level);
LogLevel CurrentLogLevel();

void Log(LogLevel level, const char* format, ...) __attribute__((format(printf, 2, 3)));

}  // namespace wmr::app

#define WMR_LOG_DEBUG(...) ::wmr::app::Log(::wmr::app::LogLevel::kDebug, __VA_ARGS__)
#define WMR_LOG_INFO(...) ::wmr::app::Log(::wmr::app::LogLevel::kInfo, __VA_ARGS__)
#define WMR_LOG_WARN(...) ::wmr::app::Log(::wmr::app::LogLevel::kWarn, __VA_ARGS__)
#define WMR_LOG_ERROR(...) ::wmr::app::Log(::wmr::app::LogLevel::kError, __VA_ARGS__)
