// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace radar_extract::eval {

/// The number of threads `run_parallel` uses for `requested` (0 = every hardware thread).
[[nodiscard]] inline std::size_t resolve_thread_count(std::size_t requested) noexcept {
  if (requested > 0) return requested;
  return std::max<std::size_t>(1, std::thread::hardware_concurrency());
}

/// @brief Runs `task(i)` for every i in [0, count) on `threads` worker threads (0 = all
/// hardware threads). Workers take the next index in order, so tasks start in index order
/// and results written by index are the same for any thread count. Every task runs even
/// when some throw; afterwards the exception of the lowest failed index is rethrown.
template <class Task>
void run_parallel(std::size_t count, std::size_t threads, Task&& task) {
  const std::size_t n = std::min(resolve_thread_count(threads), std::max<std::size_t>(count, 1));
  std::vector<std::exception_ptr> errors(count);
  std::atomic<std::size_t> next{0};
  const auto work = [&] {
    for (std::size_t i = next.fetch_add(1); i < count; i = next.fetch_add(1)) {
      try {
        task(i);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  if (n <= 1) {
    work();  // no thread at all: the calling thread runs everything in order
  } else {
    std::vector<std::thread> pool;
    pool.reserve(n);
    for (std::size_t t = 0; t < n; ++t) pool.emplace_back(work);
    for (auto& t : pool) t.join();
  }
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace radar_extract::eval
