// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <chrono>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include <radar_extract/eval/summary_statistics.hpp>

namespace radar_extract::eval {

/// @brief Collects durations of a repeated stage (extraction, registration, ...) and
/// summarises them in milliseconds (mean, median, p95, ...). Not thread-safe.
class runtime_statistics {
 public:
  using clock = std::chrono::steady_clock;

  /// Records one duration.
  void add(clock::duration d) {
    ms_.push_back(std::chrono::duration<double, std::milli>(d).count());
  }
  /// Records one duration given in milliseconds.
  void add_ms(double ms) { ms_.push_back(ms); }

  /// Runs `f()` once, records how long it took, and returns its result.
  template <class F>
  decltype(auto) time(F&& f) {
    const auto start = clock::now();
    struct recorder {
      runtime_statistics* self;
      clock::time_point start;
      ~recorder() { self->add(clock::now() - start); }
    } r{this, start};
    return std::forward<F>(f)();
  }

  /// Every recorded duration, ms, in order.
  [[nodiscard]] const std::vector<double>& durations_ms() const noexcept { return ms_; }
  [[nodiscard]] std::size_t count() const noexcept { return ms_.size(); }
  /// Summary of the durations in milliseconds.
  [[nodiscard]] summary summary_ms() const { return summarize(ms_); }

 private:
  std::vector<double> ms_;
};

}  // namespace radar_extract::eval
