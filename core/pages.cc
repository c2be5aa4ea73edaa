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

void ReleasePages(const void* p, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_DONTNEED)
  static const std::uintptr_t page = static_cast<std::uintptr_t>(::sysconf(_SC_PAGESIZE));
  // Inward to whole pages: a page shared with a neighbouring allocation (or malloc's own bookkeeping) is kept.
  const std::uintptr_t begin = (reinterpret_cast<std::uintptr_t>(p) + page - 1) & ~(page - 1);
  const std::uintptr_t end = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~(page - 1);
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_DONTNEED);  // Advice: errors harmless.
#else
  (void)p;
  (void)bytes;
#endif
}

void AdviseHugePages(const void* p, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t kHugePage = std::uintptr_t{1} << 21;
  const std::uintptr_t begin = (reinterpret_cast<std::uintptr_t>(p) + kHugePage - 1) & ~(kHugePage - 1);
  const std::uintptr_t end = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~(kHugePage - 1);
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);  // Advice: errors harmless.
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
