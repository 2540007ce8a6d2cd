#include "uneven/core/cpus.hpp"

#include <sched.h>

#include <algorithm>
#include <cstdlib>
#include <thread>

#include "uneven/core/text.hpp"

namespace uneven {

int usable_cpus() {
  if (const char* s = std::getenv("SLURM_CPUS_PER_TASK"); s && *s) {
    const auto v = parse_int(s);
    if (v && *v >= 1 && *v <= 4096) return static_cast<int>(*v);
  }
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) {
    const int n = CPU_COUNT(&set);
    if (n >= 1) return n;
  }
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

}  // namespace uneven
