// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <algorithm>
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

/// @brief The in-order reading shared by the sequence readers (CRTP): `Sequence` provides
/// `size()` and `read_frame(i)`; this adds `next()`, `position()`, `seek()` and `frames()`.
template <class Sequence>
class sequential_frames {
 public:
  /// Reads the next frame into `scan`; false after the last one.
  bool next(polar_scan<std::uint8_t>& scan) {
    const auto& self = static_cast<const Sequence&>(*this);
    if (position_ >= self.size()) return false;
    scan = self.read_frame(position_++);
    return true;
  }
  /// Index of the frame `next()` reads.
  [[nodiscard]] std::size_t position() const noexcept { return position_; }
  /// Makes `next()` start again from frame `i`.
  void seek(std::size_t i = 0) noexcept {
    position_ = std::min(i, static_cast<const Sequence&>(*this).size());
  }
  /// All frames in order for range-for (`for (const auto& scan : seq.frames())`), read
  /// one at a time through `next()`; starts again from frame 0.
  [[nodiscard]] frame_range<Sequence> frames() noexcept {
    return frame_range<Sequence>(static_cast<Sequence&>(*this));
  }

 private:
  std::size_t position_ = 0;
};

}  // namespace radar_extract::io::detail
