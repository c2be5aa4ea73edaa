// A pool of worker threads over an index range, with results that do not depend on the thread count: each index
// is one unit of work whose outputs go to its own slot, and a failure is reported as if the work had run in order.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

#include "core/progress.h"

namespace reckon {

/// The worker threads a `--threads N` option asks for: N, or every core when N is 0 (at least one).
inline unsigned WorkerThreads(unsigned requested) {
  return requested > 0 ? requested : std::max(1u, std::thread::hardware_concurrency());
}

/// Runs fn(i) for i in [0, n) on `threads` workers (the calling thread among them; 0 is taken as 1), advancing
/// `progress` (may be null) after each index that returns. The first exception is rethrown after all stop.
template <typename Fn>
void ParallelFor(std::size_t n, unsigned threads, Progress* progress, Fn fn) {
  std::atomic<std::size_t> next{0};
  std::mutex error_mutex;
  // The failure at the lowest index, rethrown as it was (bad input stays InputError, a bug stays a bug). Indices are
  // claimed in increasing order and only those above a failure are skipped, so every index below it runs and the
  // error reported does not depend on the thread count.
  std::exception_ptr error;
  std::size_t error_index = n;
  auto worker = [&]() {
    for (std::size_t i; (i = next++) < n;) {
      {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (error_index < i) return;
      }
      try {
        fn(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (i < error_index) {
          error = std::current_exception();
          error_index = i;
        }
        continue;
      }
      if (progress) progress->Advance();
    }
  };
  std::vector<std::thread> pool;
  const unsigned count = std::max(1u, std::min<unsigned>(threads, static_cast<unsigned>(n)));
  try {
    for (unsigned k = 1; k < count; ++k) pool.emplace_back(worker);
  } catch (const std::system_error&) {
    // No more threads to be had: the workers started, and this one, claim every index left.
  }
  worker();
  for (std::thread& th : pool) th.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace reckon
