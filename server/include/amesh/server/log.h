// File: amesh/server/log.h
//
// Structured logs of the server through spdlog: one line per event, `text` (human) or `json`
// (one JSON object per line, for log collectors). Every Adapt / GetCapabilities call logs one
// "request" event with its request id, peer, sizes, duration and outcome.
//
//   auto log = make_logger(LogFormat::kJson, spdlog::level::info);
//   log_event(*log, LogFormat::kJson, spdlog::level::info, "listening",
//             {{"address", "0.0.0.0:50051"}, {"workers", 8}});
//   // {"ts":"2024-05-01T10:00:00.123Z","level":"info","event":"listening","address":...}
#pragma once

#include <cstdint>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <spdlog/spdlog.h>

namespace amesh::server {

enum class LogFormat { kText, kJson };
// "text" / "json"; nullopt otherwise.
std::optional<LogFormat> parse_log_format(std::string_view s);

// A stderr logger named "amesh.server" (not registered globally: no duplicate-name throw).
std::shared_ptr<spdlog::logger> make_logger(LogFormat format, spdlog::level::level_enum level);
// A logger that drops everything (the default of ServiceOptions).
std::shared_ptr<spdlog::logger> null_logger();

struct LogField {
  LogField(std::string k, std::string v) : key(std::move(k)), value(std::move(v)) {}
  LogField(std::string k, const char* v) : key(std::move(k)), value(std::string(v)) {}
  LogField(std::string k, std::int64_t v) : key(std::move(k)), value(v) {}
  LogField(std::string k, std::uint64_t v)
      : key(std::move(k)), value(static_cast<std::int64_t>(v)) {}
  LogField(std::string k, int v) : key(std::move(k)), value(static_cast<std::int64_t>(v)) {}
  LogField(std::string k, double v) : key(std::move(k)), value(v) {}
  LogField(std::string k, bool v) : key(std::move(k)), value(v) {}
  std::string key;
  std::variant<std::string, std::int64_t, double, bool> value;
};

// The formatted line (without the logger's own prefix), exposed for tests.
std::string format_event(LogFormat format, spdlog::level::level_enum level, std::string_view event,
                         const std::vector<LogField>& fields);
void log_event(spdlog::logger& logger, LogFormat format, spdlog::level::level_enum level,
               std::string_view event, const std::vector<LogField>& fields);

}  // namespace amesh::server
