// Giving memory back to the system before its vector goes: a year of epochs is copied from one layout into another
// (the reader's columns into epochs, on-collar epochs into calibrated ones), and without this both copies, each
// about 1 GB, would be resident together until the copy ends.
#pragma once

#include <cstddef>

namespace reckon {

/// Tells the kernel that the whole memory pages inside [p, p + bytes) will not be read again: they stop counting
/// in the resident set at once, and read back as zeros if touched. Only for memory whose values are consumed (the
/// vector is freed or overwritten afterwards). A no-op where the system has no such advice.
void ReleasePages(const void* p, std::size_t bytes);

/// Asks the kernel to back the whole 2 MB pages inside [p, p + bytes) with huge pages where it can (Linux
/// transparent huge pages in "madvise" mode); a no-op elsewhere. For a large vector just reserved, before it is
/// filled: a fresh 0.5 GB track otherwise costs 120,000 page faults of 4 KB on the filling thread, which on a
/// virtual machine take longer than computing the points (docs/performance.md, "Huge pages for the tracks and the
/// on-collar epochs").
void AdviseHugePages(const void* p, std::size_t bytes);

/// Gives the heap's free pages back to the system (glibc's malloc_trim; a no-op elsewhere). A stage that made
/// millions of small allocations and freed them (the smoother's Ceres problem: about 4 KB per fix, 400 MB for a
/// year of 12 fixes/h) leaves them in malloc's free lists, resident, where the next stage's large vectors cannot
/// reuse them; without this they count in the peak a second time when the next stage allocates.
void ReturnFreedHeap();

}  // namespace reckon
