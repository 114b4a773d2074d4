#pragma once
// work(0) .. work(n - 1) on up to `threads` threads (this one among them).
// The first exception a worker throws stops the others at their next item
// and is rethrown here once all have joined: an exhausted resource or an
// internal error on a worker is the caller's exception (exit 3), not
// std::terminate. `begin_worker` / `end_worker` run once on each worker
// thread around its items (thread-local statistics); the helper threads
// free MPFR's per-thread caches before they end.

#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "csgen/kernel/mpfi_interval.h"

namespace csgen {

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
  std::vector<std::thread> helpers;
  for (int t = 1; t < threads && std::size_t(t) < n; ++t)
    helpers.emplace_back([&] {
      run();
      release_thread_caches();
    });
  run();
  for (auto& h : helpers) h.join();
  if (error) std::rethrow_exception(error);
}

template <class F>
void parallel_for(std::size_t n, int threads, F&& work) {
  parallel_for(n, threads, std::forward<F>(work), [] {}, [] {});
}

}  // namespace csgen
