#include "uneven/core/text.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "uneven/core/error.hpp"

namespace uneven {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur.push_back(c);
    }
  }
  out.push_back(cur);
  return out;
}

std::optional<double> parse_double(const std::string& s) {
  const std::string t = trim(s);
  if (t.empty()) return std::nullopt;
  // strtod honours the C locale, which the program never changes.
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (end != t.c_str() + t.size()) return std::nullopt;
  return v;
}

std::optional<long long> parse_int(const std::string& s) {
  const std::string t = trim(s);
  if (t.empty()) return std::nullopt;
  long long v = 0;
  const char* first = t.data();
  if (*first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, t.data() + t.size(), v);
  if (ec != std::errc() || ptr != t.data() + t.size()) return std::nullopt;
  return v;
}

std::string expand_env(const std::string& s, const std::string& what) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '$' && i + 1 < s.size() && s[i + 1] == '{') {
      const size_t close = s.find('}', i + 2);
      if (close == std::string::npos) throw InputError(what + ": unterminated '${' in '" + s + "'");
      const std::string body = s.substr(i + 2, close - i - 2);
      const size_t dflt = body.find(":-");
      const std::string name = body.substr(0, dflt);
      const char* value = std::getenv(name.c_str());
      if (value && *value) {
        out += value;
      } else if (dflt != std::string::npos) {
        out += body.substr(dflt + 2);
      } else {
        throw InputError(what + ": environment variable " + name + " is not set (in '" + s + "')");
      }
      i = close;
    } else {
      out.push_back(s[i]);
    }
  }
  return out;
}

std::string format_double(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

std::string yaw_hint(double yaw_rad) {
  if (!(std::abs(yaw_rad) > 2.0 * 3.14159265358979323846 + 1e-9)) return "";
  char buf[160];
  std::snprintf(buf, sizeof buf,
                "yaw %g is more than a full turn: yaws are radians (%g degrees would be %.6g)",
                yaw_rad, yaw_rad, yaw_rad * 3.14159265358979323846 / 180.0);
  return buf;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open file for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(path + ": read error");
  return ss.str();
}

std::string printf_text(const char* format, ...) {
  char buf[1024];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buf, sizeof buf, format, args);
  va_end(args);
  return buf;
}

}  // namespace uneven
