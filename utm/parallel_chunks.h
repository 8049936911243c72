// Deterministic data parallelism for per-item work (one fleet step's observations, one batch of
// policy decisions): items [0, n) are cut into fixed chunks of `chunk` items, and chunk c is done
// by worker c % workers, the calling thread being worker 0. The chunks do not depend on the
// number of workers, so work whose chunks are computed independently of each other gives
// identical results at any thread count.
#pragma once

#include <cstddef>
#include <functional>

namespace utm {

/// Calls body(worker, begin, end) for every chunk [begin, end) of [0, n), chunk >= 1 items each
/// (the last may be shorter), on min(threads, chunks) threads: the caller plus threads started
/// for this call and joined before it returns. Chunks of one worker run in order. `body` must be
/// safe to run concurrently on distinct workers (worker in [0, threads) names its scratch). The
/// first exception thrown by a body (by worker order) is rethrown after every thread has ended.
/// n >= 0; chunk >= 1 and threads >= 1 (std::invalid_argument otherwise).
void forEachChunk(std::size_t n, std::size_t chunk, int threads,
                  const std::function<void(int worker, std::size_t begin, std::size_t end)>& body);

/// `threads` when >= 1; otherwise throws std::invalid_argument "<who>: threads is <n>, must be
/// >= 1" (the check of every setThreads).
int checkedThreads(int threads, const char* who);

}  // namespace utm
