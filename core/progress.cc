#include "core/progress.h"

#include <unistd.h>

#include <cstdio>

namespace reckon {

bool Progress::Enabled() { return isatty(fileno(stderr)) != 0; }

Progress::Progress(std::string label, std::size_t total)
    : label_(std::move(label)), total_(total), enabled_(total > 0 && Enabled()) {
  // Shown at once, so that work whose first unit is long (reading a deployment of months) is visible from the start.
  if (!enabled_) return;
  std::fprintf(stderr, "\r\033[K%s 0/%zu", label_.c_str(), total_);
  std::fflush(stderr);
}

Progress::~Progress() { Finish(); }

void Progress::Advance(const std::string& what) {
  const std::size_t done = ++done_;
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  std::fprintf(stderr, "\r\033[K%s %zu/%zu %s", label_.c_str(), done, total_, what.c_str());
  std::fflush(stderr);
}

void Progress::Finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!enabled_ || finished_) return;
  finished_ = true;
  std::fprintf(stderr, "\r\033[K");
  std::fflush(stderr);
}

}  // namespace reckon
