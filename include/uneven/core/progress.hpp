#pragma once
/// Progress reporting for long work: a redrawn bar on a terminal, sparse plain lines otherwise.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

namespace uneven {

/// Thread-safe: `advance` may be called from worker threads. Prints to stderr, and only when the
/// log level is at least info.
class Progress {
 public:
  Progress(std::string label, std::int64_t total);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void advance(std::int64_t n = 1);
  /// Extra text shown after the counts (e.g. "3 failed").
  void set_note(const std::string& note);
  void finish();

 private:
  void draw(std::int64_t done, bool final_line);

  std::string label_;
  std::int64_t total_;
  std::atomic<std::int64_t> done_{0};
  std::mutex mutex_;
  std::string note_;
  bool enabled_ = false;
  bool tty_ = false;
  bool finished_ = false;
  int last_decile_ = -1;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace uneven
