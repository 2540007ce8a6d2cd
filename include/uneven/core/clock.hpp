#pragma once
/// Clocks. Timing columns measure wall time; every safety net (a time limit that turns a query
/// into a `timeout`) measures the CPU time of the thread doing the work, so that the load of the
/// machine cannot change a status (CONTRACT.md sections 9 and 12).
#include <chrono>
#include <string>

namespace uneven {

/// Wall time since `t0` [ms].
inline double elapsed_ms(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

/// The current UTC time by strftime `format`: ISO 8601 by default, "%Y%m%d-%H%M%S" for folder
/// names.
std::string utc_now(const char* format = "%Y-%m-%dT%H:%M:%SZ");

/// CPU time consumed so far by the calling thread [s].
double thread_cpu_seconds();

/// A CPU-time budget of the calling thread, started at construction. Use it from the thread
/// that constructed it.
class CpuBudget {
 public:
  explicit CpuBudget(double limit_s) : start_s_(thread_cpu_seconds()), limit_s_(limit_s) {}
  double used_s() const { return thread_cpu_seconds() - start_s_; }
  double left_s() const { return limit_s_ - used_s(); }
  bool exhausted() const { return used_s() > limit_s_; }
  double limit_s() const { return limit_s_; }

 private:
  double start_s_;
  double limit_s_;
};

}  // namespace uneven
