// ParallelChunks and ChunksOf (graph/internal/odometry.h), the smoother's split of its passes over segments and
// fixes among threads: every index once, the chunks ChunksOf names, and an exception in a chunk brought back to the
// caller rather than ending the process.
#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/error.h"
#include "graph/internal/odometry.h"

namespace reckon {
namespace {

using graph_internal::ChunksOf;
using graph_internal::ParallelChunks;

TEST(ParallelChunks, CoversEveryIndexOnceInTheChunksChunksOfNames) {
  for (const std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{63}, std::size_t{64}, std::size_t{65},
                              std::size_t{1000}}) {
    for (const int threads : {1, 2, 3, 8}) {
      SCOPED_TRACE(::testing::Message() << n << " items, " << threads << " threads");
      const graph_internal::Chunking chunks = ChunksOf(n, threads);
      std::vector<int> seen(n, 0);
      std::vector<int> chunk_of(n, -1);
      ParallelChunks(n, threads, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
          ++seen[i];
          chunk_of[i] = chunks.size == 0 ? 0 : static_cast<int>(begin / chunks.size);
        }
      });
      for (std::size_t i = 0; i < n; ++i) {
        ASSERT_EQ(seen[i], 1) << "index " << i;
        ASSERT_EQ(static_cast<std::size_t>(chunk_of[i]), i / chunks.size) << "index " << i;
      }
    }
  }
}

TEST(ParallelChunks, TheLowestChunksExceptionComesBackAfterEveryChunkHasRun) {
  // Three chunks of 1000 items on 3 threads: [0, 334), [334, 668), [668, 1000). The second and third throw, the
  // third at once, the second after its last item; the caller gets the second's, of its own type, with every item
  // before the throws done.
  ASSERT_EQ(ChunksOf(1000, 3).count, 3u);
  for (int repeat = 0; repeat < 20; ++repeat) {
    std::atomic<std::size_t> done{0};
    try {
      ParallelChunks(1000, 3, [&](std::size_t begin, std::size_t end) {
        if (begin >= 668) throw std::runtime_error("third chunk");
        for (std::size_t i = begin; i < end; ++i) ++done;
        if (begin >= 334) throw InputError("second chunk, from " + std::to_string(begin));
      });
      FAIL() << "expected InputError";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), "second chunk, from 334");
    }
    EXPECT_EQ(done.load(), 668u);
  }
}

}  // namespace
}  // namespace reckon
