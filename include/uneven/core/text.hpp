#pragma once
/// Small text helpers shared by the readers (CSV, command-line values).
#include <optional>
#include <string>
#include <vector>

namespace uneven {

std::string trim(const std::string& s);
std::vector<std::string> split(const std::string& s, char sep);

/// Parses the whole string as a finite or non-finite double; nullopt when it is not a number
/// (trailing characters, empty). Locale-independent.
std::optional<double> parse_double(const std::string& s);
/// Parses the whole string as a base-10 integer.
std::optional<long long> parse_int(const std::string& s);

/// Expands `${VAR}` and `${VAR:-default}` from the environment. Throws InputError on an
/// unterminated reference; `what` names the input in that message.
std::string expand_env(const std::string& s, const std::string& what);

/// Formats a double with up to 9 significant digits, shortest form ("0.05", "1e-06").
std::string format_double(double v);
/// printf into a string (summary lines of formatted numbers; at most 1023 characters).
std::string printf_text(const char* format, ...) __attribute__((format(printf, 1, 2)));

/// Empty for a yaw within a full turn; else a hint that yaws are radians ("yaw 90 is more than a
/// full turn: yaws are radians (90 degrees would be 1.5708)"), for a warning.
std::string yaw_hint(double yaw_rad);

/// Reads a whole file; throws InputError naming the path when it cannot be read.
std::string read_file(const std::string& path);

}  // namespace uneven
