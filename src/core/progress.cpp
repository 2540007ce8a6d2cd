#include "uneven/core/progress.hpp"

#include <unistd.h>

#include <cstdio>

#include "uneven/core/log.hpp"

namespace uneven {

Progress::Progress(std::string label, std::int64_t total)
    : label_(std::move(label)), total_(total > 0 ? total : 1) {
  enabled_ = log::level() <= log::Level::kInfo;
  tty_ = isatty(STDERR_FILENO) != 0;
  start_ = last_draw_ = std::chrono::steady_clock::now();
}

Progress::~Progress() { finish(); }

void Progress::set_note(const std::string& note) {
  std::lock_guard<std::mutex> lock(mutex_);
  note_ = note;
}

void Progress::advance(std::int64_t n) {
  const std::int64_t done = done_.fetch_add(n) + n;
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock() || finished_) return;
  if (tty_) {
    if (now - last_draw_ < std::chrono::milliseconds(100) && done < total_) return;
    last_draw_ = now;
    draw(done, false);
  } else {
    const int decile = static_cast<int>(10 * done / total_);
    if (decile == last_decile_ || decile >= 10) return;
    last_decile_ = decile;
    draw(done, false);
  }
}

void Progress::finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  finished_ = true;
  if (enabled_) draw(done_.load(), true);
}

void Progress::draw(std::int64_t done, bool final_line) {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double frac = static_cast<double>(done) / static_cast<double>(total_);
  const double eta = frac > 0.0 ? elapsed * (1.0 - frac) / frac : 0.0;
  char counts[160];
  std::snprintf(counts, sizeof counts, "%lld/%lld (%3.0f%%) %.1fs elapsed, ETA %.1fs",
                static_cast<long long>(done), static_cast<long long>(total_), 100.0 * frac, elapsed,
                eta);
  std::string note = note_.empty() ? "" : ", " + note_;
  if (tty_) {
    constexpr int kWidth = 28;
    const int filled = static_cast<int>(frac * kWidth);
    std::string bar(static_cast<size_t>(filled), '#');
    bar.append(static_cast<size_t>(kWidth - filled), '.');
    std::fprintf(stderr, "\r%s [%s] %s%s\033[K%s", label_.c_str(), bar.c_str(), counts,
                 note.c_str(), final_line ? "\n" : "");
  } else {
    std::fprintf(stderr, "%s: %s%s\n", label_.c_str(), counts, note.c_str());
  }
  std::fflush(stderr);
}

}  // namespace uneven
