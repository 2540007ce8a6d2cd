#pragma once
// Helpers shared by the test files: temporary folders, shared data lookup, running the CLI.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include "uneven/core/status.hpp"

namespace uneven {
/// Readable statuses in test failure messages (GoogleTest looks up this name).
inline void PrintTo(PlanStatus s, std::ostream* os) {  // NOLINT(readability-identifier-naming)
  *os << status_name(s);
}
}  // namespace uneven

namespace uneven::test {

/// Central differences of a function of a vector along coordinate i:
/// (f(x + h e_i) - f(x - h e_i)) / (2 h) for each of f's outputs. F maps
/// std::vector<double> to std::vector<double> (or to double: one output).
template <typename F>
std::vector<double> central_difference(F&& f, std::vector<double> x, std::size_t i,
                                       double h = 1e-6) {
  auto values = [&f](const std::vector<double>& at) {
    if constexpr (std::is_same_v<std::decay_t<decltype(f(at))>, double>)
      return std::vector<double>{f(at)};
    else
      return f(at);
  };
  x[i] += h;
  const std::vector<double> up = values(x);
  x[i] -= 2 * h;
  const std::vector<double> down = values(x);
  std::vector<double> d(up.size());
  for (std::size_t k = 0; k < d.size(); ++k) d[k] = (up[k] - down[k]) / (2 * h);
  return d;
}

/// The tolerance of every gradient check: relative to the difference, absolute below 1.
inline double fd_tolerance(double fd, double relative) {
  return relative * std::max(1.0, std::abs(fd));
}

/// A fresh folder under the system temp dir, removed at destruction.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            ("uneven-test-" + std::to_string(rd()) + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  std::string path() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

inline void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

inline std::string source_dir() { return UNEVEN_SOURCE_DIR; }

/// CONTRACT.md section 1: UNEVEN_SHARED_DIR, default <repo>/../shared.
inline std::string shared_dir() {
  const char* env = std::getenv("UNEVEN_SHARED_DIR");
  return env && *env ? env : UNEVEN_SHARED_DIR_DEFAULT;
}

/// Returns the path of a shared file, or skips the test when it is absent outside CI.
/// Under CI=true a missing shared file is a failure (CONTRACT.md section 1).
#define UNEVEN_REQUIRE_SHARED(var, relative)                                                \
  const std::string var = ::uneven::test::shared_dir() + "/" + (relative);                  \
  if (!std::filesystem::exists(var)) {                                                      \
    const char* ci = std::getenv("CI");                                                     \
    if (ci && std::string(ci) == "true") FAIL() << "shared file missing under CI: " << var; \
    GTEST_SKIP() << "shared file not found: " << var;                                       \
  }

struct RunResult {
  int status = -1;
  std::string out, err;
};

/// Runs the uneven binary with `args` (a shell-quoted string), capturing stdout and stderr.
inline RunResult run_uneven(const std::string& args) {
  TempDir tmp;
  const std::string out = tmp.file("out"), err = tmp.file("err");
  const std::string cmd =
      std::string("'") + UNEVEN_BINARY + "' " + args + " >'" + out + "' 2>'" + err + "' </dev/null";
  const int rc = std::system(cmd.c_str());
  RunResult r;
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : 128 + WTERMSIG(rc);
  r.out = read_text(out);
  r.err = read_text(err);
  return r;
}

}  // namespace uneven::test
