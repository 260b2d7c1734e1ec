#include "analysis/parallel.h"

#include <algorithm>
#include <chrono>
#include <exception>
#include <thread>
#include <vector>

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
    std::vector<std::thread> pool;
    std::vector<std::exception_ptr> errors(threads);
    std::atomic<int> running{threads};
    const size_t chunk = (count + threads - 1) / threads;
    std::exception_ptr failure;
    try {
        for (int i = 0; i < threads; ++i) {
            const size_t b = std::min(count, i * chunk), e = std::min(count, b + chunk);
            pool.emplace_back([&, i, b, e] {
                try {
                    if (b < e) work(b, e, done);
                } catch (...) {
                    errors[i] = std::current_exception();
                }
                --running;
            });
        }
        if (progress) {
            while (running > 0) {
                progress(done.load(), count);
                std::this_thread::sleep_for(std::chrono::milliseconds(100));
            }
            progress(done.load(), count);
        }
    } catch (...) {
        // A thread that could not start, or a failing progress report: stop
        // cleanly, joining every thread that did start.
        failure = std::current_exception();
        running = 0;
    }
    for (auto& t : pool) t.join();
    if (failure) std::rethrow_exception(failure);
    for (auto& e : errors)
        if (e) std::rethrow_exception(e);
}

}  // namespace sinew
