// parallelFor: every index once, whatever the thread count; failures and
// progress reach the caller.
#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

#include "analysis/parallel.h"

namespace sinew {
namespace {

TEST(ParallelFor, CoversEveryIndexExactlyOnceForAnyThreadCount) {
    for (size_t count : {0u, 1u, 7u, 1000u}) {
        for (int threads : {0, 1, 2, 3, 16}) {
            std::vector<std::atomic<int>> hits(count);
            parallelFor(count, threads, [&](size_t b, size_t e, std::atomic<size_t>& done) {
                for (size_t i = b; i < e; ++i) ++hits[i];
                done += e - b;
            });
            for (size_t i = 0; i < count; ++i)
                ASSERT_EQ(hits[i].load(), 1) << "index " << i << ", count " << count << ", threads " << threads;
        }
    }
}

TEST(ParallelFor, RethrowsTheFirstBlocksFailureAfterAllBlocksStopped) {
    std::atomic<int> finished{0};
    try {
        parallelFor(400, 4, [&](size_t b, size_t, std::atomic<size_t>&) {
            if (b == 100) throw std::runtime_error("block at 100");
            if (b == 300) throw std::runtime_error("block at 300");
            ++finished;
        });
        FAIL() << "no exception";
    } catch (const std::runtime_error& e) {
        EXPECT_STREQ(e.what(), "block at 100");
    }
    EXPECT_EQ(finished.load(), 2);  // blocks at 0 and 200 ran to the end
}

TEST(ParallelFor, ReportsProgressUpToTheTotal) {
    size_t lastDone = 0, lastTotal = 0, calls = 0;
    parallelFor(
        64, 2,
        [&](size_t b, size_t e, std::atomic<size_t>& done) { done += e - b; },
        [&](size_t done, size_t total) {
            EXPECT_GE(done, lastDone);
            lastDone = done;
            lastTotal = total;
            ++calls;
        });
    EXPECT_GE(calls, 1u);
    EXPECT_EQ(lastDone, 64u);
    EXPECT_EQ(lastTotal, 64u);
}

TEST(ParallelFor, AFailingProgressReportStopsCleanly) {
    std::atomic<int> blocks{0};
    EXPECT_THROW(parallelFor(
                     8, 2, [&](size_t, size_t, std::atomic<size_t>&) { ++blocks; },
                     [](size_t, size_t) { throw std::runtime_error("terminal gone"); }),
                 std::runtime_error);
    EXPECT_EQ(blocks.load(), 2);
}

}  // namespace
}  // namespace sinew
