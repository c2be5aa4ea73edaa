// ReleasePages (core/pages.h): madvise(MADV_DONTNEED) on the pages wholly inside the range; AdviseHugePages:
// madvise(MADV_HUGEPAGE) on the 2 MB pages wholly inside it; ReturnFreedHeap: malloc_trim.
#include "core/pages.h"

#include <cstdint>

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

void ReturnFreedHeap() {
#if defined(__GLIBC__)
  ::malloc_trim(0);  // Returns 1 if memory was released; either way there is nothing to do.
#endif
}

}  // namespace reckon
