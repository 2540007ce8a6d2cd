#pragma once
/// Levelled logging to stderr. Results never go through the log: they go to files or stdout.
#include <string>

namespace uneven::log {

enum class Level { kDebug, kInfo, kWarn, kError, kOff };

/// Sets the global threshold (default kInfo). Thread-safe.
void set_level(Level level);
Level level();

void debug(const std::string& message);
void info(const std::string& message);
void warn(const std::string& message);
void error(const std::string& message);

}  // namespace uneven::log
