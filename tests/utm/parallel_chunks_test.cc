#include "utm/parallel_chunks.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <mutex>
#include <set>
#include <stdexcept>
#include <utility>
#include <vector>

namespace utm {
namespace {

TEST(ParallelChunksTest, EveryItemOnceInFixedChunksDealtRoundRobin) {
  for (const int threads : {1, 2, 3, 8}) {
    for (const std::size_t n :
         {std::size_t{0}, std::size_t{1}, std::size_t{99}, std::size_t{100}, std::size_t{1001}}) {
      std::vector<std::atomic<int>> hits(n);
      std::mutex m;
      std::vector<std::pair<std::size_t, std::size_t>> chunks;
      std::set<int> workers;
      const std::size_t used = std::min<std::size_t>(threads, (n + 99) / 100);
      forEachChunk(n, 100, threads, [&](int worker, std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) ++hits[i];
        const std::lock_guard<std::mutex> lock(m);
        chunks.emplace_back(begin, end);
        workers.insert(worker);
        EXPECT_EQ(static_cast<std::size_t>(worker), (begin / 100) % used);
      });
      for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(hits[i], 1) << "item " << i;
      EXPECT_EQ(chunks.size(), (n + 99) / 100);
      for (const auto& [begin, end] : chunks) {
        EXPECT_EQ(begin % 100, 0u);
        EXPECT_EQ(end, std::min(n, begin + 100));  // the same chunks at any thread count
      }
      EXPECT_LE(workers.size(), static_cast<std::size_t>(threads));
    }
  }
}

TEST(ParallelChunksTest, RethrowsAWorkersExceptionAfterAllThreadsEnd) {
  std::atomic<int> done{0};
  EXPECT_THROW(forEachChunk(10, 1, 3,
                            [&](int, std::size_t begin, std::size_t) {
                              if (begin == 4) throw std::runtime_error("chunk 4");
                              ++done;
                            }),
               std::runtime_error);
  // Worker 1 stops at its failing chunk (1, 4 | 7 skipped); the others finish theirs.
  EXPECT_EQ(done, 8);
}

TEST(ParallelChunksTest, RejectsAZeroChunkOrThreadCount) {
  const auto nothing = [](int, std::size_t, std::size_t) {};
  EXPECT_THROW(forEachChunk(10, 0, 1, nothing), std::invalid_argument);
  EXPECT_THROW(forEachChunk(10, 1, 0, nothing), std::invalid_argument);
}

TEST(ParallelChunksTest, CheckedThreadsNamesTheCaller) {
  EXPECT_EQ(checkedThreads(3, "X"), 3);
  try {
    checkedThreads(0, "FleetSim");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "FleetSim: threads is 0, must be >= 1");
  }
}

}  // namespace
}  // namespace utm
