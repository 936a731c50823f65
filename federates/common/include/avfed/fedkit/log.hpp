// avfed's messages on stderr, with levels: one line each, "WHO: [warning: |error: ]MESSAGE", where
// WHO names the process's role ("avfed master", "avfed federate 'helicopter'", "avfed-recorder").
// The threshold is the process's: `avfed -q` shows errors only, `avfed --log-level debug` (or
// `run -v`) everything; `avfed run` hands its own to every federate process (--log-level).
#pragma once
#include <string>

namespace avfed::log {

enum class Level { kDebug, kInfo, kWarning, kError };

void SetLevel(Level level);
Level GetLevel();
bool Enabled(Level level);
// "debug", "info", "warning", "error"; anything else throws naming the accepted values.
Level ParseLevel(const std::string& name);
std::string LevelName(Level level);

void Write(Level level, const std::string& who, const std::string& message);
inline void Debug(const std::string& who, const std::string& message) { Write(Level::kDebug, who, message); }
inline void Info(const std::string& who, const std::string& message) { Write(Level::kInfo, who, message); }
inline void Warning(const std::string& who, const std::string& message) { Write(Level::kWarning, who, message); }
inline void Error(const std::string& who, const std::string& message) { Write(Level::kError, who, message); }

}  // namespace avfed::log
