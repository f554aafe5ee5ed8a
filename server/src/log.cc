// Structured text / JSON log lines through spdlog.
#include "amesh/server/log.h"

#include <chrono>
#include <ctime>

#include <fmt/format.h>
#include <spdlog/sinks/null_sink.h>
#include <spdlog/sinks/stdout_sinks.h>
#include <nlohmann/json.hpp>

namespace amesh::server {
namespace {

std::string utc_now() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  const auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm tm{};
  gmtime_r(&t, &tm);
  return fmt::format("{:04}-{:02}-{:02}T{:02}:{:02}:{:02}.{:03}Z", tm.tm_year + 1900, tm.tm_mon + 1,
                     tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, ms);
}

std::string quote_if_needed(const std::string& s) {
  const bool plain = !s.empty() && s.find_first_of(" \t\n\"=") == std::string::npos;
  if (plain) return s;
  return nlohmann::json(s).dump();  // a quoted, escaped string
}

}  // namespace

std::optional<LogFormat> parse_log_format(std::string_view s) {
  if (s == "text") return LogFormat::kText;
  if (s == "json") return LogFormat::kJson;
  return std::nullopt;
}

std::shared_ptr<spdlog::logger> make_logger(LogFormat format, spdlog::level::level_enum level) {
  auto sink = std::make_shared<spdlog::sinks::stderr_sink_mt>();
  auto logger = std::make_shared<spdlog::logger>("amesh.server", sink);
  // JSON lines carry their own timestamp and level.
  logger->set_pattern(format == LogFormat::kJson ? "%v" : "%Y-%m-%dT%H:%M:%S.%e %l %v");
  logger->set_level(level);
  logger->flush_on(spdlog::level::info);
  return logger;
}

std::shared_ptr<spdlog::logger> null_logger() {
  auto logger = std::make_shared<spdlog::logger>("amesh.null",
                                                 std::make_shared<spdlog::sinks::null_sink_mt>());
  logger->set_level(spdlog::level::off);
  return logger;
}

std::string format_event(LogFormat format, spdlog::level::level_enum level, std::string_view event,
                         const std::vector<LogField>& fields) {
  if (format == LogFormat::kJson) {
    nlohmann::ordered_json j;
    j["ts"] = utc_now();
    const auto lv = spdlog::level::to_string_view(level);
    j["level"] = std::string(lv.data(), lv.size());
    j["event"] = std::string(event);
    for (const LogField& f : fields) std::visit([&](const auto& v) { j[f.key] = v; }, f.value);
    return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  }
  std::string line(event);
  for (const LogField& f : fields) {
    line += ' ';
    line += f.key;
    line += '=';
    std::visit(
        [&](const auto& v) {
          using T = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<T, std::string>)
            line += quote_if_needed(v);
          else if constexpr (std::is_same_v<T, bool>)
            line += v ? "true" : "false";
          else if constexpr (std::is_same_v<T, double>)
            line += fmt::format("{:.6g}", v);
          else
            line += std::to_string(v);
        },
        f.value);
  }
  return line;
}

void log_event(spdlog::logger& logger, LogFormat format, spdlog::level::level_enum level,
               std::string_view event, const std::vector<LogField>& fields) {
  if (!logger.should_log(level)) return;
  logger.log(level, "{}", format_event(format, level, event, fields));
}

}  // namespace amesh::server
