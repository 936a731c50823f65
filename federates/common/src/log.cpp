#include "avfed/fedkit/log.hpp"

#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include <memory>
#include <stdexcept>

namespace avfed::log {

namespace {

// spdlog's stderr sink: thread-safe whole lines, flushed at once (a killed process loses no
// message it has written), no colours (the lines are read by people and by scripts alike).
spdlog::logger& Logger() {
  static const std::shared_ptr<spdlog::logger> logger = [] {
    auto l = std::make_shared<spdlog::logger>("avfed", std::make_shared<spdlog::sinks::stderr_sink_mt>());
    l->set_pattern("%v");
    l->set_level(spdlog::level::info);
    l->flush_on(spdlog::level::debug);
    return l;
  }();
  return *logger;
}

spdlog::level::level_enum ToSpdlog(Level level) {
  switch (level) {
    case Level::kDebug: return spdlog::level::debug;
    case Level::kInfo: return spdlog::level::info;
    case Level::kWarning: return spdlog::level::warn;
    case Level::kError: return spdlog::level::err;
  }
  return spdlog::level::info;
}

}  // namespace

void SetLevel(Level level) { Logger().set_level(ToSpdlog(level)); }

Level GetLevel() {
  switch (Logger().level()) {
    case spdlog::level::trace:
    case spdlog::level::debug: return Level::kDebug;
    case spdlog::level::info: return Level::kInfo;
    case spdlog::level::warn: return Level::kWarning;
    default: return Level::kError;
  }
}

bool Enabled(Level level) { return Logger().should_log(ToSpdlog(level)); }

Level ParseLevel(const std::string& name) {
  if (name == "debug") return Level::kDebug;
  if (name == "info") return Level::kInfo;
  if (name == "warning") return Level::kWarning;
  if (name == "error") return Level::kError;
  throw std::invalid_argument("log level '" + name + "' is not one of debug, info, warning, error");
}

std::string LevelName(Level level) {
  switch (level) {
    case Level::kDebug: return "debug";
    case Level::kInfo: return "info";
    case Level::kWarning: return "warning";
    case Level::kError: return "error";
  }
  return "info";
}

void Write(Level level, const std::string& who, const std::string& message) {
  const char* tag = level == Level::kWarning ? "warning: " : level == Level::kError ? "error: " : "";
  Logger().log(ToSpdlog(level), "{}: {}{}", who, tag, message);
}

}  // namespace avfed::log
