// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <cstddef>
#include <cstdint>
#include <iterator>

#include <radar_extract/polar_scan.hpp>

namespace radar_extract::io::detail {

/// @brief Single-pass range over a sequence's frames for range-for: each step calls the
/// sequence's `next()`, so only the current scan is in memory. Starts from frame 0.
template <class Sequence>
class frame_range {
 public:
  struct sentinel {};

  class iterator {
   public:
    using value_type = polar_scan<std::uint8_t>;
    using difference_type = std::ptrdiff_t;
    using iterator_concept = std::input_iterator_tag;

    iterator() = default;
    explicit iterator(Sequence& sequence) : sequence_(&sequence) { advance(); }

    const value_type& operator*() const noexcept { return scan_; }
    const value_type* operator->() const noexcept { return &scan_; }
    iterator& operator++() {
      advance();
      return *this;
    }
    void operator++(int) { advance(); }
    friend bool operator==(const iterator& it, sentinel) noexcept { return it.done_; }

   private:
    void advance() { done_ = sequence_ == nullptr || !sequence_->next(scan_); }

    Sequence* sequence_ = nullptr;
    value_type scan_;
    bool done_ = true;
  };

  explicit frame_range(Sequence& sequence) noexcept : sequence_(&sequence) {}
  [[nodiscard]] iterator begin() {
    sequence_->seek(0);
    return iterator(*sequence_);
  }
  [[nodiscard]] sentinel end() const noexcept { return {}; }

 private:
  Sequence* sequence_;
};

}  // namespace radar_extract::io::detail
