#include "analysis/parallel.h"

#include <algorithm>
#include <chrono>
#include <future>
#include <thread>
#include <vector>

#include <thread_pool/thread_pool.hpp>

namespace sinew {

int hardwareThreads() { return std::max(1u, std::thread::hardware_concurrency()); }

void parallelFor(size_t count, int threads,
                 const std::function<void(size_t, size_t, std::atomic<size_t>&)>& work,
                 const ProgressCallback& progress) {
    // More threads than a few per core only cost memory (one State each).
    if (threads <= 0) threads = hardwareThreads();
    threads = std::min(threads, 4 * hardwareThreads());
    threads = static_cast<int>(std::min<size_t>(threads, std::max<size_t>(1, count)));
    std::atomic<size_t> done{0};
    if (threads == 1 && !progress) {
        work(0, count, done);
        return;
    }
    // One contiguous block per worker of Debian's thread_pool (libthread-pool-dev):
    // a block needs one Simbody State, which is costly to copy, so finer tasks
    // would not pay. The calling thread reports progress meanwhile.
    const size_t chunk = (count + threads - 1) / threads;
    std::vector<std::future<void>> blocks;
    {
        thread_pool::ThreadPool pool(static_cast<size_t>(threads));
        for (int i = 0; i < threads; ++i) {
            const size_t b = std::min(count, i * chunk), e = std::min(count, b + chunk);
            if (b < e) blocks.push_back(pool.Submit([&work, &done, b, e] { work(b, e, done); }));
        }
        const auto finished = [&] {
            return std::all_of(blocks.begin(), blocks.end(), [](const std::future<void>& f) {
                return f.wait_for(std::chrono::seconds(0)) == std::future_status::ready;
            });
        };
        if (progress) {
            try {
                while (!finished()) {
                    progress(done.load(), count);
                    std::this_thread::sleep_for(std::chrono::milliseconds(100));
                }
                progress(done.load(), count);
            } catch (...) {
                // A failing progress report: let the blocks finish (the pool joins
                // its workers when it goes out of scope), then pass the error on.
                for (auto& f : blocks) f.wait();
                throw;
            }
        }
        for (auto& f : blocks) f.wait();
    }
    // Every block has stopped: rethrow the first failure, in block order.
    for (auto& f : blocks) f.get();
}

}  // namespace sinew
