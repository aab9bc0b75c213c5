#include <algorithm>
#include <atomic>
#include <exception>
#include <motion/parallel.hpp>
#include <mutex>
#include <thread>
#include <vector>

namespace motion {

int thread_count(int threads) {
    const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    // More threads than a few per core only cost memory and switching.
    return threads > 0 ? std::min(threads, 4 * cores) : cores;
}

int worker_count(std::size_t count, int threads) {
    return static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(thread_count(threads)),
                                                  std::max<std::size_t>(count, 1)));
}

void parallel_for(std::size_t count, int threads, const std::function<void(std::size_t)>& work) {
    parallel_for_workers(count, threads, [&](int, std::size_t n) { work(n); });
}

void parallel_for_lowest_error(std::size_t count, int threads, const std::function<void(std::size_t)>& work) {
    std::vector<std::exception_ptr> failures(count);
    parallel_for(count, threads, [&](std::size_t n) {
        try {
            work(n);
        } catch (...) {
            failures[n] = std::current_exception();
        }
    });
    for (const auto& failure : failures)
        if (failure) std::rethrow_exception(failure);
}

void parallel_for_workers(std::size_t count, int threads, const std::function<void(int, std::size_t)>& work) {
    const int pool_size = worker_count(count, threads);
    std::atomic<std::size_t> next{0};
    std::exception_ptr failure;
    std::mutex failing;
    const auto run = [&](int worker) {
        for (std::size_t n = next++; n < count; n = next++) {
            try {
                work(worker, n);
            } catch (...) {
                const std::lock_guard lock(failing);
                if (!failure) failure = std::current_exception();
                next = count;
            }
        }
    };
    {
        std::vector<std::jthread> pool;
        for (int worker = 1; worker < pool_size; ++worker) pool.emplace_back(run, worker);
        run(0);
    }
    if (failure) std::rethrow_exception(failure);
}

}  // namespace motion
