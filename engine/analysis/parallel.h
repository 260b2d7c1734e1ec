// Spreading poses over threads.
#pragma once

#include <cstddef>
#include <atomic>
#include <functional>

namespace sinew {

/// Called on the calling thread about ten times a second: poses done, total.
using ProgressCallback = std::function<void(size_t done, size_t total)>;

/// Runs work(begin, end, done) over [0, count) split into one contiguous block
/// per thread, on `threads` threads (<= 0: all hardware threads). Each block
/// adds the poses it finished to `done` (an atomic counter), so `progress` can
/// report them. Blocks are disjoint, so each worker writes its own rows and
/// the result does not depend on the thread count. The first exception thrown
/// by a worker is rethrown after all have stopped.
void parallelFor(size_t count, int threads,
                 const std::function<void(size_t begin, size_t end, std::atomic<size_t>& done)>& work,
                 const ProgressCallback& progress = {});

int hardwareThreads();

}  // namespace sinew
