// ReleasePages (core/pages.h): madvise(MADV_DONTNEED) on the pages wholly inside the range; AdviseHugePages:
// madvise(MADV_HUGEPAGE) on the 2 MB pages wholly inside it; ReturnFreedHeap: malloc_trim.
#include "core/pages.h"

#include <algorithm>
#include <cstdint>
#include <system_error>

#if defined(__GLIBC__)
#include <malloc.h>
#endif
#if defined(__linux__)
#include <sys/mman.h>
#include <unistd.h>
#endif

namespace reckon {

namespace {

#if defined(__linux__)
// madvise on the whole pages of `page` bytes (a power of two) inside [p, p + bytes): inward, so that a page shared
// with a neighbouring allocation (or malloc's own bookkeeping) is left alone. Advice only: errors are harmless.
void AdviseInside(const void* p, std::size_t bytes, std::uintptr_t page, int advice) {
  const std::uintptr_t begin = (reinterpret_cast<std::uintptr_t>(p) + page - 1) & ~(page - 1);
  const std::uintptr_t end = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~(page - 1);
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, advice);
}
#endif

}  // namespace

void ReleasePages(const void* p, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_DONTNEED)
  static const std::uintptr_t page = static_cast<std::uintptr_t>(::sysconf(_SC_PAGESIZE));
  AdviseInside(p, bytes, page, MADV_DONTNEED);
#else
  (void)p;
  (void)bytes;
#endif
}

void AdviseHugePages(const void* p, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  AdviseInside(p, bytes, std::uintptr_t{1} << 21, MADV_HUGEPAGE);  // The 2 MB pages of x86-64 and arm64 (4 KB base).
#else
  (void)p;
  (void)bytes;
#endif
}

PagesAhead::PagesAhead(const void* block, std::size_t bytes, bool enabled, std::size_t lookahead_bytes)
    : block_(static_cast<const char*>(block)), bytes_(bytes), lookahead_(lookahead_bytes) {
#if defined(__linux__) && defined(MADV_POPULATE_WRITE)
  if (enabled && block != nullptr && bytes > lookahead_bytes) {
    requested_ = target_ = lookahead_bytes;  // The first lookahead at once, before the filler reports.
    try {
      thread_ = std::thread(&PagesAhead::Run, this);
    } catch (const std::system_error&) {
      // No thread to be had: the filler faults its own pages in, as with the option off (FilledTo sees no thread).
    }
  }
#else
  (void)enabled;
#endif
}

PagesAhead::~PagesAhead() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_one();
  if (thread_.joinable()) thread_.join();
}

void PagesAhead::FilledTo(const void* fill_point) {
  if (!thread_.joinable()) return;
  const char* p = static_cast<const char*>(fill_point);
  if (p < block_ || p > block_ + bytes_) return;
  const std::size_t target = std::min(bytes_, static_cast<std::size_t>(p - block_) + lookahead_);
  // The filler's own record of what it asked for: a call per element costs a comparison, and the lock is taken
  // only when the target has moved by a whole step.
  if (target < requested_ + kStepBytes && target < bytes_) return;
  if (target <= requested_) return;
  requested_ = target;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    target_ = target;
  }
  wake_.notify_one();
}

std::size_t PagesAhead::faulted_bytes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return done_;
}

void PagesAhead::Run() {
#if defined(__linux__) && defined(MADV_POPULATE_WRITE)
  // A step at a time, so that a stop or a new target is seen soon; pages split between steps are left to the
  // filler (AdviseInside works inward).
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    wake_.wait(lock, [this] { return stop_ || target_ > done_; });
    if (stop_) return;
    const std::size_t from = done_, to = std::min(target_, done_ + kStepBytes);
    lock.unlock();
    static const std::uintptr_t page = static_cast<std::uintptr_t>(::sysconf(_SC_PAGESIZE));
    AdviseInside(block_ + from, to - from, page, MADV_POPULATE_WRITE);
    lock.lock();
    done_ = to;
  }
#endif
}

void ReturnFreedHeap() {
#if defined(__GLIBC__)
  ::malloc_trim(0);  // Returns 1 if memory was released; either way there is nothing to do.
#endif
}

}  // namespace reckon
