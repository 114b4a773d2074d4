#pragma once
// work(0) .. work(n - 1) on up to `threads` threads (this one among them).
// The first exception a worker throws stops the others at their next item
// and is rethrown here once all have finished: an exhausted resource or an
// internal error on a worker is the caller's exception (exit 3), not
// std::terminate. `begin_worker` / `end_worker` run once on each worker
// thread around its items (thread-local statistics).
//
// The helpers are a pool's threads, started on first use and kept for the
// process: a generation runs some 60 parallel loops, and a fresh thread for
// each started with cold allocator caches (measured: 7 % more CPU time at 2
// threads than at 1 for the same work). A loop started while the pool is
// busy (from inside another loop, or another thread) gets threads of its
// own, as before. Pool threads free MPFR's per-thread caches when the pool
// ends.

#include <atomic>
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "csgen/kernel/mpfi_interval.h"

namespace csgen {

class WorkerPool {
 public:
  static WorkerPool& instance() {
    static WorkerPool pool;
    return pool;
  }
  // job() on `helpers` pool threads, or false (nothing run) when the pool is busy.
  bool start(int helpers, std::function<void()> job) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (busy_) return false;
    try {
      while (int(threads_.size()) < helpers) threads_.emplace_back([this] { serve(); });
    } catch (...) {
      return false;  // (no thread to be had: the caller's own threads fail as before, and the pool stays usable)
    }
    busy_ = true;
    job_ = std::move(job);
    wanted_ = helpers;
    taken_ = finished_ = 0;
    ++generation_;
    wake_.notify_all();
    return true;
  }
  void wait() {
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [this] { return finished_ == wanted_; });
    job_ = nullptr;
    busy_ = false;
  }
  ~WorkerPool() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    for (auto& t : threads_) t.join();
  }

 private:
  void serve() {
    std::uint64_t seen = 0;
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      wake_.wait(lock, [&] { return stop_ || (generation_ != seen && taken_ < wanted_); });
      if (stop_) break;
      seen = generation_;
      ++taken_;
      const std::function<void()>& job = job_;
      lock.unlock();
      job();
      lock.lock();
      if (++finished_ == wanted_) done_.notify_all();
    }
    lock.unlock();
    release_thread_caches();
  }
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::vector<std::thread> threads_;
  std::function<void()> job_;
  int wanted_ = 0, taken_ = 0, finished_ = 0;
  std::uint64_t generation_ = 0;
  bool busy_ = false, stop_ = false;
};

template <class F, class Begin, class End>
void parallel_for(std::size_t n, int threads, F&& work, Begin&& begin_worker, End&& end_worker) {
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto run = [&] {
    try {
      begin_worker();
      for (std::size_t i; (i = next++) < n;) work(i);
      end_worker();
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      next = n;
    }
  };
  const int helpers = int(std::min<std::size_t>(std::size_t(std::max(threads, 1) - 1), n > 0 ? n - 1 : 0));
  if (helpers > 0 && WorkerPool::instance().start(helpers, run)) {
    run();
    WorkerPool::instance().wait();
  } else {
    std::vector<std::thread> own;
    for (int t = 0; t < helpers; ++t)
      own.emplace_back([&] {
        run();
        release_thread_caches();
      });
    run();
    for (auto& h : own) h.join();
  }
  if (error) std::rethrow_exception(error);
}

template <class F>
void parallel_for(std::size_t n, int threads, F&& work) {
  parallel_for(n, threads, std::forward<F>(work), [] {}, [] {});
}

}  // namespace csgen
