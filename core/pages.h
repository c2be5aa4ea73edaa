// Giving memory back to the system before its vector goes: a year of epochs is copied from one layout into another
// (the reader's columns into epochs, on-collar epochs into calibrated ones), and without this both copies, each
// about 1 GB, would be resident together until the copy ends.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <thread>
#include <vector>

namespace reckon {

/// Tells the kernel that the whole memory pages inside [p, p + bytes) will not be read again: they stop counting
/// in the resident set at once, and read back as zeros if touched. Only for memory whose values are consumed (the
/// vector is freed or overwritten afterwards). A no-op where the system has no such advice.
void ReleasePages(const void* p, std::size_t bytes);

/// Gives an array's pages back behind a forward walk over the elements [begin, end) of it (ReleasePages), a slab at
/// a time: for elements the walker owns and will not read again (a year's epochs, 481 MiB, walked once by DR or the
/// smoother's recovery while the track that replaces them is made). Releases nothing where `enabled` is false, so
/// that one walk serves the elements kept and the elements given up alike.
template <typename T>
class ReleaseBehind {
 public:
  /// About 2 MB of 32-byte epochs: few enough calls that their cost is nothing beside the walk, small enough that
  /// the memory not yet given back is nothing beside the array.
  static constexpr std::size_t kDefaultSlab = std::size_t{1} << 16;

  ReleaseBehind(const T* data, std::size_t begin, std::size_t end, bool enabled, std::size_t slab = kDefaultSlab)
      : data_(data), released_(begin), end_(end), slab_(slab), enabled_(enabled && data != nullptr) {}

  /// The walker will read no element before i again: those of [begin, min(i, end)) are given back once a slab of
  /// them has gathered. Cheap enough to call for every element.
  void Passed(std::size_t i) {
    const std::size_t to = i < end_ ? i : end_;
    if (!enabled_ || to < released_ + slab_) return;
    ReleasePages(data_ + released_, (to - released_) * sizeof(T));
    released_ = to;
  }

 private:
  const T* data_;
  std::size_t released_;  // Elements before this one have been given back (or lie before begin).
  std::size_t end_;
  std::size_t slab_;
  bool enabled_;
};

/// Asks the kernel to back the whole 2 MB pages inside [p, p + bytes) with huge pages where it can (Linux
/// transparent huge pages in "madvise" mode); a no-op elsewhere. For a large vector just reserved, before it is
/// filled: a fresh 0.5 GB track otherwise costs 120,000 page faults of 4 KB on the filling thread, which on a
/// virtual machine take longer than computing the points (docs/performance.md, "Huge pages for the tracks and the
/// on-collar epochs").
void AdviseHugePages(const void* p, std::size_t bytes);

/// A fresh vector reserved at its whole size at once (a vector that grew past a reserve would hold the old and the
/// new copy together) and advised into huge pages (AdviseHugePages) before anything is written to it.
template <typename T>
void ReserveInHugePages(std::vector<T>* v, std::size_t n) {
  v->reserve(n);
  AdviseHugePages(v->data(), n * sizeof(T));
}

/// Gives the heap's free pages back to the system (glibc's malloc_trim; a no-op elsewhere). A stage that made
/// millions of small allocations and freed them (the smoother's Ceres problem: about 4 KB per fix, 400 MB for a
/// year of 12 fixes/h) leaves them in malloc's free lists, resident, where the next stage's large vectors cannot
/// reuse them; without this they count in the peak a second time when the next stage allocates.
void ReturnFreedHeap();

/// Faults in the pages of a large block on a second thread, a little ahead of one thread that fills the block in
/// order. The kernel zeroes every fresh page on first touch; on this project's virtual machine that costs about
/// 1.3 s per GB on the thread that touches it (docs/performance.md, "Pages faulted in ahead of the filling"), and
/// where the filling is serial (the on-collar epochs as the read's pieces are joined, DCDR's track) the second
/// core is otherwise idle. Only the kernel's page tables change (madvise MADV_POPULATE_WRITE): no byte of the
/// block is written, so what the filler writes, and the output, are the same with it or without it.
class PagesAhead {
 public:
  /// How far ahead of the filling the pages are faulted in.
  static constexpr std::size_t kDefaultLookaheadBytes = std::size_t{32} << 20;

  /// For the block [block, block + bytes). Starts no thread where `enabled` is false (a run held to one thread),
  /// the block is smaller than the lookahead, or the system cannot fault pages in ahead.
  PagesAhead(const void* block, std::size_t bytes, bool enabled,
             std::size_t lookahead_bytes = kDefaultLookaheadBytes);
  ~PagesAhead();  // Stops and joins the thread.
  PagesAhead(const PagesAhead&) = delete;
  PagesAhead& operator=(const PagesAhead&) = delete;

  /// The filler has written up to `fill_point` (one past its last byte): pages up to fill_point + the lookahead
  /// are faulted in (the target moves in steps of 2 MB; the first lookahead is faulted in from the start). A point
  /// outside the block (the vector was reallocated) is ignored. Cheap enough to call for every element; only the
  /// filling thread may call it.
  void FilledTo(const void* fill_point);

  /// Bytes of the block faulted in so far by the thread (for tests).
  std::size_t faulted_bytes() const;

 private:
  void Run();

  static constexpr std::size_t kStepBytes = std::size_t{2} << 20;  // A huge page.
  const char* block_;
  std::size_t bytes_;
  std::size_t lookahead_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::size_t target_ = 0;  // Bytes from block_ the thread is to reach.
  std::size_t done_ = 0;    // Bytes from block_ it has reached.
  bool stop_ = false;
  std::size_t requested_ = 0;  // The last target the filler set (the filler's own; not shared).
  std::thread thread_;
};

}  // namespace reckon
