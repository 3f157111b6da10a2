#pragma once
// A small pool of worker threads for the fast path: parallel_for(n, f) runs
// f(0) .. f(n - 1), each index once, on the workers and the calling thread,
// and returns when all are done. Which thread runs which index does not
// matter to the results: every task writes only its own outputs.
//
// A flush is two parallel_for calls back to back (geometry, then bands). A
// worker that has just finished one waits for the next by spinning for a
// while before it sleeps, so that the next finds it awake instead of paying
// for a wake-up through the kernel.

#include "../detail/config.hpp"
#if SCANRAST_CXX20

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#if defined(__x86_64__) || defined(__i386__) || defined(_M_X64)
#include <immintrin.h>
#endif

namespace scanrast::fast {

inline void spin_pause() noexcept {
#if defined(__x86_64__) || defined(__i386__) || defined(_M_X64)
    _mm_pause();
#endif
}

class ThreadPool {
public:
    // How long an idle worker spins before it sleeps.
    static constexpr std::chrono::microseconds spin_time{200};

    // `threads` in all, the caller's included (so 1 starts no worker).
    explicit ThreadPool(int threads) {
        // More workers than hardware threads would spin while others wait for a core.
        spin_ = threads <= int(std::max(1u, std::thread::hardware_concurrency()));
        for (int i = 1; i < threads; ++i) workers_.emplace_back([this] { work(); });
    }
    ~ThreadPool() {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            stop_.store(true);
        }
        wake_.notify_all();
        for (std::thread& t : workers_) t.join();
    }
    ThreadPool(const ThreadPool&) = delete;
    ThreadPool& operator=(const ThreadPool&) = delete;

    int size() const noexcept { return int(workers_.size()) + 1; }

    template <class F> void parallel_for(std::size_t n, F&& f) {
        if (n == 0) return;
        if (workers_.empty() || n == 1) {
            for (std::size_t i = 0; i < n; ++i) f(i);
            return;
        }
        std::function<void(std::size_t)> task = [&f](std::size_t i) { f(i); };
        task_ = &task;
        count_ = n;
        next_.store(0, std::memory_order_relaxed);
        pending_.store(workers_.size(), std::memory_order_relaxed);
        {
            // Under the lock, so that a worker about to sleep sees either the
            // new generation or the notification.
            std::lock_guard<std::mutex> lock(mutex_);
            generation_.fetch_add(1, std::memory_order_release);
        }
        wake_.notify_all();
        run(task, n);
        // The workers are finishing their last tasks: spin, then sleep.
        const auto all_done = [this] { return pending_.load(std::memory_order_acquire) == 0; };
        if (!spin_until(all_done)) {
            std::unique_lock<std::mutex> lock(mutex_);
            done_.wait(lock, all_done);
        }
        task_ = nullptr;
    }

private:
    // Spins for at most spin_time (not at all when spinning is off) until
    // done() holds; returns done().
    template <class Done> bool spin_until(Done done) const {
        const auto until = std::chrono::steady_clock::now() + spin_time;
        while (spin_ && !done() && std::chrono::steady_clock::now() < until)
            for (int k = 0; k < 64; ++k) spin_pause();
        return done();
    }
    void run(const std::function<void(std::size_t)>& task, std::size_t n) {
        for (std::size_t i = next_.fetch_add(1); i < n; i = next_.fetch_add(1)) task(i);
    }
    void work() {
        std::size_t seen = 0;
        for (;;) {
            const auto woken = [&] { return stop_.load() || generation_.load(std::memory_order_acquire) != seen; };
            if (!spin_until(woken)) {
                std::unique_lock<std::mutex> lock(mutex_);
                wake_.wait(lock, woken);
            }
            if (stop_.load()) return;
            seen = generation_.load(std::memory_order_acquire);
            run(*task_, count_);
            if (pending_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
                std::lock_guard<std::mutex> lock(mutex_);  // the caller may be about to sleep
                done_.notify_one();
            }
        }
    }

    std::vector<std::thread> workers_;
    std::mutex mutex_;
    std::condition_variable wake_, done_;
    // Written by parallel_for before the generation is published, read by
    // workers after they see it.
    const std::function<void(std::size_t)>* task_ = nullptr;
    std::size_t count_ = 0;
    std::atomic<std::size_t> generation_{0}, pending_{0}, next_{0};
    std::atomic<bool> stop_{false};
    bool spin_ = true;
};

}  // namespace scanrast::fast
#endif  // SCANRAST_CXX20
