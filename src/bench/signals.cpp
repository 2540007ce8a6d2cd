#include "signals.hpp"

#include <time.h>
#include <unistd.h>

#include <atomic>
#include <csignal>

namespace uneven::bench {
namespace {

std::atomic<bool> g_interrupted{false};

std::atomic<long long> g_first_sigint_ns{0};

long long monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);  // async-signal-safe
  return static_cast<long long>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

/// First SIGINT: stop taking pairs, finish the rows in flight. A second one more than a second
/// later stops at once (tools such as timeout(1) deliver one signal twice, within microseconds).
extern "C" void on_sigint(int) {
  const long long now = monotonic_ns();
  long long first = 0;
  if (g_first_sigint_ns.compare_exchange_strong(first, now)) {
    g_interrupted.store(true);
    return;
  }
  if (now - first > 1000000000LL) _exit(130);
}

}  // namespace

SigintScope::SigintScope() {
  g_interrupted.store(false);
  g_first_sigint_ns.store(0);
  previous_ = std::signal(SIGINT, on_sigint);
}

SigintScope::~SigintScope() { std::signal(SIGINT, previous_); }

bool stop_requested() { return g_interrupted.load(); }

void request_stop() { g_interrupted.store(true); }

}  // namespace uneven::bench
