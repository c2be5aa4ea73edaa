// Giving memory back (core/pages.h), checked on the process's own resident set (/proc/self/statm): the oracle is
// the kernel's count of resident pages, not the functions' word.
#include "core/pages.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <sys/mman.h>
#include <unistd.h>

namespace reckon {
namespace {

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define RECKON_TEST_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define RECKON_TEST_ASAN 1
#endif

// The process's resident set, bytes; -1 where /proc is not there.
long long ResidentBytes() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (f == nullptr) return -1;
  long long size = 0, resident = 0;
  const int read = std::fscanf(f, "%lld %lld", &size, &resident);
  std::fclose(f);
  return read == 2 ? resident * static_cast<long long>(::sysconf(_SC_PAGESIZE)) : -1;
}

// Much more than the noise of a test process's resident set (a few MB), much less than any machine's memory.
constexpr long long kBlockBytes = 64ll << 20;
// What must come back of it: pages shared with neighbouring allocations may stay.
constexpr double kReturnedShare = 0.9;

TEST(Pages, ReleasePagesDropsTouchedPagesFromTheResidentSet) {
  if (ResidentBytes() < 0) GTEST_SKIP() << "no /proc/self/statm here";
  std::vector<char> block(static_cast<std::size_t>(kBlockBytes));
  std::memset(block.data(), 1, block.size());  // Every page touched, so resident.
  const long long before = ResidentBytes();
  ReleasePages(block.data(), block.size());
  const long long after = ResidentBytes();
  EXPECT_GT(before - after, static_cast<long long>(kReturnedShare * kBlockBytes)) << before << " -> " << after;
  // Released pages read back as zeros (the documented contract: only for values already consumed).
  EXPECT_EQ(block[block.size() / 2], 0);
}

// The kernel's transparent huge page mode ("always", "madvise" or "never"); empty where it has none.
std::string HugePageMode() {
  std::FILE* f = std::fopen("/sys/kernel/mm/transparent_hugepage/enabled", "r");
  if (f == nullptr) return "";
  char line[128] = {0};
  const bool read = std::fgets(line, sizeof line, f) != nullptr;
  std::fclose(f);
  if (!read) return "";
  const char* open = std::strchr(line, '[');
  const char* close = open ? std::strchr(open, ']') : nullptr;
  return close ? std::string(open + 1, close) : "";
}

// The kB of huge pages backing the mapping that holds address p (/proc/self/smaps, AnonHugePages); -1 where it
// cannot be read.
long long HugePagesKbAt(const void* p) {
  std::FILE* f = std::fopen("/proc/self/smaps", "r");
  if (f == nullptr) return -1;
  const auto at = reinterpret_cast<unsigned long long>(p);
  char line[512];
  bool inside = false;
  long long kb = -1;
  while (std::fgets(line, sizeof line, f) != nullptr) {
    unsigned long long begin = 0, end = 0;
    // A mapping's first line starts "begin-end " in hex; its fields ("Size:", "AnonHugePages:", ...) cannot.
    if (std::sscanf(line, "%llx-%llx ", &begin, &end) == 2) {
      inside = begin <= at && at < end;
    } else if (inside && std::sscanf(line, "AnonHugePages: %lld kB", &kb) == 1) {
      break;
    }
  }
  std::fclose(f);
  return kb;
}

TEST(Pages, AdviseHugePagesBacksAFreshBlockWithHugePages) {
  const std::string mode = HugePageMode();
  if (mode != "madvise" && mode != "always") {
    GTEST_SKIP() << "the kernel's transparent huge pages are \"" << mode << "\" (need madvise or always)";
  }
  std::unique_ptr<char[]> block(new char[static_cast<std::size_t>(kBlockBytes)]);
  AdviseHugePages(block.get(), static_cast<std::size_t>(kBlockBytes));
  std::memset(block.get(), 1, static_cast<std::size_t>(kBlockBytes));  // First touch, after the advice.
  const long long kb = HugePagesKbAt(block.get() + kBlockBytes / 2);
  if (kb < 0) GTEST_SKIP() << "no AnonHugePages in /proc/self/smaps here";
  // At least one 2 MB page: the kernel may fall back to small pages for some of the range (fragmentation), never
  // for all of it unless the advice was not given. Without the call, in "madvise" mode, this reads 0.
  EXPECT_GE(kb, 2048) << "mode " << mode;
  EXPECT_EQ(block[static_cast<std::size_t>(kBlockBytes) - 1], 1);
}

TEST(Pages, ReturnFreedHeapGivesBackSmallBlocksThatWereFreed) {
#if defined(RECKON_TEST_ASAN) || !defined(__GLIBC__)
  GTEST_SKIP() << "glibc's own allocator only (a sanitizer replaces malloc)";
#endif
  if (ResidentBytes() < 0) GTEST_SKIP() << "no /proc/self/statm here";
  // Many small blocks, as a Ceres problem makes: below malloc's mmap threshold, so they come from its heap.
  constexpr std::size_t kSmall = 1024;
  std::vector<std::unique_ptr<char[]>> blocks(static_cast<std::size_t>(kBlockBytes) / kSmall);
  for (auto& b : blocks) {
    b.reset(new char[kSmall]);
    std::memset(b.get(), 1, kSmall);
  }
  // One block allocated last stays alive, so that the freed ones lie below it: malloc cannot simply lower the heap's
  // top, which is where freed memory stays resident.
  std::unique_ptr<char[]> last(new char[kSmall]);
  std::memset(last.get(), 1, kSmall);
  blocks.clear();
  const long long freed = ResidentBytes();
  ReturnFreedHeap();
  const long long after = ResidentBytes();
  EXPECT_GT(freed - after, static_cast<long long>(kReturnedShare * kBlockBytes)) << freed << " -> " << after;
  EXPECT_EQ(last[0], 1);  // Live memory is untouched.
}

// A fresh anonymous mapping of `bytes`: no page of it resident until touched. Unmapped when it goes.
struct FreshMapping {
  explicit FreshMapping(std::size_t n) : bytes(n) {
    void* p = ::mmap(nullptr, n, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    data = p == MAP_FAILED ? nullptr : static_cast<char*>(p);
  }
  ~FreshMapping() {
    if (data != nullptr) ::munmap(data, bytes);
  }
  char* data = nullptr;
  std::size_t bytes = 0;
};

// How many of the pages of [p, p + bytes) (page-aligned) the kernel has resident (mincore); -1 where it cannot say.
long long ResidentPages(const char* p, std::size_t bytes) {
  const std::size_t page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
  std::vector<unsigned char> in_core((bytes + page - 1) / page);
  if (::mincore(const_cast<char*>(p), bytes, in_core.data()) != 0) return -1;
  long long n = 0;
  for (unsigned char c : in_core) n += c & 1;
  return n;
}

// Waits up to 10 s for the thread to reach `bytes` (it runs beside the test, at the scheduler's pace).
bool WaitForFaulted(const PagesAhead& ahead, std::size_t bytes) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (ahead.faulted_bytes() < bytes) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

TEST(Pages, PagesAheadFaultsInTheLookaheadAndNoFurtherWithoutWritingTheBlock) {
  constexpr std::size_t kMiB = std::size_t{1} << 20;
  constexpr std::size_t kLookahead = 8 * kMiB;
  const std::size_t page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
  FreshMapping block(static_cast<std::size_t>(kBlockBytes));
  ASSERT_NE(block.data, nullptr);
#if defined(MADV_POPULATE_WRITE)
  if (::madvise(block.data + block.bytes - page, page, MADV_POPULATE_WRITE) != 0) {
    GTEST_SKIP() << "the kernel cannot fault pages in ahead (MADV_POPULATE_WRITE, Linux 5.14)";
  }
#else
  GTEST_SKIP() << "no MADV_POPULATE_WRITE on this system";
#endif
  if (ResidentPages(block.data, block.bytes) < 0) GTEST_SKIP() << "no mincore here";
  const long long probe = ResidentPages(block.data, block.bytes);  // The probe's page (and any huge page around it).
  std::memset(block.data, 7, page);  // The filler has written the first page.
  {
    PagesAhead ahead(block.data, block.bytes, true, kLookahead);
    ahead.FilledTo(block.data + page);  // Within a step of the first lookahead: it stays the target.
    ASSERT_TRUE(WaitForFaulted(ahead, kLookahead)) << ahead.faulted_bytes();
    // Every page up to the lookahead is resident; past it and a huge page more (where the kernel backs the range
    // with 2 MB pages, one touch brings its neighbours), none but the probe's.
    EXPECT_EQ(ResidentPages(block.data, kLookahead), static_cast<long long>(kLookahead / page));
    const std::size_t beyond = kLookahead + 4 * kMiB;
    EXPECT_LE(ResidentPages(block.data + beyond, block.bytes - beyond), probe);
    ahead.FilledTo(block.data + 40 * kMiB);
    ASSERT_TRUE(WaitForFaulted(ahead, 40 * kMiB + kLookahead)) << ahead.faulted_bytes();
    EXPECT_EQ(ResidentPages(block.data, 48 * kMiB), static_cast<long long>(48 * kMiB / page));
  }
  // Only page tables changed: what the filler wrote is there, and the pages faulted in read as zeros.
  EXPECT_EQ(block.data[page - 1], 7);
  EXPECT_EQ(block.data[page], 0);
  EXPECT_EQ(block.data[30 * kMiB], 0);

  // Held to one thread, nothing is faulted in ahead.
  FreshMapping other(static_cast<std::size_t>(kBlockBytes));
  ASSERT_NE(other.data, nullptr);
  PagesAhead off(other.data, other.bytes, false, kLookahead);
  off.FilledTo(other.data + page);
  EXPECT_EQ(off.faulted_bytes(), 0u);
  EXPECT_EQ(ResidentPages(other.data, other.bytes), 0);
}

}  // namespace
}  // namespace reckon
